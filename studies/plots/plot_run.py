#!/usr/bin/python3
"""Plots one closed-loop run from its folder (snapshots.json, trajectory.csv, metrics.json):
trajectory.png (road, obstacles, reference, a few planned fans, like the paper's Fig. 7) and
signals.png (yaw rate, sideslip, steering and lateral error over time, like Fig. 8)."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def main(d):
    with open(os.path.join(d, "snapshots.json")) as f:
        snap = json.load(f)
    with open(os.path.join(d, "metrics.json")) as f:
        metrics = json.load(f)
    rows = list(csv.DictReader(open(os.path.join(d, "trajectory.csv"))))
    t = [float(r["t"]) for r in rows]
    x = [float(r["x"]) for r in rows]
    y = [float(r["y"]) for r in rows]
    world = snap["world"]

    fig, ax = plt.subplots(figsize=(12, 5))
    crop = world.get("map_crop")
    if crop:  # an occupancy map (ROS map_server): blocked cells dark
        img = [[int(c) for c in row] for row in crop["rows"]]
        h, w_ = len(img), len(img[0]) if img else 0
        ax.imshow(img, origin="lower", cmap="Greys", vmin=0, vmax=1.5, interpolation="nearest",
                  extent=[crop["x0"], crop["x0"] + w_ * crop["step"], crop["y0"], crop["y0"] + h * crop["step"]])
    lanes = world.get("lanes", [])
    for lane in lanes:  # CommonRoad lanelets: the drivable area
        ax.add_patch(patches.Polygon(lane, facecolor="0.88", edgecolor="0.8", lw=0.2))
    for poly in world.get("obstacles_end", []):  # recorded traffic at the run's end
        ax.add_patch(patches.Polygon(poly, facecolor="none", edgecolor="darkred", lw=1.0))
    for o in world.get("obstacles", []):
        wp = o.get("waypoints", [])
        if wp:
            ax.plot([w[1] for w in wp], [w[2] for w in wp], ":", color="tab:red", lw=0.6)
    for key, style in [("road_left", "k-"), ("road_right", "k-")]:
        pts = world.get(key, [])
        if pts:
            closed = world.get("road", {}).get("closed", False)
            pts = pts + ([pts[0]] if closed else [])
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, lw=1)
    ref = world.get("reference", [])
    ax.plot([p[0] for p in ref], [p[1] for p in ref], "g--", lw=0.8, label="reference")
    for o in world.get("obstacles", []):
        if o["shape"] == "circle":
            ax.add_patch(patches.Circle(o["center"], o["radius"], color="tab:red", alpha=0.6))
        elif o["shape"] == "rectangle":
            import math
            c, L, W, h = o["center"], o["length"], o["width"], o.get("heading", 0.0)
            corners = []
            for sx, sy in [(1, 1), (-1, 1), (-1, -1), (1, -1)]:
                corners.append((c[0] + sx * L / 2 * math.cos(h) - sy * W / 2 * math.sin(h),
                                c[1] + sx * L / 2 * math.sin(h) + sy * W / 2 * math.cos(h)))
            ax.add_patch(patches.Polygon(corners, color="tab:red", alpha=0.6))
        else:
            ax.add_patch(patches.Polygon(o["points"], color="tab:red", alpha=0.6))
    for s in snap["snapshots"][:: max(1, len(snap["snapshots"]) // 6)]:
        for i, tent in enumerate(s["tentacles"]):
            col = "tab:orange" if i == s["selected"] else "tab:blue"
            ax.plot([p[0] for p in tent], [p[1] for p in tent], color=col, lw=1.2 if i == s["selected"] else 0.3,
                    alpha=0.9 if i == s["selected"] else 0.4)
    ax.plot(x, y, "m-", lw=1.5, label="vehicle (CoG)")
    ax.set_aspect("equal", adjustable="datalim")
    if lanes:  # a city map: frame the run, not the whole map
        span = max(max(x) - min(x), max(y) - min(y), 40.0) / 2 + 25.0
        cx, cy = (max(x) + min(x)) / 2, (max(y) + min(y)) / 2
        ax.set_xlim(cx - span * 2.4, cx + span * 2.4)
        ax.set_ylim(cy - span, cy + span)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    outcome = "collision: " + str(metrics["collision_with"]) if metrics["collision"] else ("completed" if metrics["completed"] else "not completed")
    if "goal_reached" in metrics:
        outcome += "; goal " + ("reached" if metrics["goal_reached"] else "not reached")
    ax.set_title(f"{metrics['scenario']} — {metrics['family']} — {outcome}")
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "trajectory.png"), dpi=90)
    plt.close(fig)

    fig, axes = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
    import math
    series = [("yaw_rate", "yaw rate [deg/s]", 180 / math.pi), ("beta", "sideslip [deg]", 180 / math.pi),
              ("steer", "steering [deg]", 180 / math.pi), ("e", "lateral error to tentacle [m]", 1.0)]
    for ax, (key, label, scale) in zip(axes, series):
        ax.plot(t, [float(r[key]) * scale for r in rows], lw=1)
        ax.set_ylabel(label)
        ax.grid(True, lw=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{metrics['scenario']} — {metrics['family']}")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "signals.png"), dpi=90)
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
