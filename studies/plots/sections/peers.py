"""The REPORT's side-by-side section: the tentacle families against the reference peers (idm_lane, frenet) on
every closed-loop suite, with clothoid's paired statistics against each, and each agent's cycle time."""
import statistics

from sections.common import group

PEERS = ["clothoid", "circular", "vh2008", "idm_lane", "frenet"]
SUITES = [("shipped", "shipped scenarios"), ("tracks", "track laps"), ("corpus", "CommonRoad, recorded"),
          ("corpus_reactive", "CommonRoad, reactive"), ("roads", "roads (passable)"), ("gates", "gates")]


def success_cell(compare, fam):
    f = next((f for f in compare["families"] if f["family"] == fam), None)
    if f is None:
        return "–"
    cell = f"{100 * f['success_rate']:.1f} % ({f['successes']}/{f['n']})"
    if "passable" in f:
        cell += (f"; passable {f['passable']['successes']} of {f['passable']['n']}, impassable safe stops "
                 f"{f['impassable']['safe_stops']} of {f['impassable']['n']}")
    return cell


def cycle_figures(runs):
    """Medians over a family's runs of its agent cycle's p50 and p99 [µs] and candidates per µs."""
    cyc = [r["agent_cycle"] for r in runs if r.get("agent_cycle", {}).get("p50_us", 0) > 0]
    if not cyc:
        return None
    med = lambda k: statistics.median(c[k] for c in cyc)  # noqa: E731
    return med("p50_us"), med("p99_us"), med("candidates_per_us"), len(cyc)


def peers_section(cl, w):
    if not any(fam in {f["family"] for c in cl.values() for f in c["families"]} for fam in ("idm_lane", "frenet")):
        return
    w("\n## Against the planners the field would pick\n")
    w("The tentacle families beside two reference peers, registered agents on the same observation, vehicle and "
      "loop (`docs/AGENTS.md`): **idm_lane**, the route's lane centre with IDM on the nearest object in the lane and "
      "no avoidance (nuPlan's IDM baseline, PDM-Closed's parameters: s0 1 m, T 1.5 s, a 1.5, b 3 m/s²), and "
      "**frenet**, Werling et al.'s Frenet-frame sampling (ICRA 2010; quintic lateral, quartic longitudinal, "
      "15 offsets × 4 end times × 7 end speeds = 420 candidates, checked in order of cost against the grid and the "
      "observed moving objects at constant velocity, its end speeds capped where the route bends at the comfortable lateral acceleration, its route a cubic spline through the reference, each replan from the last plan's state with its lateral acceleration, tracked by pure pursuit; its cost weights are house starting values, tuned in *Every family at its best*). Every "
      "family runs with its paper or house defaults; success is CommonRoad's checker on CommonRoad files.\n")
    w("| suite | " + " | ".join(PEERS) + " |\n|---|" + "---:|" * len(PEERS))
    for key, title in SUITES:
        if key in cl:
            w(f"| {title} | " + " | ".join(success_cell(cl[key], f) for f in PEERS) + " |")
    w("")
    for key, title in [("corpus", "recorded traffic"), ("corpus_reactive", "reactive traffic")]:
        pairs = cl.get(key, {}).get("against_clothoid", [])
        if not pairs:
            continue
        w(f"Paired on the CommonRoad corpus, {title} (success 1/0, family − clothoid; exact sign test):\n")
        w("| family | pairs | better than clothoid | worse | ties | sign test p |\n|---|---:|---:|---:|---:|---:|")
        for p in pairs:
            if p["family"] in PEERS:
                w(f"| {p['family']} | {p['pairs']} | {p['better']} | {p['worse']} | {p['ties']} | "
                  f"{p['sign_test_p']:.3g} |")
        w("")
    if "corpus_reactive" in cl:
        w("The agent's whole planning step (its `step()` on a planning cycle: for the tentacles the grid asked for, "
          "the reference window, the planner, the speed policy and the path; for frenet every candidate sampled, "
          "checked and the chosen one tracked), timed in the closed loop on the reactive corpus, all families in one "
          "run (2 threads); medians over the runs of each run's p50 and p99, and the candidates the planning calls "
          "checked per µs of those calls (41 tentacles a call; frenet's 420 trajectories, all sampled and "
          "kinematically checked, collision-checked in order of cost until one is clear). Frenetix reports 800 "
          "trajectories in 8 ms, 0.1 per µs.\n")
        w("| family | runs | cycle p50 [µs] | cycle p99 [µs] | candidates per µs |\n|---|---:|---:|---:|---:|")
        for fam, rs in group(cl["corpus_reactive"]["runs"]).items():
            fig = cycle_figures(rs)
            if fig and fam in PEERS:
                p50, p99, cpu, n = fig
                w(f"| {fam} | {n} | {p50:.1f} | {p99:.1f} | {cpu:.2f} |")
        w("")


def us(x):
    return f"{x:.1f}" if x >= 10 else f"{x:.2f}"


def bench_agents_section(runs, w):
    """Every agent's step on the benchmark's scenes (AgentCycle/<agent>/<scene>/v<speed>/t1)."""
    scenes, speeds = ["empty", "clutter", "road", "kitti"], [3, 6, 10, 15]
    have = [a for a in PEERS if any(f"AgentCycle/{a}/{s}/v{v}/t1" in runs for s in scenes for v in speeds)]
    if not have:
        return
    w("On the benchmark's scenes (`AgentCycle/<agent>/<scene>/v<speed>/t1`, `results/bench/latest.json`): each "
      "agent's whole step as the loop makes it, every step a plan, on the 800² grid with the x axis as its route, "
      "all in one run; p50 / p99 [µs] at 10 m/s per scene, and over all 16 scene × speed cases the median "
      "candidates checked per µs of the step (frenet's 420, the fans' tentacles over every speed searched).\n")
    w("| agent | " + " | ".join(f"{s} p50 / p99" for s in scenes) + " | candidates per µs |\n|---|" +
      "---:|" * (len(scenes) + 1))
    for a in have:
        cells = []
        for s in scenes:
            b = runs.get(f"AgentCycle/{a}/{s}/v10/t1")
            cells.append(f"{us(b['p50_us'])} / {us(b['p99_us'])}" if b else "–")
        cpu = [runs[n]["candidates_per_us"] for n in (f"AgentCycle/{a}/{s}/v{v}/t1" for s in scenes for v in speeds)
               if n in runs]
        w(f"| {a} | " + " | ".join(cells) + f" | {statistics.median(cpu):.2f} |")
    w("")
