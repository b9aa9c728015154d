#!/usr/bin/python3
"""Writes results/REPORT.md from the files the default study produced:
results/bench/latest.json (tentacles_bench), results/engine/tables.json and results/fans/fan_table.md.
Usage: report.py RESULTS_DIR"""
import json
import os
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def why(r):
    """Why a CommonRoad run failed, by explicit rules on its metrics (stated in the report)."""
    if r["collision"]:
        w = r["collision_with"] or ""
        v = r.get("collision_speed") or 0.0
        if w == "road edge":
            return f"left the drivable area (lanelets or road) at {v:.1f} m/s while tracking its tentacle"
        if w.startswith("traffic light"):
            return f"ran a red light at {v:.1f} m/s: the vehicle was too fast to stop"
        side = r.get("collision_side") or "?"
        if r.get("collision_moving") and (side in ("rear", "side") or v < 1.0):
            return (f"hit from the {side} by recorded traffic at ego speed {v:.1f} m/s: "
                    "the recording does not react to the ego")
        if r.get("collision_moving"):
            return f"drove into moving traffic ahead at {v:.1f} m/s"
        return f"hit a static obstacle at {v:.1f} m/s: the vehicle was too fast to stop"
    if not r.get("goal_reached"):
        share = r["fallback_cycles"] / max(1, r["plan_cycles"])
        if share > 0.5:
            return (f"stopped: no navigable tentacle in {100 * share:.0f} % of the cycles "
                    "(traffic ahead, or a road narrower than the zone 2·dc)")
        return "did not reach the goal area within its time window"
    return ""


def real_data_section(results, w):
    path = os.path.join(results, "real", "commonroad", "compare.json")
    if not os.path.exists(path):
        return
    runs = load(path)["runs"]
    w("## Real data: CommonRoad 2020a scenarios\n")
    w("Every CommonRoad file of the data root (`commonroad/scenarios/`), imported by `tentacles simulate --scenario FILE.xml`:\n"
      "lanelets are the drivable area, recorded vehicles follow their recordings without reacting, the ego starts from the\n"
      "planning problem's initial state and tracks the route over the lanelet graph at the route distance to the goal over\n"
      "the middle of its time window (for a goal in time only, the speed limit, else the initial speed). Costs follow commonroad_dc's partial cost\n"
      "functions at the scenario's time step (D uses the footprint distance to the nearest obstacle, not the in-lane\n"
      "longitudinal one; V is 0 when the goal has no speed). Per run: `results/real/commonroad_runs/<scenario>_<family>/`\n"
      "with `metrics.json`, `trajectory.png` and a CommonRoad `solution.xml` (KS2:SM1).\n")
    w("| scenario | family | goal | time [s] | outcome and why | JB1 | SA1 | SM1 | WX1 |")
    w("|---|---|---|---:|---|---:|---:|---:|---:|")
    for r in runs:
        c = r.get("commonroad_costs", {})
        goal = "reached" if r.get("goal_reached") else "not reached"
        w(f"| {r['scenario']} | {r['family']} | {goal} | {r['time']:.1f} | {why(r) or 'reached the goal'} | "
          + " | ".join(f"{c.get(k, float('nan')):.4g}" for k in ["JB1", "SA1", "SM1", "WX1"]) + " |")
    for fam in ["clothoid", "circular", "vh2008"]:
        mine = [r for r in runs if r["family"] == fam]
        if mine:
            ok = [r["scenario"] for r in mine if r.get("goal_reached")]
            hit = [r["scenario"] for r in mine if r["collision"] and (r["collision_with"] or "").startswith("dynamic")]
            w(f"\n- **{fam}**: goal reached in {len(ok)} of {len(mine)} ({', '.join(ok) or 'none'}); "
              f"collided with recorded traffic in {len(hit)} ({', '.join(hit) or 'none'}).")
    w("\nThe reasons come from fixed rules on each run's metrics (`studies/plots/report.py`, `why`): where the obstacle\n"
      "was relative to the ego at impact, whether it moved, the ego's speed, and the share of fallback cycles.\n")
    for r in runs:
        d = f"real/commonroad_runs/{r['scenario']}_{r['family']}/trajectory.png"
        if r["family"] == "clothoid" and os.path.exists(os.path.join(results, d)):
            w(f"{r['scenario']}, clothoid: ![{r['scenario']}]({d})\n")
    cmp = os.path.join(results, "compare", "compare.json")
    if os.path.exists(cmp):
        laps = [r for r in load(cmp)["runs"] if r["scenario"].startswith("track_")]
        if laps:
            w("### Race-track laps (TUMFTM centerlines, obstacles placed by `generate --track`)\n")
            w("| track | family | outcome | time [s] | distance [m] | fallback cycles | rms lateral error [m] |")
            w("|---|---|---|---:|---:|---:|---:|")
            for r in laps:
                out = ("collision: " + r["collision_with"]) if r["collision"] else ("lap completed" if r["completed"] else "stopped / lap not completed")
                w(f"| {r['scenario']} | {r['family']} | {out} | {r['time']:.1f} | {r['distance']:.0f} | {r['fallback_cycles']} | {r['rms_lateral_error']:.2f} |")
            w("")


def outcome(r):
    return "collided" if r["collision"] else ("completed" if r["completed"] else "stopped")


def counts(runs, key):
    """Per family: how many runs fall in each class of key(run)."""
    per = {}
    for r in runs:
        per.setdefault(r["family"], {}).setdefault(key(r), 0)
        per[r["family"]][key(r)] += 1
    return per


def closed_loop(results):
    """The closed-loop figures per family: shipped scenarios, track laps, CommonRoad corpus."""
    out = {}
    for name, sub in [("shipped", "compare"), ("tracks", "closed_loop/tracks"),
                      ("corpus", "closed_loop/commonroad_corpus"), ("roads", "closed_loop/roads"),
                      ("gates", "closed_loop/gates"), ("all", "closed_loop/all")]:
        path = os.path.join(results, sub, "compare.json")
        if os.path.exists(path):
            out[name] = load(path)
    return out


def lap_figures(rs):
    """The completed laps of a family's runs, and their mean speed [m/s] (None without a lap)."""
    laps = [r for r in rs if outcome(r) == "completed"]
    return laps, (sum(r["distance"] / r["time"] for r in laps) / len(laps) if laps else None)


def corpus_rates(rs):
    """Runs, goals reached, collisions and rear-end collisions of a family's runs."""
    goal = sum(bool(r.get("goal_reached")) for r in rs)
    col = sum(bool(r["collision"]) for r in rs)
    rear = sum(bool(r["collision"]) and r.get("collision_side") == "rear" for r in rs)
    return len(rs), goal, col, rear


def closed_loop_summary(cl):
    lines = []
    if "tracks" in cl:
        parts = []
        for fam, rs in group(cl["tracks"]["runs"]).items():
            laps, speed = lap_figures(rs)
            parts.append(f"{fam} {len(laps)}/{len(rs)} (mean lap speed {speed or 0.0:.1f} m/s)")
        lines.append("- **Track laps** (25 TUMFTM tracks, 12 obstacles, target 15 m/s): laps completed " +
                     ", ".join(parts) + ".")
    if "corpus" in cl:
        parts = []
        for fam, rs in group(cl["corpus"]["runs"]).items():
            n, goal, col, rear = corpus_rates(rs)
            parts.append(f"{fam} goal {100 * goal / n:.1f} %, collision {100 * col / n:.1f} %, "
                         f"rear-ended {100 * rear / n:.1f} %")
        errs = len(cl["corpus"].get("load_errors", []))
        lines.append(f"- **CommonRoad corpus** ({len(group(cl['corpus']['runs']).get('clothoid', []))} scenarios run, "
                     f"{errs} did not load): " + "; ".join(parts) + ".")
    if "all" in cl:
        lines.append("- **The paper's claims, every closed-loop suite pooled** (clothoid − circular, paired): " +
                     "; ".join(f"{c['claim'].split(':')[0].split(',')[0]}: **{c['verdict']}** "
                               f"({c['scenarios_compared']} pairs, carried by "
                               f"{(c.get('ablation') or {}).get('carried_by', '?')})" for c in cl["all"]["claims"]) + ".")
    return lines


def family_table(compare, w):
    """Success per family with its Wilson interval, collision and stop rates (compare.json)."""
    w("| family | n | successes | success rate | Wilson 95 % | collision | stopped |\n|---|---:|---:|---:|---:|---:|---:|")
    for f in compare["families"]:
        lo, hi = f["success_wilson_95"]
        w(f"| {f['family']} | {f['n']} | {f['successes']} | {100 * f['success_rate']:.1f} % | "
          f"[{100 * lo:.1f}, {100 * hi:.1f}] % | {100 * f['collision_rate']:.1f} % | {100 * f['stop_rate']:.1f} % |")


def group(runs):
    g = {}
    for r in runs:
        g.setdefault(r["family"], []).append(r)
    return g


def closed_loop_section(cl, w):
    if not cl:
        return
    w("\n## Closed loop\n")
    w("The adaptive speed policy, the reference offset around what blocks the reference (`avoid`), velocity-frame "
      "tracking and (for CommonRoad) lane-following prediction with the reach gate are the defaults, the same for every "
      "family; the paper-figure scenarios and the gates state the constant policy and the paper's reference. "
      "Outcome per run: completed (goal or end reached, no collision), collided, stopped (neither).\n")
    if "shipped" in cl:
        w("### Shipped scenarios (`results/compare/`)\n")
        w("| family | completed | collided | stopped |\n|---|---:|---:|---:|")
        for fam, c in counts(cl["shipped"]["runs"], outcome).items():
            w(f"| {fam} | {c.get('completed', 0)} | {c.get('collided', 0)} | {c.get('stopped', 0)} |")
    if "tracks" in cl:
        w("\n### Track laps (`results/closed_loop/tracks/`)\n")
        w("The 25 TUMFTM tracks, each with 12 seeded obstacles (seed 7), target 15 m/s, goal one lap within twice the "
          "lap time at the target (the scenario files are written there).\n")
        w("| family | laps completed | collided | stopped | mean lap speed [m/s] |\n|---|---:|---:|---:|---:|")
        for fam, rs in group(cl["tracks"]["runs"]).items():
            c = counts(rs, outcome)[fam]
            laps, speed = lap_figures(rs)
            speed = float("nan") if speed is None else speed
            w(f"| {fam} | {len(laps)}/{len(rs)} | {c.get('collided', 0)} | {c.get('stopped', 0)} | {speed:.2f} |")
        missed = [f"{r['scenario']} ({r['family']}, {outcome(r)} after {r['distance']:.0f} m)"
                  for r in cl["tracks"]["runs"] if r["family"] == "clothoid" and outcome(r) != "completed"]
        if missed:
            w("\nClothoid laps not completed: " + ", ".join(missed) + ".")
    if "corpus" in cl:
        w("\n### CommonRoad corpus (`results/closed_loop/commonroad_corpus/`)\n")
        w("Every `.xml` under the data root's `commonroad/`. Causes of failure by the rules of *Real data* below.\n")
        w("| family | scenarios | goal reached | collision | rear-ended | stopped or late |\n|---|---:|---:|---:|---:|---:|")
        for fam, rs in group(cl["corpus"]["runs"]).items():
            n, goal, col, rear = corpus_rates(rs)
            w(f"| {fam} | {n} | {100 * goal / n:.1f} % | {100 * col / n:.1f} % | {100 * rear / n:.1f} % | "
              f"{100 * (n - goal - col) / n:.1f} % |")
        for fam, rs in group(cl["corpus"]["runs"]).items():
            causes = {}
            for r in rs:
                if r.get("goal_reached"):
                    continue
                k = why(r).split(" at ")[0].split(":")[0]
                causes[k] = causes.get(k, 0) + 1
            top = sorted(causes.items(), key=lambda kv: -kv[1])
            w(f"\n{fam}, causes of failure: " + "; ".join(f"{k} ({v})" for k, v in top) + ".")
        errs = cl["corpus"].get("load_errors", [])
        if errs:
            w(f"\nFiles that did not load ({len(errs)}): " + "; ".join(f"`{e}`" for e in errs))
        claims_with_statistics(cl["corpus"]["claims"], w, "the corpus")
        w("\n![success per family](closed_loop/commonroad_corpus/compare_success.png)\n")
        w("![paired differences per claim](closed_loop/commonroad_corpus/compare_pairs.png)")
    if "roads" in cl:
        n_roads = len(group(cl["roads"]["runs"]).get("clothoid", []))
        suite_section(cl["roads"], w, "Generated roads", "roads", "the roads",
                      f"The first {n_roads} roads of the `roads` suite (seed 1): curvature, road width, room beside "
                      "obstacles, their number, the share that move and the target speed (4–15 m/s) drawn per road "
                      "and recorded in each file.")
    if "gates" in cl:
        suite_section(cl["gates"], w, "Narrow gates", "gates", "the gates",
                      "The 40 gates of the `gates` suite (seed 1): the paper's gate (two blocks across the 10.5 m "
                      "road) at 6–15 m/s with gaps of 2.4–8.0 m, from narrower than the clothoid zone to wider than "
                      "the circular one, run as the paper's (constant speed, path frame heading).")
    if "all" in cl:
        suite_section(cl["all"], w, "Every closed-loop suite pooled", "all", "every suite pooled",
                      "The shipped scenarios, tracks, corpus, roads and gates together: each claim counts every "
                      "comparable pair of them.")
        w("\n![paired differences per claim](closed_loop/all/compare_pairs.png)")
    w("")


def suite_section(compare, w, title, folder, where, text):
    """One closed-loop suite: its heading, what it holds, the family table and the claims."""
    w(f"\n### {title} (`results/closed_loop/{folder}/`)\n")
    w(text + "\n")
    family_table(compare, w)
    claims_with_statistics(compare["claims"], w, where)


def claims_with_statistics(claims, w, where):
    """Each claim's verdict from the paired statistics (clothoid - circular), and the ablation."""
    w(f"\nThe paper's claims on {where}, judged from the paired differences clothoid − circular "
      "(median, bootstrap 95 % interval, sign test; `holds` needs the interval to exclude 0 as "
      "claimed and n ≥ 30):\n")
    for cl in claims:
        w(f"- **{cl['verdict']}**: {cl['claim']} ({cl['scenarios_compared']} pairs).")
        for metric, st in cl.get("statistics", {}).items():
            w(f"  - {metric}: {st['verdict']}, {st['reason']}; sign test p = {st['sign_test_p']:.3g}.")
        ab = cl.get("ablation")
        if ab:
            w(f"  - Ablation (shape × zone), carried by: **{ab['carried_by']}**. " + "; ".join(
                f"{a['factor']} ({a['first']} against {a['second']}): {a['verdict']}, "
                f"{a['scenarios_compared']} pairs" for a in ab["pairs"]) + ".")


CYCLE_P50, CYCLE_P99 = 5.0, 10.0  # [µs] the fast cycle's bounds on every scene
CYCLE_GRIDS = ["", "/g400"]  # the PlanCycle cases' grid suffixes: 800², 400²
CYCLE_SCENES = ["empty", "clutter", "road", "kitti"]
CYCLE_SPEEDS = [3, 6, 10, 15]  # [m/s]


def cycle_case(engine, scene, v, g, threads=1):
    """A PlanCycle benchmark's name."""
    return f"PlanCycle/{engine}/{scene}/v{v}/t{threads}{g}"
LOOP_FACTOR = {"map": 1000.0, "lidar": 200.0}  # the closed loop's real-time factors
LOOP_STAGES = ["sense", "predict", "pack", "plan", "policy", "track", "check", "measure", "step"]


def bench_value(runs, name, key="p50_us"):
    """A counter of one benchmark case of this run, None when the case or the counter is missing."""
    return runs.get(name, {}).get(key)


def throughput_section(runs, results, mhz, w):
    """The throughput targets: the fast cycle on every scene, the closed loop's real-time factor and
    its time per stage, the 200 × 10 tune, each against its bound."""
    def p(name, key="p50_us"):
        return bench_value(runs, name, key)

    w("## Throughput\n")
    w(f"Every `PlanCycle/fast/<scene>/v<speed>/t1` case against p50 ≤ {CYCLE_P50:g} µs, p99 ≤ {CYCLE_P99:g} µs, "
      "≥ 10× the scalar engine and ≥ 100× the reference in this run.\n")
    w("| grid | scene | cases | p50 ≤ 5 µs | p99 ≤ 10 µs | ≥ 10× scalar | ≥ 100× reference | worst p50 / p99 [µs] |")
    w("|---|---|---:|---:|---:|---:|---:|---:|")
    for g in CYCLE_GRIDS:
        for scene in CYCLE_SCENES:
            rows = [(p(cycle_case("fast", scene, v, g)), p(cycle_case("fast", scene, v, g), "p99_us"),
                     p(cycle_case("scalar", scene, v, g)), p(cycle_case("reference", scene, v, g)))
                    for v in CYCLE_SPEEDS]
            rows = [r for r in rows if r[0]]
            if not rows:
                continue
            n = len(rows)
            ok50 = sum(r[0] <= CYCLE_P50 for r in rows)
            ok99 = sum(r[1] <= CYCLE_P99 for r in rows)
            oks = sum(bool(r[2]) and r[2] / r[0] >= 10 for r in rows)
            okr = sum(bool(r[3]) and r[3] / r[0] >= 100 for r in rows)
            w(f"| {'400' if g else '800'} | {scene} | {n} | {ok50}/{n} | {ok99}/{n} | {oks}/{n} | {okr}/{n} | "
              f"{max(r[0] for r in rows):.2f} / {max(r[1] for r in rows):.2f} |")
    w("")
    ratio_floor(runs, mhz, w)
    sims = [(n, b) for n, b in runs.items() if n.startswith("Simulate/")]
    if sims:
        w("The closed loop on shipped scenarios (`Simulate/<scenario>/<sensor>`: zone tables warm, no output written), "
          "its real-time factor against the target, and its time per planning cycle split by stage. A cycle's "
          "budget is its 0.1 s over the target factor; each stage's share of it says how far it is from the bound.\n")
        w("| case | real-time factor | target | met | µs per cycle (budget) | " +
          " | ".join(LOOP_STAGES) + " |")
        w("|---|---:|---:|---|---:|" + "---:|" * len(LOOP_STAGES))
        for n, b in sims:
            sensor = n.split("/")[2].split("/")[0]
            target = LOOP_FACTOR.get(sensor, 0)
            factor = b.get("real_time_factor", 0)
            per_cycle = b["p50_us"] / max(1, b.get("plan_cycles", 1))
            budget = 0.1e6 / target if target else float("nan")
            stages = " | ".join(f"{b.get('stage_us/' + s, 0):.1f} ({100 * b.get('stage_us/' + s, 0) / budget:.0f} %)"
                                for s in LOOP_STAGES)
            w(f"| {n.split('/min_time')[0][9:]} | {factor:.0f}× | {target:.0f}× | {'met' if factor >= target else 'not met'} "
              f"| {per_cycle:.1f} ({budget:.0f}) | {stages} |")
        w("")
    cyc = p("PlanCycle/fast/clutter/v10/t1")
    if cyc:
        parts = [("classification (fast)", p("Stage/Classify/fast/clutter/v10")), ("critics", p("Stage/Score/v10")),
                 ("selection", p("Stage/Select/v10"))]
        w(f"The planning cycle on the clutter scene at 10 m/s: {cyc:.2f} µs p50 against {CYCLE_P50:g} µs; its stages "
          "timed alone: " + ", ".join(f"{k} {v:.2f} µs ({100 * v / CYCLE_P50:.0f} % of the bound)" for k, v in parts if v)
          + ".\n")
    bj = os.path.join(results, "tune_200x10", "wall.json")
    if os.path.exists(bj):
        b = load(bj)
        w(f"The 200-evaluation × 10-scenario tune: {b['wall_seconds']:.1f} s on {b['jobs']} cores against ≤ "
          f"{b['target_seconds']} s: {'met' if b['wall_seconds'] <= b['target_seconds'] else 'not met'}.\n")


AGENT_STAGES = ["sense", "pack", "plan", "policy", "track"]


def agent_cycle_section(runs, w):
    """The whole agent's cycle (AgentCycle) beside the planner's (PlanCycle), scene by scene."""
    rows = [(g, scene, v) for g in CYCLE_GRIDS for scene in CYCLE_SCENES for v in CYCLE_SPEEDS
            if bench_value(runs, f"AgentCycle/fast/{scene}/v{v}/t1{g}")]
    if not rows:
        return
    w("### The agent's cycle\n")
    w("`AgentCycle/fast/<scene>/v<speed>/t1`: one `Agent::step` that plans, as the closed loop runs it (the grid "
      "handed over and packed where the planner reads, the reference window and its offset, the planner, the speed "
      "policy and its search where nothing is navigable, the tracking command), beside `PlanCycle`, the planner "
      "alone, on the same scenes; the agent's stages are means per cycle.\n")
    w("| grid | scene | v [m/s] | AgentCycle p50 / p99 [µs] | PlanCycle p50 / p99 [µs] | searched | " +
      " | ".join(f"{s} [µs]" for s in AGENT_STAGES) + " |")
    w("|---|---|---:|---:|---:|---:|" + "---:|" * len(AGENT_STAGES))
    for g, scene, v in rows:
        a, c = f"AgentCycle/fast/{scene}/v{v}/t1{g}", cycle_case("fast", scene, v, g)
        plan = bench_value(runs, c)
        plan_text = f"{plan:.2f} / {bench_value(runs, c, 'p99_us'):.2f}" if plan else "–"
        stages = " | ".join(f"{bench_value(runs, a, s + '_us') or 0:.2f}" for s in AGENT_STAGES)
        w(f"| {'400' if g else '800'} | {scene} | {v} | {bench_value(runs, a):.2f} / {bench_value(runs, a, 'p99_us'):.2f} "
          f"| {plan_text} | {'yes' if bench_value(runs, a, 'searched') else 'no'} | {stages} |")
    w("")


def ratio_floor(runs, mhz, w):
    """Where a ratio target fails: the fast cycle both ratios need, what is left of it for the
    classification once the stages every engine shares (critics, selection, timed alone) are paid,
    and the least the classification can take: one cycle for each run it cannot skip."""
    shared = [bench_value(runs, n) for n in ("Stage/Score/v10", "Stage/Select/v10")]
    if None in shared:
        return
    shared = sum(shared)
    rows = []
    for g in CYCLE_GRIDS:
        for scene in CYCLE_SCENES:
            for v in CYCLE_SPEEDS:
                fast, scalar, ref = (bench_value(runs, cycle_case(e, scene, v, g))
                                     for e in ("fast", "scalar", "reference"))
                if not (fast and scalar and ref) or (scalar / fast >= 10 and ref / fast >= 100):
                    continue
                need = min(scalar / 10, ref / 100)
                hit_runs = bench_value(runs, cycle_case("fast", scene, v, g), "first_hit_runs") or 0
                rows.append(f"| {'400' if g else '800'} | {scene} | {v} | {fast:.2f} | {need:.2f} | "
                            f"{need - shared:.2f} | {hit_runs:.0f} | {hit_runs / mhz:.2f} |")
    if not rows:
        return
    w(f"Where a ratio target is not met: the fast cycle both ratios need (the lesser of scalar/10 and "
      f"reference/100, this run); what would be left of it for the classification after the stages every "
      f"engine shares, the critics and the selection ({shared:.2f} µs timed alone, *Stages*); and the "
      f"classification's floor. Each tentacle's first chunk with a blocked cell must be read whole to find "
      f"the exact first sample: its runs (`first_hit_runs`, summed over the fan) at one CPU cycle each, "
      f"{mhz:.0f} MHz.\n")
    w("| grid | scene | v [m/s] | fast p50 [µs] | needed [µs] | left for classification [µs] | "
      "runs to read | floor at 1 run/cycle [µs] |")
    w("|---|---|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        w(r)
    w("")


def sensor_cycle(runs):
    """SensorCycle/kitti's p50 and p99 as the REPORT prints them, or None without the case."""
    p50, p99 = bench_value(runs, "SensorCycle/kitti", "p50_us"), bench_value(runs, "SensorCycle/kitti", "p99_us")
    return None if p50 is None else f"**p50 {p50:.0f} µs, p99 {p99:.0f} µs**"


def perception_section(runs, results, w):
    """Sensor to grid: the stage targets, sensor to command, and the ground model on the real frames."""
    def p(name, key="p50_us"):
        return bench_value(runs, name, key)

    if p("Stage/PointCloudToGrid/kitti") is None:
        return
    w("## Sensor to command\n")
    sc = sensor_cycle(runs)
    if sc is not None:
        w(f"`SensorCycle/kitti`: the raw KITTI cloud in memory to the ground model, the 800² grid, the bit grid, the fast")
        w(f"engine's decision on one thread at 10 m/s and the steering command: {sc}.\n")
    w("| stage (800² grid, 2 cores) | p50 [µs] | p99 [µs] | target p50 | verdict | reference ray march p50 [µs] | reference / fast |")
    w("|---|---:|---:|---:|---|---:|---:|")
    for frame in ["kitti", "nuscenes"]:
        f, f99 = p(f"Stage/PointCloudToGrid/{frame}"), p(f"Stage/PointCloudToGrid/{frame}", "p99_us")
        r = p(f"Stage/PointCloudToGrid/reference/{frame}")
        if f is None:
            continue
        ref = f"{r:.0f} | {r / f:.0f}×" if r else "– | –"
        w(f"| PointCloudToGrid/{frame} | {f:.0f} | {f99:.0f} | 1000 | {'met' if f <= 1000 else 'not met'} | {ref} |")
        g, g99 = p(f"Stage/GroundSegmentation/{frame}"), p(f"Stage/GroundSegmentation/{frame}", "p99_us")
        if g is not None:
            w(f"| GroundSegmentation/{frame} (inside the above) | {g:.0f} | {g99:.0f} | – | – | – | – |")
    ls, ls99 = p("Stage/LidarScan/g800"), p("Stage/LidarScan/g800", "p99_us")
    if ls is not None:
        cold = p("Stage/LidarScan/g800", "cold_us")
        w(f"| LidarScan/g800 (simulated 2D LIDAR) | {ls:.0f} | {ls99:.0f} | 1000 | {'met' if ls <= 1000 else 'not met'} | – | – |")
        w(f"\nThe LIDAR scan reads each cell's beam and range from a table fixed in the car's frame, computed once per")
        w(f"run; its first scan, which computes it, took {cold / 1000:.1f} ms. The beams themselves are cast analytically")
        w(f"against the world's segments and circles (no stepping).\n")
    w("### Ground model on the real frames\n")
    w("The road ahead of each frame, drawn by hand from the camera image (`scripts/study`, `--region`): its cells by")
    w("state in the grid built with the local ground model (the default) and with the flat band it replaced.\n")
    w("| frame | region x0 x1 y0 y1 [m] | model | occupied | free | unknown | chosen tentacle | fallback |")
    w("|---|---|---|---:|---:|---:|---:|---|")
    for frame in ["kitti", "nuscenes"]:
        for model, suffix in [("local", ""), ("flat", "_flat")]:
            path = os.path.join(results, "real", f"{frame}_plan{suffix}.json")
            if not os.path.exists(path):
                continue
            j = load(path)
            reg = j.get("region", {})
            box = " ".join(f"{v:g}" for v in reg.get("box", []))
            w(f"| {frame} | {box} | {model} | {reg.get('occupied')} | {reg.get('free')} | {reg.get('unknown')} | "
              f"{j['selected']} | {'yes' if j['fallback'] else 'no'} |")
    w("")
    for frame in ["kitti", "nuscenes"]:
        for suffix, label in [("", "local ground model"), ("_flat", "flat band")]:
            if os.path.exists(os.path.join(results, "real", f"{frame}_plan{suffix}.png")):
                w(f"{frame}, {label}: grid and plan, segmented returns, camera: "
                  f"![{frame} {label}](real/{frame}_plan{suffix}.png)\n")


def viewer_section(results, w):
    run = os.path.join("runs", "obstacle_avoidance_6mps_clothoid")
    if not os.path.exists(os.path.join(results, run, "viewer.html")):
        return
    w("## Run viewer\n")
    w(f"`{run}/viewer.html` (with `cycles.json` beside it): the run cycle by cycle, opened from disk with no network;")
    w("`tentacles simulate --out DIR` writes one for every run, `compare --out DIR --runs` one per run linked from")
    w("`DIR/index.html`. Here cycle 90, where no tentacle is navigable (the fallback banner): the grid the planner read")
    w("(red), the fan coloured by combined score (green best, yellow worst, grey not navigable), the chosen tentacle")
    w("(white), and the speed, steering, lateral error and yaw rate with the cycle's cursor.\n")
    if os.path.exists(os.path.join(results, run, "viewer.png")):
        w(f"![run viewer]({run}/viewer.png)\n")


def python_section(results, w):
    path = os.path.join(results, "bench", "python_overhead.json")
    if not os.path.exists(path):
        return
    cases = load(path)["cases"]
    w("## Python call overhead (`tentacles.Planner.plan`)\n")
    w("The same planner and grid timed two ways in one process (`bench/python_overhead.py`, "
      "`results/bench/python_overhead.json`): the C++ cycle alone (`Planner.bench`, timed in C++) and the Python "
      "call around it (perf_counter), alternating in blocks. The overhead is the difference of the medians: "
      "argument conversion, a planner over the shared tables per call, the GIL released and taken back, the "
      "Decision object.\n")
    w("| scene / speed | C++ cycle p50 / p99 [µs] | Python call p50 / p99 [µs] | overhead p50 [µs] |")
    w("|---|---:|---:|---:|")
    for name, c in cases.items():
        w(f"| {name} | {c['cpp_p50_us']:.2f} / {c['cpp_p99_us']:.2f} | {c['python_p50_us']:.2f} / "
          f"{c['python_p99_us']:.2f} | {c['overhead_p50_us']:.2f} |")
    w("")


def main(results):
    bench = load(os.path.join(results, "bench", "latest.json"))
    tables = load(os.path.join(results, "engine", "tables.json"))
    ctx = bench["context"]
    runs = {b["name"]: b for b in bench["benchmarks"] if b.get("run_type", "iteration") == "iteration"}
    out = []
    w = out.append
    w("# tentacles: results of the default study\n")
    w("Produced by `scripts/study`; never edited by hand. Timings come from one short benchmark run on a shared,")
    w("noisy machine: compare ratios within this run, and read medians (p50) and p99 rather than means.\n")
    study = os.path.join(results, "study.json")
    if os.path.exists(study):
        st = load(study)
        steps = ", ".join(f"{k} {v:.0f} s" for k, v in st["step_seconds"].items())
        w(f"This run ({'`scripts/study --full`: every suite whole' if st['full'] else '`scripts/study`: the default slices'}) "
          f"took {st['wall_seconds'] / 60:.1f} min on {st['provenance']['threads']} threads of {st['provenance']['cpu']} "
          f"(`results/study.json`): {steps}; the benchmarks and plots after it are not counted.\n")
    # The summary a reader can act on, from the files below.
    summary = []
    f15 = runs.get("PlanCycle/fast/empty/v15/t1", {}).get("p50_us")
    r15 = runs.get("PlanCycle/reference/empty/v15/t1", {}).get("p50_us")
    s15 = runs.get("PlanCycle/scalar/empty/v15/t1", {}).get("p50_us")
    if f15 and r15 and s15:
        summary.append(f"- **Latency**: a full planning cycle of the fast engine on the empty 800 × 800 grid at 15 m/s takes "
                       f"{f15:.1f} µs (p50), {r15 / f15:.0f}× faster than the reference engine and {s15 / f15:.0f}× faster "
                       f"than the scalar table engine in the same run; all three make identical decisions (10,000-grid test).")
    cmpj = os.path.join(results, "compare", "compare.json")
    if os.path.exists(cmpj):
        c = load(cmpj)
        done = {}
        for r in c["runs"]:
            done.setdefault(r["family"], [0, 0])
            done[r["family"]][1] += 1
            done[r["family"]][0] += bool(r["completed"]) and not r["collision"]
        summary.append("- **Shipped scenarios** (`results/compare/`): completed without collision: " +
                       ", ".join(f"{k} {v[0]}/{v[1]}" for k, v in done.items()) + ".")
        for cl in c["claims"]:
            summary.append(f"- **Claim on the shipped scenarios** — {cl['claim']}: **{cl['verdict']}** "
                           f"({cl['scenarios_compared']} scenario(s) compared; every suite pooled below).")
    tj = os.path.join(results, "tune", "tune.json")
    if os.path.exists(tj):
        t = load(tj)
        summary.append(f"- **Tuning** ({t['algorithm']}, {t['evaluations']} evaluations): training objective "
                       f"{t['train']['default']:.3g} with the paper's values → {t['train']['best']:.3g}; held-out test "
                       f"{t['test']['default']:.3g} → {t['test']['tuned']:.3g}.")
    tmd = os.path.join(results, "tune", "tune.md")
    if os.path.exists(tmd):
        for line in open(tmd).read().splitlines():
            if line.startswith("Timing (not a test)"):
                summary.append("- **Tuning speed** — " + line.replace("Timing (not a test): ", ""))
    bj = os.path.join(results, "tune_200x10", "wall.json")
    if os.path.exists(bj):
        b = load(bj)
        verdict = "meets" if b["wall_seconds"] <= b["target_seconds"] else "misses"
        summary.append(f"- **Tuning speed, measured**: {b['evaluations']} {b['algorithm']} evaluations on "
                       f"{len(b['scenarios'])} scenarios took {b['wall_seconds']:.0f} s on {b['jobs']} cores, which "
                       f"{verdict} the target of ≤ {b['target_seconds']} s (`results/tune_200x10/`; one timing "
                       "on a shared machine).")
    crj = os.path.join(results, "real", "commonroad", "compare.json")
    if os.path.exists(crj):
        cr = load(crj)["runs"]
        per = {}
        for r in cr:
            per.setdefault(r["family"], [0, 0])
            per[r["family"]][1] += 1
            per[r["family"]][0] += bool(r.get("goal_reached"))
        summary.append("- **Real data (CommonRoad 2020a)**: goal reached " +
                       ", ".join(f"{k} {v[0]}/{v[1]}" for k, v in per.items()) +
                       " (the five files of `commonroad/scenarios/`; section *Real data*; the whole corpus in "
                       "*Closed loop*).")
    mj = os.path.join(results, "mpi", "mpi_bench.json")
    if os.path.exists(mj):
        m = load(mj)
        summary.append(f"- **MPI**: `compare --mpi` speed-up from 1 to 2 ranks {m['speedup_1_to_2']:.2f} on this machine "
                       f"(median of 3); identical results to a single process.")
    cl = closed_loop(results)
    summary += closed_loop_summary(cl)
    w("## Summary\n")
    for line in summary:
        w(line)
    w("")
    w(f"- git: `{ctx.get('git_sha')}`, build type {ctx.get('build_type')}, compiler {ctx.get('compiler')}, flags `{ctx.get('flags').strip()}`")
    w(f"- CPU: {ctx.get('cpu_model')}, {ctx.get('num_cpus')} cores at {ctx.get('mhz_per_cpu')} MHz; SIMD level {ctx.get('simd_level')}")
    w(f"- fan: 41 clothoid tentacles, grid 800 × 800 of 0.25 m unless marked g400; benchmark min time per case: short run")
    w("- Google Benchmark prints that its library was built as DEBUG: that is Debian's libbenchmark package itself;")
    w("  the project's code is built Release, and every case times its own calls with steady_clock.")
    w("- The fast engine forks its 2 threads only when the union pass finds something (clutter, road, kitti): on the")
    w("  empty grid a fork/join would cost more than the whole cycle.\n")

    def p(name, key="p50_us"):
        return bench_value(runs, name, key)

    def fmt(x):
        return "–" if x is None else (f"{x:.1f}" if x >= 10 else f"{x:.2f}")

    w("## Full planning cycle (bit grid and state in, decision and steering command out)\n")
    w("p50 [µs] per engine; `fast` with 1 and 2 OpenMP threads; ratios are reference/fast and scalar/fast (t1).\n")
    w("| grid | scene | v [m/s] | reference | scalar | fast t1 (p50 / p99) | fast t2 | ref/fast | scalar/fast |")
    w("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for g in CYCLE_GRIDS:
        for scene in CYCLE_SCENES:
            for v in CYCLE_SPEEDS:
                r = p(cycle_case("reference", scene, v, g))
                s = p(cycle_case("scalar", scene, v, g))
                f1 = p(cycle_case("fast", scene, v, g))
                f1p99 = p(cycle_case("fast", scene, v, g), "p99_us")
                f2 = p(cycle_case("fast", scene, v, g, threads=2))
                ratio = lambda a: "–" if a is None or not f1 else f"{a / f1:.0f}×"
                w(f"| {'400' if g else '800'} | {scene} | {v} | {fmt(r)} | {fmt(s)} | {fmt(f1)} / {fmt(f1p99)} | {fmt(f2)} | {ratio(r)} | {ratio(s)} |")
    w("")
    sc = sensor_cycle(runs)
    if sc is not None:
        w(f"From the raw point cloud instead of the bit grid (`SensorCycle/kitti`: ground model, 800² grid, bit grid,")
        w(f"fast t1 at 10 m/s, steering command): {sc} (*Sensor to command*).\n")

    name = "PlanCycle/fast/empty/v15/t1"
    f = p(name)
    ref = p("PlanCycle/reference/empty/v15/t1")
    sc = p("PlanCycle/scalar/empty/v15/t1")
    t = tables["tables"]
    mb = t["bytes"] / 1e6
    w("## Targets (benchmarks, not tests)\n")
    w("| target | measured | verdict |")
    w("|---|---|---|")
    if f is not None:
        w(f"| fast, empty 800², 15 m/s, p50 ≤ 15 µs | {f:.2f} µs | {'met' if f <= 15 else 'not met'} |")
        if ref:
            w(f"| ≥ 100× faster than reference, same run | {ref / f:.0f}× | {'met' if ref / f >= 100 else 'not met'} |")
        if sc:
            w(f"| ≥ 5× faster than scalar, same run | {sc / f:.0f}× | {'met' if sc / f >= 5 else 'not met'} |")
    w(f"| tables for the default bins ≤ 128 MB | {mb:.1f} MB | {'met' if mb <= 128 else 'not met'} |")
    w(f"| tables build ≤ 5 s | {t['build_seconds']:.2f} s on 2 threads | {'met' if t['build_seconds'] <= 5 else 'not met'} |")
    w("")
    throughput_section(runs, results, float(ctx.get("mhz_per_cpu", 2000)), w)
    agent_cycle_section(runs, w)
    perception_section(runs, results, w)
    viewer_section(results, w)
    python_section(results, w)
    ub = runs.get(name, {}).get("union_bytes")
    if f is not None and ub:
        mhz = float(ctx.get("mhz_per_cpu", 2000))
        bw = 32.0 * mhz * 1e6  # bytes/s: 32 B per cycle from L2, one core
        bound = ub / bw * 1e6
        w("## How far from the physical bound\n")
        w(f"On the empty grid no tentacle meets an obstacle, so the whole fan's zone must be read: the fast engine")
        w(f"reads it once as the fan's union, {ub / 1024:.0f} KiB of masks and grid words. At an assumed 32 B/cycle from")
        w(f"L2 at {mhz:.0f} MHz that takes {bound:.2f} µs; the measured cycle, {f:.2f} µs, is {f / bound:.1f}× that bound.")
        w("The rest is the critics (the fan's 41 nearest reference segments in one AVX-512 batch, the clearance")
        w("looked up per sample, the min–max normalisation), the per-tentacle records (allocation and fill), the")
        w("selection and the steering command; `Stage/Score` and `Stage/Select` below time them alone.\n")
    w("## Stages\n")
    w("| stage | p50 [µs] | p99 [µs] |")
    w("|---|---:|---:|")
    for n, b in runs.items():
        if n.startswith("Stage/") and "p50_us" in b:
            w(f"| {n[6:]} | {fmt(b['p50_us'])} | {fmt(b['p99_us'])} |")
    tb = runs.get("Stage/TableBuildAll/t2/iterations:1")
    if tb:
        w(f"\nAll tables built in one call: {tb['build_s']:.2f} s, {tb['bytes_MB']:.1f} MB (runs {tb['runs_MB']:.1f}, "
          f"offsets {tb['offsets_MB']:.1f}, chunks {tb['chunks_MB']:.1f}, unions {tb['unions_MB']:.1f}, fans {tb['fans_MB']:.1f} MB).")
    w("")
    def section(rel, title, intro, after="", cut=None):
        """A section from one of the study's markdown files, when the study wrote it."""
        path = os.path.join(results, rel)
        if not os.path.exists(path):
            return
        w(f"## {title}\n")
        if intro:
            w(intro + "\n")
        with open(path) as fs:
            text = fs.read()
        w(text.split(cut)[0] if cut else text)
        if after:
            w(after + "\n")

    section("compare/compare.md", "Clothoid versus circular tentacles (closed loop, shipped scenarios)",
            "Fast engine, nearest bin, I&I controller, sensor `map`. Every run: `results/compare/compare.{json,csv}`.\n"
            "The circular fan's classification radius is 2 × vehicle width = 3.6 m (the issue's definition): its zone is\n"
            "7.2 m wide, wider than any gap in these scenarios, so the circular planner mostly stops in fallback; the claims\n"
            "are only compared where both families got past an obstacle or completed.")
    section("tracking/tracking.md", "Tracking with the default gains (K = λ = 2 1/s, ρ previewed 1 s)", "",
            after="Pure pursuit settles inside a circle by about Ld²κ/2 (Ld its look-ahead), as geometry dictates.")
    section("compare_predict_moving/compare.md", "Moving obstacles: the plain grid against `predict_moving`",
            "The same runs with the moving obstacles' predicted positions (every 0.5 s over 3 s) projected into the grid.",
            cut="\n### The paper's claims")
    section("tune/tune.md", "Offline tuning (NLopt)",
            "Train: obstacle_avoidance_6mps, narrow_gate_10mps, slalom_6mps and the random roads of seeds 1 and 2; test:\n"
            "winding_road_6mps, narrow_gate_15mps, crossing_6mps and the random roads of seeds 3 and 4 (written to\n"
            "`results/tune/scenarios/`). Tuning never sees the test set. Every evaluation: `results/tune/log.csv`; the\n"
            "summary: `results/tune/tune.json`.")
    if os.path.exists(bj):
        b = load(bj)
        section("tune_200x10/tune.md", "Tuning speed: 200 evaluations on 10 scenarios",
                f"The issue's target, measured: {b['algorithm']} for {b['evaluations']} evaluations on "
                f"{', '.join(x.removesuffix('.json') for x in b['scenarios'])} (every shipped scenario but the track laps, and\n"
                f"the random roads of seeds 1 and 2), {b['jobs']} runs in parallel. Wall time "
                f"**{b['wall_seconds']:.1f} s** (target ≤ {b['target_seconds']} s; `results/tune_200x10/wall.json`). "
                "The held-out set is\nthe random road of seed 3 only; this run is a timing, the tuning study is the one above.")
    section("mpi/mpi_bench.md", "Scaling out with MPI (`--mpi`)",
            "`scripts/mpi_bench`: the same comparison under `mpirun -np 1` and `-np 2` on this machine (results identical\n"
            "to a single process: `tests/mpi_check.py`).")
    with open(os.path.join(results, "engine", "tables.md")) as fmd:
        w("## Tables and off-bin states\n")
        w(fmd.read())
    w("## Figures\n")
    w("Fans like the paper's Fig. 3:\n\n![fans](fans/fans.png)\n")
    for name, title in [("obstacle_avoidance_6mps", "Obstacle avoidance (Fig. 7) and dynamic variables (Fig. 8)"),
                        ("narrow_gate_10mps", "The narrow gate at 10 m/s")]:
        w(f"### {title}\n")
        for fam in ["clothoid", "circular", "vh2008"]:
            d = f"runs/{name}_{fam}"
            if os.path.exists(os.path.join(results, d, "trajectory.png")):
                w(f"{fam}: ![{name} {fam}]({d}/trajectory.png)\n")
        d = f"runs/{name}_clothoid/signals.png"
        if os.path.exists(os.path.join(results, d)):
            w(f"clothoid, dynamic variables: ![signals]({d})\n")
    for name in ["kitti", "nuscenes"]:
        pj = os.path.join(results, "real", f"{name}_plan.json")
        if os.path.exists(pj):
            pl = load(pj)
            nav = sum(t["navigable"] for t in pl["tentacles"])
            w(f"### Real frame: {name} (Fig. 10)\n")
            w(f"`tentacles plan --pointcloud … --format {name} --speed 3`: {nav} of {len(pl['tentacles'])} tentacles navigable, "
              f"tentacle {pl['selected']} chosen{' (fallback)' if pl['fallback'] else ''}. Green free, red occupied, blue unknown "
              f"(counted as occupied); white: the fan, the chosen tentacle and its zone.\n")
            w(f"![{name}](real/{name}_plan.png)\n")
    closed_loop_section(cl, w)
    real_data_section(results, w)
    for d, title in [("tune/convergence.png", "Tuning convergence"), ("sweep_a0_a2/sweep.png", "Sweep a0 × a2 (obstacle avoidance, slalom)"),
                     ("sweep_dc_speed/sweep.png", "Sweep dc scale × speed (narrow gate)")]:
        if os.path.exists(os.path.join(results, d)):
            w(f"### {title}\n\n![{title}]({d})\n")
    for d in ["sweep_a0_a2", "sweep_dc_speed"]:
        sj = os.path.join(results, d, "sweep.json")
        if os.path.exists(sj):
            sw = load(sj)
            w(f"{d}: best mean objective {sw['best']:.4g} at {sw['best_at']} (every point: `results/{d}/sweep.csv`).\n")
    with open(os.path.join(results, "fans", "fan_table.md")) as fmd:
        w("")
        w(fmd.read().replace("# Fan quantities", "## Fan quantities"))
    text = "\n".join(out) + "\n"
    tmp = os.path.join(results, "REPORT.md.tmp")
    with open(tmp, "w") as fo:
        fo.write(text)
    os.replace(tmp, os.path.join(results, "REPORT.md"))


if __name__ == "__main__":
    main(sys.argv[1])
