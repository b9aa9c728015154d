"""The REPORT's sensor-to-command section: the perception stages and the ground model on the real frames."""
import os

from sections.common import bench_value, load


def sensor_cycle(runs):
    """SensorCycle/kitti's p50 and p99 as the REPORT prints them, or None without the case."""
    p50, p99 = bench_value(runs, "SensorCycle/kitti", "p50_us"), bench_value(runs, "SensorCycle/kitti", "p99_us")
    return None if p50 is None else f"**p50 {p50:.0f} µs, p99 {p99:.0f} µs**"


def perception_section(runs, results, w):
    """Sensor to grid: the stage targets, sensor to command, and the ground model on the real frames."""
    def p(name, key="p50_us"):
        return bench_value(runs, name, key)

    if p("Stage/PointCloudToGrid/kitti") is None:
        return
    w("## Sensor to command\n")
    sc = sensor_cycle(runs)
    if sc is not None:
        w(f"`SensorCycle/kitti`: the raw KITTI cloud in memory to the ground model, the 800² grid, the bit grid, the fast")
        w(f"engine's decision on one thread at 10 m/s and the steering command: {sc}.\n")
    w("| stage (800² grid, 2 cores) | p50 [µs] | p99 [µs] | target p50 | verdict | reference ray march p50 [µs] | reference / fast |")
    w("|---|---:|---:|---:|---|---:|---:|")
    for frame in ["kitti", "nuscenes"]:
        f, f99 = p(f"Stage/PointCloudToGrid/{frame}"), p(f"Stage/PointCloudToGrid/{frame}", "p99_us")
        r = p(f"Stage/PointCloudToGrid/reference/{frame}")
        if f is None:
            continue
        ref = f"{r:.0f} | {r / f:.0f}×" if r else "– | –"
        w(f"| PointCloudToGrid/{frame} | {f:.0f} | {f99:.0f} | 1000 | {'met' if f <= 1000 else 'not met'} | {ref} |")
        g, g99 = p(f"Stage/GroundSegmentation/{frame}"), p(f"Stage/GroundSegmentation/{frame}", "p99_us")
        if g is not None:
            w(f"| GroundSegmentation/{frame} (inside the above) | {g:.0f} | {g99:.0f} | – | – | – | – |")
    ls, ls99 = p("Stage/LidarScan/g800"), p("Stage/LidarScan/g800", "p99_us")
    if ls is not None:
        cold = p("Stage/LidarScan/g800", "cold_us")
        w(f"| LidarScan/g800 (simulated 2D LIDAR) | {ls:.0f} | {ls99:.0f} | 1000 | {'met' if ls <= 1000 else 'not met'} | – | – |")
        w(f"\nThe LIDAR scan reads each cell's beam and range from a table fixed in the car's frame, computed once per")
        w(f"run; its first scan, which computes it, took {cold / 1000:.1f} ms. The beams themselves are cast analytically")
        w(f"against the world's segments and circles (no stepping).\n")
    w("### Ground model on the real frames\n")
    w("The road ahead of each frame, drawn by hand from the camera image (`scripts/study`, `--region`): its cells by")
    w("state in the grid built with the zones ground model (the default), the local model it replaced and the flat band.\n")
    w("| frame | region x0 x1 y0 y1 [m] | model | occupied | free | unknown | chosen tentacle | fallback |")
    w("|---|---|---|---:|---:|---:|---:|---|")
    for frame in ["kitti", "nuscenes"]:
        for model, suffix in [("zones", ""), ("local", "_local"), ("flat", "_flat")]:
            path = os.path.join(results, "real", f"{frame}_plan{suffix}.json")
            if not os.path.exists(path):
                continue
            j = load(path)
            reg = j.get("region", {})
            box = " ".join(f"{v:g}" for v in reg.get("box", []))
            w(f"| {frame} | {box} | {model} | {reg.get('occupied')} | {reg.get('free')} | {reg.get('unknown')} | "
              f"{j['selected']} | {'yes' if j['fallback'] else 'no'} |")
    w("")
    for frame in ["kitti", "nuscenes"]:
        for suffix, label in [("", "zones ground model"), ("_local", "local ground model"), ("_flat", "flat band")]:
            if os.path.exists(os.path.join(results, "real", f"{frame}_plan{suffix}.png")):
                w(f"{frame}, {label}: grid and plan, segmented returns, camera: "
                  f"![{frame} {label}](real/{frame}_plan{suffix}.png)\n")
