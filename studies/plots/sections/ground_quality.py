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
    pitched_table(results, w)
    cpu = rows[0][2]["provenance"].get("cpu", "")
    w(f"Measured here on {cpu} (`results/ground/*.json` record the commit, build and parameters).\n")


def pitched_table(results, w):
    """F1 by the Patchwork protocol with the scans turned about the sensor's y axis (`ground-eval --pitch`)."""
    pitches = [0, 2, 4, 6]
    table = {}
    for model in MODELS:
        for pitch in pitches:
            name = f"{model}_patchwork.json" if pitch == 0 else f"{model}_patchwork_pitch{pitch}.json"
            path = os.path.join(results, "ground", name)
            if os.path.exists(path):
                table[model, pitch] = load(path)["total"]
    if not any(pitch for _, pitch in table):
        return
    w("The same frames turned about the sensor's y axis before the model sees them, the ground ahead rising as")
    w("before an uphill road (`ground-eval --pitch`); the labels, and the protocol's vegetation cut, stay the")
    w("scan's as recorded. F1 [%] (recall in brackets), Patchwork protocol:\n")
    w("| model | " + " | ".join(f"{p}°" for p in pitches) + " |")
    w("|---|" + "---:|" * len(pitches))
    for model in MODELS:
        cells = [f"{table[model, p]['f1']:.2f} ({table[model, p]['recall']:.1f})" if (model, p) in table else "–"
                 for p in pitches]
        w(f"| {model} | " + " | ".join(cells) + " |")
    w("")
