#!/usr/bin/python3
"""The Python call overhead of tentacles.Planner.plan() against the C++ cycle it wraps.

Usage: PYTHONPATH=build/release/python python_overhead.py OUT.json [DATA_ROOT]

For each scene, one Planner makes `calls` planning cycles timed in C++ (Planner.bench: the cycle
alone) and then `calls` Python calls of Planner.plan() on the same planner and grid, timed with
perf_counter around the call; both in one process, alternating in blocks, so that the machine's
drift hits both. The overhead is the difference of the medians.
"""
import json
import os
import pathlib
import platform
import sys
import time

import numpy as np

import tentacles

CALLS, BLOCKS = 1000, 5


def provenance():
    return tentacles.provenance(1, 0, {"calls": CALLS, "blocks": BLOCKS, "engine": "fast", "off_bin": "nearest",
                                       "python": platform.python_version(), "numpy": np.__version__})


def scenes(data_root):
    out = {"empty": tentacles.Grid.from_numpy(np.zeros((800, 800), np.uint8), 0.25, (-100.0, -100.0))}
    kitti = pathlib.Path(data_root) / "lidar/kitti/kitti_000008.bin"
    if kitti.exists():
        out["kitti"] = tentacles.Grid.from_point_cloud(str(kitti), "kitti")
    return out


def measure(planner, grid, speed):
    planner.plan(grid, speed)  # builds the bin
    cpp, py = [], []
    for _ in range(BLOCKS):
        cpp.extend(planner.bench(grid, speed, 0.0, calls=CALLS))
        for _ in range(CALLS):
            t0 = time.perf_counter()
            planner.plan(grid, speed, 0.0)
            py.append((time.perf_counter() - t0) * 1e6)
    q = lambda a, p: float(np.percentile(a, p))
    return {"cpp_p50_us": q(cpp, 50), "cpp_p99_us": q(cpp, 99), "python_p50_us": q(py, 50),
            "python_p99_us": q(py, 99), "overhead_p50_us": q(py, 50) - q(cpp, 50)}


def main(out, data_root):
    planner = tentacles.Planner(engine="fast", off_bin="nearest")
    cases = {}
    for name, grid in scenes(data_root).items():
        for speed in (3.0, 10.0):
            cases[f"{name}/v{speed:g}"] = measure(planner, grid, speed)
    tmp = pathlib.Path(out + ".tmp")
    tmp.write_text(json.dumps({"provenance": provenance(), "cases": cases}, indent=1) + "\n")
    os.replace(tmp, out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else
         os.environ.get("TENTACLES_DATA_ROOT", str(pathlib.Path(__file__).resolve().parent.parent.parent / "shared/datasets")))
