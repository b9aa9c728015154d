"""What every REPORT section shares: reading the study's files and naming its benchmark cases."""
import json


def load(path):
    with open(path) as f:
        return json.load(f)



def bench_value(runs, name, key="p50_us"):
    """A counter of one benchmark case of this run, None when the case or the counter is missing."""
    return runs.get(name, {}).get(key)


CYCLE_P50, CYCLE_P99 = 5.0, 10.0  # [µs] the fast cycle's bounds on every scene
CYCLE_GRIDS = ["", "/g400"]  # the PlanCycle cases' grid suffixes: 800², 400²
CYCLE_SCENES = ["empty", "clutter", "road", "kitti"]
CYCLE_SPEEDS = [3, 6, 10, 15]  # [m/s]


def cycle_case(engine, scene, v, g, threads=1):
    """A PlanCycle benchmark's name."""
    return f"PlanCycle/{engine}/{scene}/v{v}/t{threads}{g}"


def group(runs):
    g = {}
    for r in runs:
        g.setdefault(r["family"], []).append(r)
    return g


def outcome(r):
    return "collided" if r["collision"] else ("completed" if r["completed"] else "stopped")


def counts(runs, key):
    """Per family: how many runs fall in each class of key(run)."""
    per = {}
    for r in runs:
        per.setdefault(r["family"], {}).setdefault(key(r), 0)
        per[r["family"]][key(r)] += 1
    return per
