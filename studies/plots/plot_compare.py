#!/usr/bin/python3
"""Plots DIR/compare.json: the success rate per family with its Wilson 95 % interval
(DIR/compare_success.png), and per claim the distribution of the paired differences of each
metric, clothoid − circular, with the median and its bootstrap interval (DIR/compare_pairs.png)."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def success(d, out):
    fams = d["families"]
    fig, ax = plt.subplots(figsize=(1.4 * len(fams) + 2, 4))
    rates = [100 * f["success_rate"] for f in fams]
    # Clamped at 0: at a rate of 0 or 1 the interval's end equals the rate up to rounding.
    lo = [max(0.0, 100 * (f["success_rate"] - f["success_wilson_95"][0])) for f in fams]
    hi = [max(0.0, 100 * (f["success_wilson_95"][1] - f["success_rate"])) for f in fams]
    x = range(len(fams))
    ax.bar(x, rates, yerr=[lo, hi], capsize=5, color="#4c72b0")
    ax.set_xticks(list(x), [f"{f['family']}\n(n = {f['n']})" for f in fams], fontsize=8)
    ax.set_ylabel("success rate [%] (Wilson 95 % interval)")
    ax.set_ylim(0, 100)
    ax.set_title(f"success per family — git {d['provenance']['git_sha'][:10]}", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "compare_success.png"), dpi=90)
    plt.close(fig)


def differences(claim, metric):
    """The paired differences of one metric: a row's own difference, or clothoid − circular."""
    d = []
    for row in claim["figures"]:
        if "why_not_compared" in row:
            continue
        if "difference" in row:
            d.append(row["difference"])
        elif isinstance(row.get(metric), dict):
            d.append(row[metric]["clothoid"] - row[metric]["circular"])
    return d


def pairs(d, out):
    panels = [(c, m, s) for c in d["claims"] for m, s in c["statistics"].items()]
    if not panels:
        return
    fig, axes = plt.subplots(1, len(panels), figsize=(3.2 * len(panels), 3.6), squeeze=False)
    for ax, (claim, metric, st) in zip(axes[0], panels):
        diff = differences(claim, metric)
        if diff:
            ax.hist(diff, bins=min(30, max(5, len(diff) // 3)), color="#999999")
        ax.axvline(0.0, color="black", lw=0.8)
        if st.get("median_difference") is not None:
            ax.axvline(st["median_difference"], color="#c44e52", lw=1.5, label="median")
            lo, hi = st["interval_95"]
            ax.axvspan(lo, hi, color="#c44e52", alpha=0.2, label="95 % interval")
            ax.legend(fontsize=7)
        ax.set_title(f"{metric}: {st['verdict']} (n = {st['n']})", fontsize=8)
        ax.set_xlabel("clothoid − circular", fontsize=8)
        ax.tick_params(labelsize=7)
    fig.suptitle(f"paired differences per claim — git {d['provenance']['git_sha'][:10]}", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "compare_pairs.png"), dpi=90)
    plt.close(fig)


def main(out):
    with open(os.path.join(out, "compare.json")) as f:
        d = json.load(f)
    success(d, out)
    pairs(d, out)


if __name__ == "__main__":
    main(sys.argv[1])
