"""The REPORT's tuned comparison: every family tuned with one budget on the CommonRoad corpus's training
half and judged on its test half, with its defaults and tuned (results/tune_families/, tune --families)."""
import os

from sections.common import load


def success(compare, fam):
    f = next(f for f in compare["families"] if f["family"] == fam)
    return f"{f['successes']}/{f['n']} ({100 * f['success_rate']:.1f} %)"


def params_cell(tune, on_bound):
    cells = []
    for name, p in tune["params"].items():
        mark = " **(on a bound)**" if name in on_bound else ""
        cells.append(f"{name} {p['start']:.3g}→{p['best']:.3g} [{p['lower']:.3g}, {p['upper']:.3g}]{mark}")
    return "; ".join(cells)


def pair_cells(pairs, fam):
    p = next((p for p in pairs if p["family"] == fam), None)
    if p is None:
        return "– | – | – | –"
    return f"{p['pairs']} | {p['better']} | {p['worse']} | {p['sign_test_p']:.3g}"


def tuned_section(results, w):
    folder = os.path.join(results, "tune_families")
    if not os.path.exists(os.path.join(folder, "families.json")):
        return
    s = load(os.path.join(folder, "families.json"))
    default = load(os.path.join(folder, "test_default", "compare.json"))
    tuned = load(os.path.join(folder, "test_tuned", "compare.json"))
    w("\n## Every family at its best: tuned with one budget (`results/tune_families/`)\n")
    w(f"Each family is tuned over its own five parameters with the same budget, {s['budget']} evaluations "
      f"({s['algorithm']}, seed {s['provenance'].get('seed', 1)}), on the CommonRoad corpus's training half "
      f"({len(s['train'])} files, the corpus in order, alternately to training and test), recorded traffic, and judged "
      f"on the test half ({len(s['test'])} files) with its defaults and tuned. The objective is the tune's "
      "(`studies/study_tune.hpp`): 1000 per run the official checker fails, plus rms lateral error, steering, "
      "steering rate, 0.1 × acceleration and jerk, and time over the duration, the mean over the set. The tentacle "
      "families tune a0, a1, a2 (normalised to sum 1), the dc scale and the Lc scale; frenet its cost weights "
      "k_jerk, k_time, k_offset, k_speed and k_lat (k_lon keeps the scale); idm_lane its IDM headway, gap, "
      "acceleration and deceleration and its lane margin. A family is only at its best where no tuned value sits "
      "on a bound: those that do are marked (a weight on its floor of 0 is a term switched off, a bound that "
      "cannot widen). `tune --families clothoid,circular,vh2008,idm_lane,frenet --suite commonroad` repeats it.\n")
    w("| family | objective, train: defaults → tuned | test: defaults → tuned | official success on the test half, "
      "defaults | tuned |\n|---|---:|---:|---:|---:|")
    tunes = {}
    for f in s["families"]:
        fam = f["family"]
        tunes[fam] = load(os.path.join(folder, f["tune"]))
        t = tunes[fam]
        w(f"| {fam} | {t['train']['default']:.1f} → {t['train']['best']:.1f} | "
          f"{t['test']['default']:.1f} → {t['test']['tuned']:.1f} | {success(default, fam)} | {success(tuned, fam)} |")
    w("\nWhat each tune found (start → best [bounds]):\n")
    for f in s["families"]:
        w(f"- **{f['family']}**: {params_cell(tunes[f['family']], f['on_bound'])}.")
    w("\nPaired on the test half against clothoid, each side with its defaults, then each side tuned (success 1/0, "
      "family − clothoid; exact sign test):\n")
    w("| family | pairs, defaults | better | worse | p | pairs, tuned | better | worse | p |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for f in s["families"]:
        if f["family"] != "clothoid":
            w(f"| {f['family']} | {pair_cells(s['against_clothoid']['defaults'], f['family'])} | "
              f"{pair_cells(s['against_clothoid']['tuned'], f['family'])} |")
    w("\nThe paper's clothoid-versus-circular claims on the test half, judged twice (paired clothoid − circular on "
      "the files both complete; `holds` needs the interval to exclude 0 as claimed and n ≥ 30):\n")
    w("| claim | pairs, defaults | verdict, defaults | pairs, tuned | verdict, tuned |\n|---|---:|---|---:|---|")
    for a, b in zip(default["claims"], tuned["claims"]):
        w(f"| {a['claim']} | {a['scenarios_compared']} | {a['verdict']} | {b['scenarios_compared']} | {b['verdict']} |")
    if s.get("load_errors"):
        w(f"\nFiles that did not load, left out: {len(s['load_errors'])} (`families.json`).")
    w("")
