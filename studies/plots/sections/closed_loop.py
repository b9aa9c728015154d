"""The REPORT's closed-loop section and summary lines: every suite, its family table and the paper's claims."""
import os

from sections.common import counts, group, load, outcome
from sections import commonroad


def closed_loop(results):
    """The closed-loop figures per family: shipped scenarios, track laps, CommonRoad corpus."""
    out = {}
    for name, sub in [("shipped", "compare"), ("tracks", "closed_loop/tracks"),
                      ("corpus", "closed_loop/commonroad_corpus"),
                      ("corpus_reactive", "closed_loop/commonroad_corpus_reactive"), ("roads", "closed_loop/roads"),
                      ("gates", "closed_loop/gates"), ("all", "closed_loop/all")]:
        path = os.path.join(results, sub, "compare.json")
        if os.path.exists(path):
            out[name] = load(path)
    return out


def lap_figures(rs):
    """The completed laps of a family's runs, and their mean speed [m/s] (None without a lap)."""
    laps = [r for r in rs if outcome(r) == "completed"]
    return laps, (sum(r["distance"] / r["time"] for r in laps) / len(laps) if laps else None)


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
        lines.append(commonroad.summary_line(cl["corpus"]))
    if "corpus_reactive" in cl:
        lines.append(commonroad.summary_line(cl["corpus_reactive"], "reactive traffic"))
    if "all" in cl:
        lines.append("- **The paper's claims, every closed-loop suite pooled** (clothoid − circular, paired): " +
                     "; ".join(f"{c['claim'].split(':')[0].split(',')[0]}: **{c['verdict']}** "
                               f"({c['scenarios_compared']} pairs, carried by "
                               f"{(c.get('ablation') or {}).get('carried_by', '?')})" for c in cl["all"]["claims"]) + ".")
    return lines


def split(f, key, count):
    """'k of n' over the passable or impassable scenarios of a family's row, '–' off a road."""
    return f"{f[key][count]} of {f[key]['n']}" if key in f else "–"


def family_table(compare, w):
    """Success per family with its Wilson interval, collision and stop rates, and success over the
    passable roads beside safe stops over the impassable ones (compare.json)."""
    w("| family | n | successes | success rate | Wilson 95 % | collision | stopped | passable: successes | "
      "impassable: safe stops |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for f in compare["families"]:
        lo, hi = f["success_wilson_95"]
        w(f"| {f['family']} | {f['n']} | {f['successes']} | {100 * f['success_rate']:.1f} % | "
          f"[{100 * lo:.1f}, {100 * hi:.1f}] % | {100 * f['collision_rate']:.1f} % | {100 * f['stop_rate']:.1f} % | "
          f"{split(f, 'passable', 'successes')} | {split(f, 'impassable', 'safe_stops')} |")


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
    if "shipped" in cl:
        jerk_table(cl["shipped"]["runs"], w)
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
        commonroad.corpus_section(cl["corpus"], w)
        claims_with_statistics(cl["corpus"]["claims"], w, "the corpus")
        w("\n![success per family](closed_loop/commonroad_corpus/compare_success.png)\n")
        w("![paired differences per claim](closed_loop/commonroad_corpus/compare_pairs.png)")
    if "corpus" in cl and "corpus_reactive" in cl:
        commonroad.traffic_section(cl["corpus"], cl["corpus_reactive"], w)
        claims_with_statistics(cl["corpus_reactive"]["claims"], w, "the corpus with reactive traffic")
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
    w(text + " Passable: beside every obstacle a free width of 2 dc_min + a cell (3.05 m) remains "
      "(`studies/passability.hpp`); on an impassable one a safe stop is the right outcome.\n")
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


def jerk_table(runs, w):
    """Longitudinal and lateral jerk apart, rms and max, at the control rate (10 ms) and from the
    accelerations every plan period (0.1 s), for the clothoid runs of the shipped scenarios."""
    w("\nJerk of the clothoid runs, longitudinal and lateral apart [m/s³]: rms / max at the control rate (10 ms), "
      "and from the accelerations every plan period (0.1 s). The adaptive policy's command is jerk-limited "
      "(`speed_policy` `jerk_max` 3, `brake_jerk_max` 10; an emergency fallback brakes at once) and the car's "
      "longitudinal actuator lags (`vehicle` `accel_time_constant` 0.3 s); the paper-figure scenarios keep the "
      "paper's constant speed and a car without lag.\n")
    w("| scenario | policy | longitudinal, 10 ms | longitudinal, 0.1 s | lateral, 10 ms | lateral, 0.1 s |")
    w("|---|---|---:|---:|---:|---:|")
    for r in runs:
        if r["family"] != "clothoid":
            continue
        lo, la = r["long_jerk"], r["lat_jerk"]
        policy = "constant" if r["scenario"] in PAPER else "adaptive"
        w(f"| {r['scenario']} | {policy} | {lo['rms']:.2f} / {lo['max']:.1f} | {lo['rms_plan']:.2f} / {lo['max_plan']:.1f} | "
          f"{la['rms']:.2f} / {la['max']:.1f} | {la['rms_plan']:.2f} / {la['max_plan']:.1f} |")


PAPER = {"obstacle_avoidance_6mps", "narrow_gate_10mps", "narrow_gate_15mps", "winding_road_6mps"}
