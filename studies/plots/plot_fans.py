#!/usr/bin/python3
"""Draws the fans like the paper's Fig. 3 from results/fans/fans.json (written by `tentacles study`)."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, dst):
    with open(src) as f:
        data = json.load(f)
    panels = data["panels"]
    settings = sorted({(p["speed"], p["steer"]) for p in panels})
    fig, axes = plt.subplots(len(settings), 2, figsize=(11, 4.2 * len(settings)), squeeze=False)
    for row, (v, steer) in enumerate(settings):
        for col, family in enumerate(["clothoid", "circular"]):
            ax = axes[row][col]
            fan = next(p for p in panels if p["speed"] == v and p["steer"] == steer and p["family"] == family)
            for t in fan["tentacles"]:
                xs = [pt[1] for pt in t["points"]]
                ys = [pt[2] for pt in t["points"]]
                ax.plot(xs, ys, lw=0.8, color="tab:blue" if family == "clothoid" else "tab:orange")
            ax.set_title(f"{family}: v = {v:g} m/s, δ0 = {steer:g} rad, L = {fan['length']:.1f} m, Lc = {fan['collision_distance']:.1f} m")
            ax.set_xlabel("x [m] (forward)")
            ax.set_ylabel("y [m] (left)")
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(True, lw=0.3)
    sha = data["provenance"]["git_sha"][:12]
    fig.suptitle(f"Tentacle fans, clothoid vs circular (cf. Chebly et al. 2015, Fig. 3) — git {sha}")
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    fig.savefig(dst, dpi=90)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
