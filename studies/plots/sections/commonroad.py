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


def summary_line(corpus, traffic="recorded traffic"):
    parts = []
    for fam, rs in group(corpus["runs"]).items():
        n, valid, house, col, rear = corpus_rates(rs)
        parts.append(f"{fam} **{100 * valid / n:.1f} %** valid by CommonRoad's checker (the loop's checks: "
                     f"{100 * house / n:.1f} %; contact {100 * col / n:.1f} %, rear-ended {100 * rear / n:.1f} %)")
    errs = len(corpus.get("load_errors", []))
    n = len(group(corpus["runs"]).get("clothoid", []))
    return (f"- **CommonRoad corpus, {traffic}** ({n} scenarios run, {errs} did not load; the benchmark's BMW 320i, KS2): "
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


def contact_kinds(rs):
    """Contacts by who drove into whom: the ego into a vehicle ahead (front), another into the ego
    from behind (rear) or beside it (side), a standing obstacle, the road edge."""
    kinds = {"front": 0, "rear": 0, "side": 0, "standing": 0, "road edge": 0}
    for r in rs:
        if not r["collision"]:
            continue
        if not r.get("collision_side"):
            kinds["road edge"] += 1
        elif not r.get("collision_moving"):
            kinds["standing"] += 1
        else:
            kinds[r["collision_side"]] += 1
    return kinds


def traffic_section(recorded, reactive, w):
    w("\n### Recorded and reactive traffic (`results/closed_loop/commonroad_corpus_reactive/`)\n")
    w("The same corpus, agents and rules, once with the recorded vehicles replayed (nuPlan's CLS-NR) and once "
      "reactive (CLS-R): each keeps its recorded path and replays its recording until the ego, or a vehicle that "
      "has left its own recording, is ahead on that path within IDM's desired gap; from then on its speed follows "
      "IDM toward its recorded speed (nuPlan's equations, clamp and parameters: s0 1 m, T 1.5 s, a 1 m/s², "
      "b 2 m/s², `traffic` in `config`). The official verdict judges a reactive run against the obstacles as they "
      "drove. Contacts by who drove into whom: the ego into a moving vehicle ahead (front), another into the ego "
      "from behind (rear) or beside it (side).\n")
    w("| family | success, recorded | success, reactive | rear-ended, recorded | rear-ended, reactive | "
      "front, recorded | front, reactive | side, recorded | side, reactive | vehicles that reacted |")
    w("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    rec, rea = group(recorded["runs"]), group(reactive["runs"])
    for fam in rec:
        a, b = rec[fam], rea.get(fam, [])
        if not b:
            continue
        ka, kb = contact_kinds(a), contact_kinds(b)
        va, vb = corpus_rates(a)[1], corpus_rates(b)[1]
        reacted = sum(r.get("reacting_vehicles", 0) for r in b)
        w(f"| {fam} | {100 * va / len(a):.1f} % | {100 * vb / len(b):.1f} % | {100 * ka['rear'] / len(a):.1f} % | "
          f"{100 * kb['rear'] / len(b):.1f} % | {ka['front']} | {kb['front']} | {ka['side']} | {kb['side']} | "
          f"{reacted} |")
