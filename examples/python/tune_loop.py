#!/usr/bin/python3
"""A short tuning loop over the weights a0 (clearance) and a2 (reference) on two shipped
scenarios: SciPy's Nelder-Mead if SciPy is installed, else NLopt's Python side if present, else
a grid search. The objective is the one `tentacles tune` minimises, restated here: 1000 per
collision or failure to complete, plus the rms lateral error.

Usage: PYTHONPATH=build/release/python python3 examples/python/tune_loop.py [EVALUATIONS]
"""
import itertools
import pathlib
import sys

import tentacles

scenarios = pathlib.Path(__file__).resolve().parents[2] / "datasets" / "scenarios"
SET = [str(scenarios / "obstacle_avoidance_6mps_adaptive.json"), str(scenarios / "slalom_6mps.json")]
budget = int(sys.argv[1]) if len(sys.argv) > 1 else 12


def objective(x):
    a0, a2 = (min(1.0, max(0.0, v)) for v in x)
    total = 0.0
    for path in SET:
        m, _ = tentacles.simulate(path, params={"planner": {"a0": a0, "a2": a2}})
        total += (1000.0 if m["collision"] or not m["completed"] else 0.0) + m["rms_lateral_error"]
    print(f"a0 = {a0:.3f}, a2 = {a2:.3f}: {total / len(SET):.4f}")
    return total / len(SET)


try:
    from scipy.optimize import minimize
    r = minimize(objective, [0.1, 0.5], method="Nelder-Mead", options={"maxfev": budget})
    best = (r.fun, list(r.x))
except ImportError:
    try:
        import nlopt
        opt = nlopt.opt(nlopt.LN_BOBYQA, 2)
        opt.set_lower_bounds([0.0, 0.0])
        opt.set_upper_bounds([1.0, 1.0])
        opt.set_min_objective(lambda x, grad: objective(x))
        opt.set_maxeval(budget)
        x = opt.optimize([0.1, 0.5])
        best = (opt.last_optimum_value(), list(x))
    except ImportError:
        side = max(2, int(budget ** 0.5))
        grid = [i / (side - 1) for i in range(side)]
        best = min((objective(x), list(x)) for x in itertools.product(grid, grid))
print(f"best: a0 = {best[1][0]:.3f}, a2 = {best[1][1]:.3f}, objective {best[0]:.4f}")
