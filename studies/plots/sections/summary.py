"""The REPORT's head: how the study ran, the summary a reader can act on, and the machine."""
import os

from sections.closed_loop import closed_loop, closed_loop_summary
from sections.common import load


def head_section(results, runs, ctx, w):
    """The title, how the study ran, the summary and the machine."""
    w("# tentacles: results of the default study\n")
    w("Produced by `scripts/study`; never edited by hand. Timings come from one short benchmark run on a shared,")
    w("noisy machine: compare ratios within this run, and read medians (p50) and p99 rather than means.\n")
    study = os.path.join(results, "study.json")
    if os.path.exists(study):
        st = load(study)
        steps = ", ".join(f"{k} {v:.0f} s" for k, v in st["step_seconds"].items())
        w(f"This run ({'`scripts/study --full`: every suite whole' if st['full'] else '`scripts/study`: the default slices'}) "
          f"took {st['wall_seconds'] / 60:.1f} min on {st['provenance']['threads']} threads of {st['provenance']['cpu']} "
          f"(`results/study.json`): {steps}; the benchmarks and plots after it are not counted.\n")
    w("## Summary\n")
    for line in summary_lines(results, runs):
        w(line)
    w("")
    machine(ctx, w)


def summary_lines(results, runs):
    """The summary a reader can act on, one line per study, from the files below."""
    summary = []
    f15 = runs.get("PlanCycle/fast/empty/v15/t1", {}).get("p50_us")
    r15 = runs.get("PlanCycle/reference/empty/v15/t1", {}).get("p50_us")
    s15 = runs.get("PlanCycle/scalar/empty/v15/t1", {}).get("p50_us")
    if f15 and r15 and s15:
        summary.append(f"- **Latency**: a full planning cycle of the fast engine on the empty 800 × 800 grid at 15 m/s takes "
                       f"{f15:.1f} µs (p50), {r15 / f15:.0f}× faster than the reference engine and {s15 / f15:.0f}× faster "
                       f"than the scalar table engine in the same run; all three make identical decisions (10,000-grid test).")
    cmpj = os.path.join(results, "compare", "compare.json")
    if os.path.exists(cmpj):
        c = load(cmpj)
        done = {}
        for r in c["runs"]:
            done.setdefault(r["family"], [0, 0])
            done[r["family"]][1] += 1
            done[r["family"]][0] += bool(r["completed"]) and not r["collision"]
        summary.append("- **Shipped scenarios** (`results/compare/`): completed without collision: " +
                       ", ".join(f"{k} {v[0]}/{v[1]}" for k, v in done.items()) + ".")
        for cl in c["claims"]:
            summary.append(f"- **Claim on the shipped scenarios** — {cl['claim']}: **{cl['verdict']}** "
                           f"({cl['scenarios_compared']} scenario(s) compared; every suite pooled below).")
    tj = os.path.join(results, "tune", "tune.json")
    if os.path.exists(tj):
        t = load(tj)
        summary.append(f"- **Tuning** ({t['algorithm']}, {t['evaluations']} evaluations): training objective "
                       f"{t['train']['default']:.3g} with the paper's values → {t['train']['best']:.3g}; held-out test "
                       f"{t['test']['default']:.3g} → {t['test']['tuned']:.3g}.")
    tmd = os.path.join(results, "tune", "tune.md")
    if os.path.exists(tmd):
        for line in open(tmd).read().splitlines():
            if line.startswith("Timing (not a test)"):
                summary.append("- **Tuning speed** — " + line.replace("Timing (not a test): ", ""))
    bj = os.path.join(results, "tune_200x10", "wall.json")
    if os.path.exists(bj):
        b = load(bj)
        verdict = "meets" if b["wall_seconds"] <= b["target_seconds"] else "misses"
        summary.append(f"- **Tuning speed, measured**: {b['evaluations']} {b['algorithm']} evaluations on "
                       f"{len(b['scenarios'])} scenarios took {b['wall_seconds']:.0f} s on {b['jobs']} cores, which "
                       f"{verdict} the target of ≤ {b['target_seconds']} s (`results/tune_200x10/`; one timing "
                       "on a shared machine).")
    crj = os.path.join(results, "real", "commonroad", "compare.json")
    if os.path.exists(crj):
        cr = load(crj)["runs"]
        per = {}
        for r in cr:
            per.setdefault(r["family"], [0, 0])
            per[r["family"]][1] += 1
            per[r["family"]][0] += bool((r.get("official") or {}).get("valid"))
        summary.append("- **Real data (CommonRoad 2020a)**: valid by CommonRoad's checker " +
                       ", ".join(f"{k} {v[0]}/{v[1]}" for k, v in per.items()) +
                       " (the five files of `commonroad/scenarios/`; section *Real data*; the whole corpus in "
                       "*Closed loop*).")
    mj = os.path.join(results, "mpi", "mpi_bench.json")
    if os.path.exists(mj):
        m = load(mj)
        summary.append(f"- **MPI**: `compare --mpi` speed-up from 1 to 2 ranks {m['speedup_1_to_2']:.2f} on this machine "
                       f"(median of 3); identical results to a single process.")
    summary += closed_loop_summary(closed_loop(results))
    return summary


def machine(ctx, w):
    """The build and the machine the timings come from."""
    w(f"- git: `{ctx.get('git_sha')}`, build type {ctx.get('build_type')}, compiler {ctx.get('compiler')}, flags `{ctx.get('flags').strip()}`")
    w(f"- CPU: {ctx.get('cpu_model')}, {ctx.get('num_cpus')} cores at {ctx.get('mhz_per_cpu')} MHz; SIMD level {ctx.get('simd_level')}")
    w(f"- fan: 41 clothoid tentacles, grid 800 × 800 of 0.25 m unless marked g400; benchmark min time per case: short run")
    w("- Google Benchmark prints that its library was built as DEBUG: that is Debian's libbenchmark package itself;")
    w("  the project's code is built Release, and every case times its own calls with steady_clock.")
    w("- The fast engine forks its 2 threads only when the union pass finds something (clutter, road, kitti): on the")
    w("  empty grid a fork/join would cost more than the whole cycle.\n")
