"""The REPORT's CommonRoad corpus: success by CommonRoad's own rules (its solution checker's
verdict on each run's solution file, with the benchmark's vehicle), failures by check, and the
house rules of the same runs beside them."""
from sections.common import group
from sections.real_data import why

CHECKS = ["start", "feasible", "obstacle_collision", "boundary_collision", "goal_reached"]


def official(r):
    """The run's official verdict (metrics.json `official`), or None for a run without one."""
    return r.get("official")


def failed_checks(r):
    o = official(r)
    return [] if o is None or o["valid"] else (o.get("failed") or "").split(",")


def corpus_rates(rs):
    """Runs, official successes, house-rule successes (goal without a continuous-time contact),
    contacts, and rear-end contacts of a family's runs."""
    valid = sum(bool(official(r) and official(r)["valid"]) for r in rs)
    house = sum(bool(r.get("goal_reached")) and not r["collision"] for r in rs)
    col = sum(bool(r["collision"]) for r in rs)
    rear = sum(bool(r["collision"]) and r.get("collision_side") == "rear" for r in rs)
    return len(rs), valid, house, col, rear


def summary_line(corpus):
    parts = []
    for fam, rs in group(corpus["runs"]).items():
        n, valid, house, col, rear = corpus_rates(rs)
        parts.append(f"{fam} **{100 * valid / n:.1f} %** valid by CommonRoad's checker (the loop's checks: "
                     f"{100 * house / n:.1f} %; contact {100 * col / n:.1f} %, rear-ended {100 * rear / n:.1f} %)")
    errs = len(corpus.get("load_errors", []))
    n = len(group(corpus["runs"]).get("clothoid", []))
    return (f"- **CommonRoad corpus** ({n} scenarios run, {errs} did not load; the benchmark's BMW 320i, KS2): "
            + "; ".join(parts) + ".")


def feasibility(rs):
    pairs = sum(official(r)["pairs"] for r in rs if official(r))
    ok = sum(official(r)["feasible_pairs"] for r in rs if official(r))
    files = sum(bool(official(r)) and official(r)["pairs"] == official(r)["feasible_pairs"] for r in rs)
    return files, ok, pairs


def corpus_section(corpus, w):
    w("\n### CommonRoad corpus (`results/closed_loop/commonroad_corpus/`)\n")
    w("Every `.xml` under the data root's `commonroad/`, driven with the vehicle the benchmark names (type 2, the "
      "BMW 320i, CommonRoad's KS model and its bounds). **Success** is CommonRoad's own verdict on the run's solution "
      "file (`tentacles check-solution`, the checks of `commonroad_dc`'s solution checker at the scenario's time "
      "steps: start, KS feasibility, obstacles, road boundary, goal). Beside it, the loop's own checks of the same "
      "runs: the goal (judged at the time steps too) with no contact in continuous time (every control step, the "
      "drivable area extended 50 m past open lane ends). The house rules before this, with the project's car and "
      "the goal in continuous time, are in the README (*CommonRoad by its own rules*).\n")
    w("| family | scenarios | success (official) | loop's checks: goal, no contact | contact | rear-ended | "
      + " | ".join(f"fails {c}" for c in CHECKS) + " |")
    w("|---|---:|---:|---:|---:|---:|" + "---:|" * len(CHECKS))
    for fam, rs in group(corpus["runs"]).items():
        n, valid, house, col, rear = corpus_rates(rs)
        fails = [sum(c in failed_checks(r) for r in rs) for c in CHECKS]
        w(f"| {fam} | {n} | {100 * valid / n:.1f} % | {100 * house / n:.1f} % | {100 * col / n:.1f} % | "
          f"{100 * rear / n:.1f} % | " + " | ".join(str(f) for f in fails) + " |")
    for fam, rs in group(corpus["runs"]).items():
        files, ok, pairs = feasibility(rs)
        w(f"\n{fam}: {files} of {len(rs)} solution files KS-feasible throughout, {ok} of {pairs} pairs of states.")
        causes = {}
        for r in rs:
            if official(r) and official(r)["valid"]:
                continue
            k = why(r).split(" at ")[0].split(":")[0] or "the checker: " + ", ".join(failed_checks(r))
            causes[k] = causes.get(k, 0) + 1
        top = sorted(causes.items(), key=lambda kv: -kv[1])
        w(f"{fam}, what the runs that failed did (rules of *Real data* below): " +
          "; ".join(f"{k} ({v})" for k, v in top) + ".")
    errs = corpus.get("load_errors", [])
    if errs:
        w(f"\nFiles that did not load ({len(errs)}): " + "; ".join(f"`{e}`" for e in errs))
