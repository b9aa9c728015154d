#!/usr/bin/python3
"""Run a real CommonRoad scenario in closed loop and plot the ego trajectory, coloured by speed.

Usage: PYTHONPATH=build/release/python python3 examples/python/commonroad_run.py [SCENARIO.xml] [OUT.png]
(default: the data root's commonroad/scenarios/ARG_Carcarana-4_5_T-1.xml; the data root is
$TENTACLES_DATA_ROOT, else ../shared/datasets beside the repository)
"""
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import tentacles  # noqa: E402

root = pathlib.Path(os.environ.get("TENTACLES_DATA_ROOT",
                                   pathlib.Path(__file__).resolve().parents[3] / "shared" / "datasets"))
scenario = sys.argv[1] if len(sys.argv) > 1 else str(root / "commonroad/scenarios/ARG_Carcarana-4_5_T-1.xml")
metrics, traj = tentacles.simulate(scenario, family="clothoid")
print(f"{metrics['scenario']}: goal {'reached' if metrics.get('goal_reached') else 'not reached'}, "
      f"collision {metrics['collision']}, {metrics['distance']:.0f} m in {metrics['time']:.1f} s, "
      f"{metrics['plan_cycles']} planning cycles")

fig, ax = plt.subplots(figsize=(8, 4))
sc = ax.scatter(traj["x"], traj["y"], c=traj["v"], s=2, cmap="viridis")
fig.colorbar(sc, label="speed [m/s]")
ax.set_aspect("equal")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title(metrics["scenario"])
out = sys.argv[2] if len(sys.argv) > 2 else "commonroad_run.png"
fig.savefig(out, dpi=120, bbox_inches="tight")
print(f"wrote {out}")
