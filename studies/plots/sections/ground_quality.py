"""The REPORT's ground-quality section: each ground model judged per point on the SemanticKITTI frames, by
each protocol, with its time per frame, beside Patchwork++'s published figures."""
import os

from sections.common import load

MODELS = ["zones", "local", "flat"]
PROTOCOLS = ["patchwork", "strict"]


def ground_quality_section(results, w):
    """One row per model and protocol, from results/ground/ (`tentacles ground-eval --json`)."""
    rows = []
    for model in MODELS:
        for protocol in PROTOCOLS:
            path = os.path.join(results, "ground", f"{model}_{protocol}.json")
            if os.path.exists(path):
                rows.append((model, protocol, load(path)))
    if not rows:
        return
    frames = rows[0][2]["frames"]
    points = sum(f["points"] for f in frames)
    w("## Ground segmentation on labelled frames\n")
    w(f"`tentacles ground-eval` on the {len(frames)} SemanticKITTI frame(s) of the data root ({points:,} points), per point")
    w("against the labels, ground the positive class. Patchwork protocol: road, parking, sidewalk, other-ground,")
    w("lane-marking, terrain, and vegetation below z = −1.3 m; strict: the road surface only; unlabeled and outlier")
    w("points left out. Time: `segment_ground` on one thread, p50 and p99 over the repeats of every frame. Straight")
    w("tentacle: the clothoid fan's at 3 m/s on the model's grid, where the labels leave its zone free.\n")
    w("| model | protocol | precision [%] | recall [%] | F1 [%] | p50 [ms] | p99 [ms] | straight tentacle navigable where free |")
    w("|---|---|---:|---:|---:|---:|---:|---|")
    for model, protocol, j in rows:
        t, tm = j["total"], j["time"]
        free = [f["corridor"] for f in j["frames"] if f["corridor"]["labelled_free"]]
        nav = f"{sum(k['navigable'] for k in free)} of {len(free)}"
        w(f"| {model}{' (default)' if model == 'zones' else ''} | {protocol} | {t['precision']:.2f} | {t['recall']:.2f} | "
          f"{t['f1']:.2f} | {tm['p50_us'] / 1000:.3f} | {tm['p99_us'] / 1000:.3f} | {nav} |")
    w("| Patchwork++, published (Lee et al., RA-L 2022: SemanticKITTI 00–10, one thread of an i7-12700) | patchwork "
      "| 94.9 | 98.2 | 96.5 | 8.9 | – | – |")
    w("")
    cpu = rows[0][2]["provenance"].get("cpu", "")
    w(f"Measured here on {cpu} (`results/ground/*.json` record the commit, build and parameters).\n")
