#!/usr/bin/python3
"""MPI: `mpirun --oversubscribe -np 2 tentacles compare|tune|sweep --mpi` against the
single-process runs (identical results, timing and rank counts aside); a failing run gives one
clear error; a rank killed mid-tune leaves the log of finished evaluations, and --resume goes on.
Usage: mpi_check.py PATH/TO/tentacles SCENARIO_DIR"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from result_files import Failures, strip  # noqa: E402

BIN, SCEN = sys.argv[1], sys.argv[2]
MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"]
tmp = tempfile.mkdtemp(prefix="tentacles_mpi_")
fail = Failures()


def run(cmd, timeout=600):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


scen = [os.path.join(SCEN, f) for f in ["obstacle_avoidance_6mps.json", "crossing_6mps.json", "narrow_gate_10mps.json"]]
cases = {
    "compare": (["compare", "--scenarios", ",".join(scen), "--families", "clothoid,circular,vh2008"], ["compare.json", "compare.csv"]),
    "tune": (["tune", "--params", "a0,a2,dc", "--algorithm", "GN_CRS2_LM", "--budget", "8", "--seed", "5",
              "--train", ",".join(scen[:2]), "--test", scen[2]], ["tune.json", "log.csv"]),
    "sweep": (["sweep", "--param", "a0", "--range", "0:1:3", "--param2", "dc", "--range2", "0.8:1.2:2",
               "--scenarios", ",".join(scen[:2]), "--no-plots"], ["sweep.json", "sweep.csv"]),
}
for name, (args, files) in cases.items():
    single, multi = os.path.join(tmp, name + "_1"), os.path.join(tmp, name + "_2")
    r1 = run([BIN, *args, "--out", single])
    r2 = run([*MPIRUN, BIN, *args, "--out", multi, "--mpi"])
    if r1.returncode != 0 or r2.returncode != 0:
        fail(f"{name}: exit {r1.returncode} / {r2.returncode}: {r1.stderr[-300:]} {r2.stderr[-300:]}")
        continue
    for f in files:
        a, b = os.path.join(single, f), os.path.join(multi, f)
        if f.endswith(".json"):
            ja, jb = json.load(open(a)), json.load(open(b))
            if strip(ja) != strip(jb):
                fail(f"{name}: {f} differs between 1 process and 2 ranks")
            if name != "sweep" and jb.get("provenance", {}).get("mpi_ranks") != 2:
                fail(f"{name}: {f} does not record 2 MPI ranks")
        elif f == "log.csv":
            if open(a).read() != open(b).read():
                fail(f"{name}: log.csv differs")
        else:
            # CSVs: compare the columns that are not timing.
            la, lb = open(a).read().splitlines(), open(b).read().splitlines()
            head = la[0].split(",")
            keep = [i for i, h in enumerate(head) if not h.startswith("latency")]
            cut = lambda lines: [[c for i, c in enumerate(l.split(",")) if i in keep] for l in lines]
            if cut(la) != cut(lb):
                fail(f"{name}: {f} differs")
    if name == "compare" and r2.stdout.count("### The paper's claims") != 1:
        fail("compare --mpi: the report is printed once (rank 0 only)")

# A run that fails on whichever rank takes it: one clear error, exit 2, no output.
bad = os.path.join(tmp, "lidar_lanes.json")
json.dump({"map": {"yaml": "maps/orne_tsudanuma2-3/tsudanuma2-3.yaml"}, "reference": [[91, 59.95], [117, 59.95]],
           "sensor": {"mode": "lidar"}}, open(bad, "w"))
out = os.path.join(tmp, "bad_cmp")
r = run([*MPIRUN, BIN, "compare", "--scenarios", bad + "," + scen[0], "--families", "clothoid", "--out", out, "--mpi"])
lines = [l for l in r.stderr.splitlines() if "tentacles:" in l]
if r.returncode == 0 or len(lines) != 1 or "rank" not in lines[0] or os.path.exists(os.path.join(out, "compare.json")):
    fail(f"a failing run under MPI: exit {r.returncode}, messages {lines}")

# A rank killed in the middle of a tune: the log keeps the finished evaluations; --resume (here
# without MPI) completes the study with the same log as an uninterrupted run.
targs = ["tune", "--params", "a0,a2", "--algorithm", "LN_SBPLX", "--budget", "12", "--seed", "2",
         "--train", ",".join(scen[:2]), "--test", scen[2]]
ref = os.path.join(tmp, "tune_ref")
if run([BIN, *targs, "--out", ref]).returncode != 0:
    fail("reference tune")
killed = os.path.join(tmp, "tune_killed")
p = subprocess.Popen([*MPIRUN, BIN, *targs, "--out", killed, "--mpi"], stdout=subprocess.DEVNULL,
                     stderr=subprocess.PIPE, text=True, start_new_session=True)
log = os.path.join(killed, "log.csv")
deadline = time.time() + 120
while time.time() < deadline:
    if os.path.exists(log) and len(open(log).read().splitlines()) >= 4:
        break
    time.sleep(0.05)
# Kill one rank (a child of mpirun running the binary), not mpirun itself.
kids = run(["pgrep", "-f", "-s", str(p.pid), "tentacles tune"]).stdout.split()
victims = [int(k) for k in kids if int(k) != p.pid]
if victims:
    os.kill(victims[-1], signal.SIGKILL)
try:
    p.wait(timeout=60)
except subprocess.TimeoutExpired:
    os.killpg(p.pid, signal.SIGKILL)
    fail("mpirun did not end after a rank was killed")
if p.returncode == 0:
    fail("mpirun reported success after a rank was killed")
done = len(open(log).read().splitlines()) - 1
r = run([BIN, *targs, "--out", killed, "--resume"])
if r.returncode != 0:
    fail(f"resume after the killed rank: {r.stderr[-300:]}")
else:
    t = json.load(open(os.path.join(killed, "tune.json")))
    if t["resumed_evaluations"] < 3 or t["resumed_evaluations"] != done:
        fail(f"resume replayed {t['resumed_evaluations']} evaluations, the log held {done}")
    if open(log).read() != open(os.path.join(ref, "log.csv")).read():
        fail("the resumed log differs from an uninterrupted run's")
print("mpi_check:", "ok" if fail.count == 0 else f"{fail.count} failure(s)")
sys.exit(1 if fail.count else 0)
