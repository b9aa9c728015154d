#!/usr/bin/python3
"""Plots the convergence of a tuning run from DIR/log.csv -> DIR/convergence.png."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(d):
    rows = list(csv.DictReader(open(os.path.join(d, "log.csv"))))
    f = [float(r["objective"]) for r in rows]
    best = []
    for v in f:
        best.append(min(v, best[-1]) if best else v)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(range(len(f)), f, ".", label="evaluation")
    ax.plot(range(len(best)), best, "-", label="best so far")
    ax.axhline(f[0], color="gray", lw=0.8, ls="--", label="paper's defaults (evaluation 0)")
    ax.set_yscale("symlog", linthresh=10)
    ax.set_xlabel("evaluation")
    ax.set_ylabel("mean training objective")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, "convergence.png"), dpi=90)


if __name__ == "__main__":
    main(sys.argv[1])
