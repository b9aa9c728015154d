"""The REPORT's planning-cycle sections: every engine's cycle, the targets, the physical bound and the stages."""
from sections.common import CYCLE_GRIDS, CYCLE_SCENES, CYCLE_SPEEDS, bench_value, cycle_case
from sections.perception import sensor_cycle


def fmt(x):
    return "–" if x is None else (f"{x:.1f}" if x >= 10 else f"{x:.2f}")


def planning_cycle_section(runs, w):
    """Every engine's full cycle on every scene, speed and grid."""
    def p(name, key="p50_us"):
        return bench_value(runs, name, key)

    w("## Full planning cycle (bit grid and state in, decision and steering command out)\n")
    w("p50 [µs] per engine; `fast` with 1 and 2 OpenMP threads; ratios are reference/fast and scalar/fast (t1).\n")
    w("| grid | scene | v [m/s] | reference | scalar | fast t1 (p50 / p99) | fast t2 | ref/fast | scalar/fast |")
    w("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for g in CYCLE_GRIDS:
        for scene in CYCLE_SCENES:
            for v in CYCLE_SPEEDS:
                r = p(cycle_case("reference", scene, v, g))
                s = p(cycle_case("scalar", scene, v, g))
                f1 = p(cycle_case("fast", scene, v, g))
                f1p99 = p(cycle_case("fast", scene, v, g), "p99_us")
                f2 = p(cycle_case("fast", scene, v, g, threads=2))
                ratio = lambda a: "–" if a is None or not f1 else f"{a / f1:.0f}×"
                w(f"| {'400' if g else '800'} | {scene} | {v} | {fmt(r)} | {fmt(s)} | {fmt(f1)} / {fmt(f1p99)} | {fmt(f2)} | {ratio(r)} | {ratio(s)} |")
    w("")
    sc = sensor_cycle(runs)
    if sc is not None:
        w(f"From the raw point cloud instead of the bit grid (`SensorCycle/kitti`: ground model, 800² grid, bit grid,")
        w(f"fast t1 at 10 m/s, steering command): {sc} (*Sensor to command*).\n")


def targets_section(runs, tables, w):
    """The fast cycle's and the tables' targets."""
    p = lambda name: bench_value(runs, name)
    f = p("PlanCycle/fast/empty/v15/t1")
    ref = p("PlanCycle/reference/empty/v15/t1")
    sc = p("PlanCycle/scalar/empty/v15/t1")
    t = tables["tables"]
    mb = t["bytes"] / 1e6
    w("## Targets (benchmarks, not tests)\n")
    w("| target | measured | verdict |")
    w("|---|---|---|")
    if f is not None:
        w(f"| fast, empty 800², 15 m/s, p50 ≤ 15 µs | {f:.2f} µs | {'met' if f <= 15 else 'not met'} |")
        if ref:
            w(f"| ≥ 100× faster than reference, same run | {ref / f:.0f}× | {'met' if ref / f >= 100 else 'not met'} |")
        if sc:
            w(f"| ≥ 5× faster than scalar, same run | {sc / f:.0f}× | {'met' if sc / f >= 5 else 'not met'} |")
    w(f"| tables for the default bins ≤ 128 MB | {mb:.1f} MB | {'met' if mb <= 128 else 'not met'} |")
    w(f"| tables build ≤ 5 s | {t['build_seconds']:.2f} s on 2 threads | {'met' if t['build_seconds'] <= 5 else 'not met'} |")
    w("")


def bound_section(runs, ctx, w):
    """How far the empty-grid cycle is from reading its union at L2 bandwidth."""
    name = "PlanCycle/fast/empty/v15/t1"
    f = bench_value(runs, name)
    ub = runs.get(name, {}).get("union_bytes")
    if f is not None and ub:
        mhz = float(ctx.get("mhz_per_cpu", 2000))
        bw = 32.0 * mhz * 1e6  # bytes/s: 32 B per cycle from L2, one core
        bound = ub / bw * 1e6
        w("## How far from the physical bound\n")
        w(f"On the empty grid no tentacle meets an obstacle, so the whole fan's zone must be read: the fast engine")
        w(f"reads it once as the fan's union, {ub / 1024:.0f} KiB of masks and grid words. At an assumed 32 B/cycle from")
        w(f"L2 at {mhz:.0f} MHz that takes {bound:.2f} µs; the measured cycle, {f:.2f} µs, is {f / bound:.1f}× that bound.")
        w("The rest is the critics (the fan's 41 nearest reference segments in one AVX-512 batch, the clearance")
        w("looked up per sample, the min–max normalisation), the per-tentacle records (allocation and fill), the")
        w("selection and the steering command; `Stage/Score` and `Stage/Select` below time them alone.\n")


def stages_section(runs, w):
    """Each stage timed alone, and the tables' one build."""
    w("## Stages\n")
    w("| stage | p50 [µs] | p99 [µs] |")
    w("|---|---:|---:|")
    for n, b in runs.items():
        if n.startswith("Stage/") and "p50_us" in b:
            w(f"| {n[6:]} | {fmt(b['p50_us'])} | {fmt(b['p99_us'])} |")
    tb = runs.get("Stage/TableBuildAll/t2/iterations:1")
    if tb:
        w(f"\nAll tables built in one call: {tb['build_s']:.2f} s, {tb['bytes_MB']:.1f} MB (runs {tb['runs_MB']:.1f}, "
          f"offsets {tb['offsets_MB']:.1f}, chunks {tb['chunks_MB']:.1f}, unions {tb['unions_MB']:.1f}, fans {tb['fans_MB']:.1f} MB).")
    w("")
