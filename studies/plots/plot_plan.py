#!/usr/bin/python3
"""Draws one plan like the paper's Fig. 10: the ego grid (free, occupied, unknown), the fan, the
chosen tentacle and its classification zone, and the camera image beside it.
Usage: plot_plan.py PLAN.json OUT.png [CAMERA_IMAGE]"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402


# The point classes of ground.hpp (PointClass), in its order.
CLASSES = [("ground", "#3a9d3a"), ("obstacle", "#d62728"), ("overhang", "#999999"), ("ego", "#000000"),
           ("low", "#e6b800")]


def draw_returns(ax, returns, view, model):
    """The segmented returns from above: each class in its colour."""
    for c, (name, colour) in enumerate(CLASSES):
        pts = [q for q in returns if q[2] == c]
        if pts:
            ax.scatter([q[0] for q in pts], [q[1] for q in pts], s=1.5, c=colour, lw=0,
                       label=f"{name} ({len(pts)})")
    ax.set_xlim(view[0], view[1]); ax.set_ylim(view[2], view[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (forward)"); ax.set_ylabel("y [m] (left)")
    ax.set_title(f"segmented returns in view (ground model: {model})", fontsize=9)
    ax.legend(loc="upper right", fontsize=8, markerscale=6)


def main(plan_path, out, camera=None):
    with open(plan_path) as f:
        p = json.load(f)
    g = p["grid"]
    nx, ny, res, ox, oy = g["nx"], g["ny"], g["resolution"], g["origin_x"], g["origin_y"]
    cells = g["cells"]  # rows from iy = 0 upward: 0 free, 1 occupied, 2 unknown
    view = p["view"]  # [xmin, xmax, ymin, ymax]
    i0 = max(0, int((view[0] - ox) / res)); i1 = min(nx, int((view[1] - ox) / res))
    j0 = max(0, int((view[2] - oy) / res)); j1 = min(ny, int((view[3] - oy) / res))
    img = [[cells[j][i] for i in range(i0, i1)] for j in range(j0, j1)]
    returns = p.get("returns")
    ncols = 1 + (1 if camera else 0) + (1 if returns else 0)
    fig, axes = plt.subplots(1, ncols, figsize=(8 * ncols, 7), squeeze=False)
    ax = axes[0][0]
    cmap = ListedColormap(["#3a9d3a", "#d62728", "#1f5fbf"])  # green free, red occupied, blue unknown (Fig. 2)
    ax.imshow(img, origin="lower", cmap=cmap, vmin=0, vmax=2, interpolation="nearest",
              extent=[ox + i0 * res, ox + i1 * res, oy + j0 * res, oy + j1 * res])
    for t in p["tentacles"]:
        ax.plot([q[0] for q in t], [q[1] for q in t], color="white", lw=0.4, alpha=0.5)
    sel = p["selected_points"]
    ax.plot([q[0] for q in sel], [q[1] for q in sel], color="white", lw=2.0)
    # The support area (classification zone) of the chosen tentacle, like Fig. 10a's white area.
    for q in sel[::4]:
        ax.add_patch(plt.Circle((q[0], q[1]), p["dc"], color="white", alpha=0.12, lw=0))
    ax.set_xlim(view[0], view[1]); ax.set_ylim(view[2], view[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (forward)"); ax.set_ylabel("y [m] (left)")
    ax.set_title(f"{p['source']}: v = {p['speed']} m/s, tentacle {p['selected']}"
                 f"{' (fallback)' if p['fallback'] else ''}, dc = {p['dc']:.2f} m", fontsize=9)
    if returns:
        draw_returns(axes[0][1], returns["points"], view, returns["ground_model"])
    if camera:
        cam = axes[0][ncols - 1]
        cam.imshow(mpimg.imread(camera))
        cam.axis("off")
        cam.set_title("camera", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main(*sys.argv[1:])
