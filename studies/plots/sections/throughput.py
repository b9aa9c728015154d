"""The REPORT's throughput section: the fast cycle on every scene, the ratio floor, the closed loop's stages and the agent's cycle."""
import os

from sections.common import CYCLE_GRIDS, CYCLE_P50, CYCLE_P99, CYCLE_SCENES, CYCLE_SPEEDS, bench_value, cycle_case, load


LOOP_FACTOR = {"map": 1000.0, "lidar": 200.0}  # the closed loop's real-time factors
LOOP_STAGES = ["sense", "predict", "pack", "plan", "policy", "track", "check", "measure", "step"]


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
