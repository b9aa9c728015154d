"""The REPORT's real-data section: the CommonRoad files of the data root and the race-track laps."""
import os

from sections.common import load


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
      "with `metrics.json`, `trajectory.png` and a CommonRoad `solution.xml` (KS2:SM1, the BMW 320i), judged by\n"
      "`tentacles check-solution`.\n")
    w("| scenario | family | CommonRoad's verdict | goal | time [s] | outcome and why | JB1 | SA1 | SM1 | WX1 |")
    w("|---|---|---|---|---:|---|---:|---:|---:|---:|")
    for r in runs:
        c = r.get("commonroad_costs", {})
        goal = "reached" if r.get("goal_reached") else "not reached"
        o = r.get("official")
        verdict = "–" if o is None else ("valid" if o["valid"] else "fails " + (o.get("failed") or "").replace(",", ", "))
        w(f"| {r['scenario']} | {r['family']} | {verdict} | {goal} | {r['time']:.1f} | {why(r) or 'reached the goal'} | "
          + " | ".join(f"{c.get(k, float('nan')):.4g}" for k in ["JB1", "SA1", "SM1", "WX1"]) + " |")
    for fam in ["clothoid", "circular", "vh2008"]:
        mine = [r for r in runs if r["family"] == fam]
        if mine:
            ok = [r["scenario"] for r in mine if r.get("goal_reached")]
            hit = [r["scenario"] for r in mine if r["collision"] and (r["collision_with"] or "").startswith("dynamic")]
            w(f"\n- **{fam}**: goal reached in {len(ok)} of {len(mine)} ({', '.join(ok) or 'none'}); "
              f"collided with recorded traffic in {len(hit)} ({', '.join(hit) or 'none'}).")
    w("\nThe reasons come from fixed rules on each run's metrics (`studies/plots/sections/real_data.py`, `why`): where the obstacle\n"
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
