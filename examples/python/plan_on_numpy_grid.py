#!/usr/bin/python3
"""Plan one cycle on a numpy occupancy grid and plot the fan (navigable tentacles green, the
chosen one thick, blocked ones red), with matplotlib.

Usage: PYTHONPATH=build/release/python python3 examples/python/plan_on_numpy_grid.py [OUT.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tentacles  # noqa: E402

# A 100 m × 100 m grid of 0.25 m cells centred on the car (0 free, 1 occupied, 2 unknown), with a
# three-lane road 10.5 m wide along x and a parked car-sized block in it 30 m ahead.
n, res = 400, 0.25
origin = (-50.0, -50.0)
y = origin[1] + (np.arange(n) + 0.5) * res
x = origin[0] + (np.arange(n) + 0.5) * res
grid = np.zeros((n, n), np.uint8)
grid[np.abs(y) > 5.25, :] = 1
block = (np.abs(y[:, None] - 0.8) < 1.0) & (np.abs(x[None, :] - 30.0) < 2.3)
grid[block] = 1

d = tentacles.plan(tentacles.Grid.from_numpy(grid, res, origin), speed=6.0, steer=0.0)
print(f"selected tentacle {d.selected}, fallback {d.fallback}, {int(d.navigable.sum())} of "
      f"{len(d.navigable)} navigable, Lc = {d.fan.collision_distance:.1f} m, dc = {d.fan.dc:.2f} m")

fig, ax = plt.subplots(figsize=(7, 5))
ax.imshow(grid == 1, origin="lower", cmap="Greys", extent=(origin[0], origin[0] + n * res, origin[1], origin[1] + n * res))
for t, ok in zip(d.fan.tentacles, d.navigable):
    p = t.points(0.5)
    ax.plot(p[:, 1], p[:, 2], color="tab:green" if ok else "tab:red", lw=0.7)
chosen = d.fan.tentacles[d.selected].points(0.5)
ax.plot(chosen[:, 1], chosen[:, 2], color="tab:blue", lw=2.5, label=f"selected {d.selected}")
ax.set_xlim(-5, 45)
ax.set_ylim(-12, 12)
ax.set_aspect("equal")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.legend(loc="upper left")
out = sys.argv[1] if len(sys.argv) > 1 else "plan_on_numpy_grid.png"
fig.savefig(out, dpi=120, bbox_inches="tight")
print(f"wrote {out}")
