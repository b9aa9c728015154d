#!/usr/bin/python3
"""Determinism: the same inputs and seed give byte-identical results files, timing fields aside,
across runs and with 1 or 2 threads. Runs simulate, compare and tune twice each way through the
real binary and compares every file they write.
Usage: determinism.py PATH/TO/tentacles SCENARIO_DIR"""
import csv
import io
import json
import re
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from result_files import TIMING, Failures, strip  # noqa: E402

BIN, SCEN = sys.argv[1], sys.argv[2]
fail = Failures()


def canonical(path):
    """The file's content with timing fields removed; other files byte for byte."""
    data = open(path, "rb").read()
    if path.endswith(".json"):
        return json.dumps(strip(json.loads(data)), sort_keys=True).encode()
    if path.endswith(".csv"):
        rows = list(csv.reader(io.StringIO(data.decode())))
        keep = [i for i, h in enumerate(rows[0]) if h not in TIMING] if rows else []
        return "\n".join(",".join(r[i] for i in keep if i < len(r)) for r in rows).encode()
    if path.endswith(".html"):  # a page template with the run's JSON inlined: that JSON stripped
        parts = re.split(r'(<script id="[a-z]+-data" type="application/json">)(.*?)(</script>)',
                         data.decode(), flags=re.S)
        return "".join(json.dumps(strip(json.loads(p)), sort_keys=True) if k % 4 == 2 else p
                       for k, p in enumerate(parts)).encode()
    if path.endswith(".md"):  # markdown tables: drop the latency columns
        out = []
        for line in data.decode().splitlines():
            if line.startswith("Timing (not a test)"):
                continue
            cells = line.split("|")
            out.append("|".join(c for k, c in enumerate(cells) if k < len(cells) - 3 or not line.startswith("|")))
        return "\n".join(out).encode()
    return data


def files(d):
    out = {}
    for root, _, names in os.walk(d):
        for n in names:
            if n.endswith(".png"):
                continue  # figures embed nothing but the data; their bytes depend on matplotlib
            p = os.path.join(root, n)
            out[os.path.relpath(p, d)] = canonical(p)
    return out


def run(args, out):
    r = subprocess.run([BIN, *args, "--out", out], capture_output=True, text=True, timeout=900)
    if r.returncode != 0:
        fail(f"{args}: exit {r.returncode}: {r.stderr}")


def same(name, dirs):
    ref = files(dirs[0])
    if not ref:
        fail(f"{name}: wrote nothing")
    for d in dirs[1:]:
        other = files(d)
        if set(other) != set(ref):
            fail(f"{name}: different files {sorted(set(other) ^ set(ref))}")
        for k in ref:
            if k in other and other[k] != ref[k]:
                fail(f"{name}: {k} differs between {dirs[0]} and {d}")


tmp = tempfile.mkdtemp(prefix="tentacles_determinism_")
scen = [os.path.join(SCEN, f) for f in ["obstacle_avoidance_6mps.json", "crossing_6mps.json"]]
# simulate: the fast engine on 1 and 2 OpenMP threads, twice on 2.
dirs = []
for k, t in enumerate(["1", "2", "2"]):
    d = os.path.join(tmp, f"sim{k}")
    run(["simulate", "--scenario", scen[0], "--engine", "fast", "--threads", t, "--no-plots"], d)
    dirs.append(d)
same("simulate", dirs)
# compare: runs in parallel over 1 and 2 jobs.
dirs = []
for k, j in enumerate(["1", "2", "2"]):
    d = os.path.join(tmp, f"cmp{k}")
    run(["compare", "--scenarios", ",".join(scen), "--families", "clothoid,circular", "--jobs", j], d)
    dirs.append(d)
same("compare", dirs)
# tune: scenario runs of an evaluation in parallel over 1 and 2 jobs, same seed.
dirs = []
for k, j in enumerate(["1", "2", "2"]):
    d = os.path.join(tmp, f"tune{k}")
    run(["tune", "--params", "a0,a2,dc", "--algorithm", "GN_CRS2_LM", "--budget", "6", "--seed", "3",
         "--train", ",".join(scen), "--test", scen[0], "--jobs", j], d)
    dirs.append(d)
same("tune", dirs)
print("determinism:", "ok" if fail.count == 0 else f"{fail.count} failure(s)")
sys.exit(1 if fail.count else 0)
