#!/usr/bin/python3
"""The Python call overhead of tentacles.Planner.plan() against the C++ cycle it wraps, and of a
Python agent in the closed loop.

Usage: PYTHONPATH=build/release/python python_overhead.py OUT.json [DATA_ROOT]

For each scene, one Planner makes `calls` planning cycles timed in C++ (Planner.bench: the cycle
alone) and then `calls` Python calls of Planner.plan() on the same planner and grid, timed with
perf_counter around the call; both in one process, alternating in blocks, so that the machine's
drift hits both. The overhead is the difference of the medians.

The agent's: a Python agent that returns a constant command (Hold), run by tentacles.simulate on a
shipped scenario, every control step a Python call. Its planning steps, timed in C++ around the
call, hold the whole overhead there (the observation with the grid and the objects built, the
call, the command read); the run's wall time per control step against the same run with the
C++ agent idm_lane gives the mean overhead of a step.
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


class Hold:
    """The cheapest agent: steer straight at 6 m/s."""

    def step(self, observation):
        return {"steer": 0.0, "speed": 6.0}


def agent_overhead(scenario):
    walls = {"python": [], "cpp": []}
    for _ in range(BLOCKS):
        m, rows = tentacles.simulate(scenario, agent=Hold())
        walls["python"].append(m["wall_seconds"] / len(rows) * 1e6)
        c, crows = tentacles.simulate(scenario, agent="idm_lane")
        walls["cpp"].append(c["wall_seconds"] / len(crows) * 1e6)
    lat = m["planning_latency_us"]
    med = {k: float(np.median(v)) for k, v in walls.items()}
    return {"scenario": pathlib.Path(scenario).name, "control_steps": len(rows),
            "planning_step_p50_us": lat["p50"], "planning_step_p99_us": lat["p99"],
            "python_step_us": med["python"], "cpp_step_us": med["cpp"],
            "overhead_per_step_us": med["python"] - med["cpp"]}


def main(out, data_root):
    planner = tentacles.Planner(engine="fast", off_bin="nearest")
    cases = {}
    for name, grid in scenes(data_root).items():
        for speed in (3.0, 10.0):
            cases[f"{name}/v{speed:g}"] = measure(planner, grid, speed)
    tmp = pathlib.Path(out + ".tmp")
    scenario = pathlib.Path(__file__).resolve().parent.parent / "datasets/scenarios/obstacle_avoidance_6mps.json"
    agent = agent_overhead(str(scenario))
    tmp.write_text(json.dumps({"provenance": provenance(), "cases": cases, "agent": agent}, indent=1) + "\n")
    os.replace(tmp, out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else
         os.environ.get("TENTACLES_DATA_ROOT", str(pathlib.Path(__file__).resolve().parent.parent.parent / "shared/datasets")))
