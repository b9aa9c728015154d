"""Runs every example in examples/python/ (as a user would, from a scratch folder) and checks
that each exits 0 and writes what it says it writes.

Usage: PYTHONPATH=build/release/python python3 tests/python/run_examples.py EXAMPLES_DIR DATA_ROOT
"""
import json
import os
import pathlib
import subprocess
import sys
import tempfile

examples, data = pathlib.Path(sys.argv[1]), sys.argv[2]
env = dict(os.environ, TENTACLES_DATA_ROOT=data, MPLBACKEND="Agg")
runs = [("plan_on_numpy_grid.py", ["fan.png"], "fan.png"),
        ("commonroad_run.py", [f"{data}/commonroad/scenarios/ARG_Carcarana-4_5_T-1.xml", "run.png"], "run.png"),
        ("tune_loop.py", ["6"], None),
        ("python_agent.py", [f"{data}/commonroad/scenarios/ARG_Carcarana-4_5_T-1.xml",
                             f"{data}/commonroad/scenarios/FRA_Anglet-1_1_T-1.xml", "agent_cmp"], "agent_cmp/compare_success.png")]
failures = 0
with tempfile.TemporaryDirectory() as d:
    for script, args, output in runs:
        r = subprocess.run([sys.executable, str(examples / script), *args], cwd=d, env=env,
                           capture_output=True, text=True, timeout=600)
        ok = r.returncode == 0 and (output is None or (pathlib.Path(d) / output).stat().st_size > 10000)
        if script == "tune_loop.py":
            ok = ok and "best: a0 = " in r.stdout
        if script == "python_agent.py" and ok:  # its rows carry the metrics and official verdicts
            rows = json.loads((pathlib.Path(d) / "agent_cmp/compare.json").read_text())["runs"]
            mine = [x for x in rows if x["family"] == "lane_keeper"]
            ok = len(mine) == 2 and all("official" in x and "lat_jerk" in x and "planning_latency_us" in x for x in mine)
        print(f"{script}: {'ok' if ok else 'FAILED'}")
        if not ok:
            failures += 1
            print(r.stdout[-2000:], r.stderr[-2000:])
sys.exit(1 if failures else 0)
