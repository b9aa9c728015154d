#!/usr/bin/python3
"""Plots DIR/sweep.json: a line plot for a 1-D sweep, a heatmap for a 2-D one -> DIR/sweep.png."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(d):
    with open(os.path.join(d, "sweep.json")) as f:
        s = json.load(f)
    axes = s["axes"]
    pts = s["points"]
    fig, ax = plt.subplots(figsize=(7, 5))
    if len(axes) == 1:
        a = axes[0]["name"]
        ax.plot([p[a] for p in pts], [p["objective"] for p in pts], "o-")
        ax.set_xlabel(a)
        ax.set_ylabel("mean objective (lower is better)")
        ax.set_yscale("symlog", linthresh=10)
    else:
        a, b = axes[0]["name"], axes[1]["name"]
        xs = sorted({p[a] for p in pts})
        ys = sorted({p[b] for p in pts})
        grid = [[next(p["objective"] for p in pts if p[a] == x and p[b] == y) for x in xs] for y in ys]
        import math
        im = ax.imshow([[math.log10(max(v, 1e-3)) for v in row] for row in grid], origin="lower", aspect="auto",
                       extent=[xs[0], xs[-1], ys[0], ys[-1]] if len(xs) > 1 and len(ys) > 1 else None, cmap="viridis")
        fig.colorbar(im, ax=ax, label="log10 mean objective")
        ax.set_xlabel(a)
        ax.set_ylabel(b)
    ax.set_title(f"sweep on {', '.join(s['scenarios'])} — git {s['provenance']['git_sha'][:10]}", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "sweep.png"), dpi=90)


if __name__ == "__main__":
    main(sys.argv[1])
