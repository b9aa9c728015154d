#!/usr/bin/python3
"""Malformed inputs of every kind the harness reads: truncated, mistyped, NaN-laden, oversized.
Each must give exit code 2, one message on stderr naming the file (or the flag), no partial
output file, and no crash or hang (every run has a time limit).
Usage: bad_inputs.py PATH/TO/tentacles DATA_ROOT SCENARIO_DIR"""
import json
import os
import struct
import subprocess
import sys
import tempfile
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from result_files import Failures  # noqa: E402

BIN, DATA, SCEN = sys.argv[1], sys.argv[2], sys.argv[3]
tmp = tempfile.mkdtemp(prefix="tentacles_bad_inputs_")
fail = Failures()
cases = 0


def write(name, content):
    p = os.path.join(tmp, name)
    with open(p, "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode())
    return p


def expect_exit2(args, name_in_message, out_file=None, limit=120):
    """Runs the binary; exit 2, the name in a one-message stderr, no output file."""
    global cases
    cases += 1
    try:
        r = subprocess.run([BIN, *args], capture_output=True, text=True, timeout=limit)
    except subprocess.TimeoutExpired:
        fail(f"{args}: no answer within {limit} s (hang)")
        return
    if r.returncode != 2:
        fail(f"{args}: exit {r.returncode} (want 2); stderr: {r.stderr.strip()[:300]}")
        return
    msg = r.stderr.strip()
    if not msg or name_in_message not in msg:
        fail(f"{args}: message does not name '{name_in_message}': {msg[:300]}")
    if len(msg.splitlines()) > 3:
        fail(f"{args}: more than one message: {msg[:300]}")
    if out_file and os.path.exists(out_file):
        fail(f"{args}: wrote {out_file} despite the error")


ok_scenario = json.load(open(os.path.join(SCEN, "obstacle_avoidance_6mps.json")))

# --- scenario JSON -----------------------------------------------------------------------
text = json.dumps(ok_scenario)
json_cases = {
    "empty.json": "",
    "truncated.json": text[: len(text) // 2],
    "nan.json": text.replace('"duration": 40', '"duration": NaN') if '"duration": 40' in text else text[:-1] + ', "duration": NaN}',
    "inf.json": text[:-1] + ', "target_speed": 1e999}',
    "wrongtype.json": text[:-1] + ', "target_speed": "fast"}',
    "duplicate.json": text[:-1] + ', "duration": 5, "duration": 6}',
    "negative.json": text[:-1] + ', "duration": -5}',
    "absurd.json": text[:-1] + ', "duration": 1e300}',
    "deep.json": "[" * 200000 + "]" * 200000,
    "binary.json": bytes(range(256)) * 8,
    "notobject.json": "[1, 2, 3]",
    "million.json": json.dumps({"road": {"centerline": [[i * 0.5, 0.0] for i in range(1_000_000)]}}),
    "hugegrid.json": text[:-1] + ', "sensor": {"grid_size": 20000}}',
    "badobstacle.json": text[:-1] + ', "obstacles": [{"shape": "circle", "center": [1, NaN], "radius": 1}]}',
    "badprovenance.json": text[:-1] + ', "provenance": 5}',
}
for name, content in json_cases.items():
    p = write(name, content)
    out = os.path.join(tmp, "out_" + name)
    expect_exit2(["simulate", "--scenario", p, "--out", out], name, out_file=os.path.join(out, "metrics.json"))

# --- CommonRoad XML ----------------------------------------------------------------------
cr = open(os.path.join(DATA, "commonroad", "scenarios", "ZAM_Tutorial-1_2_T-1.xml")).read()
lanelet_pts = "".join(f"<point><x>{i * 0.01}</x><y>0</y></point>" for i in range(300000))
xml_cases = {
    "empty.xml": "",
    "truncated.xml": cr[: len(cr) // 2],
    "nan.xml": cr.replace("<x>15.0</x>", "<x>NaN</x>", 1),
    "inf.xml": cr.replace("<x>15.0</x>", "<x>inf</x>", 1),
    "wrongtype.xml": cr.replace("<x>15.0</x>", "<x>abc</x>", 1),
    "v2018b.xml": cr.replace('commonRoadVersion="2020a"', 'commonRoadVersion="2018b"'),
    "setbased.xml": cr.replace("<trajectory>", "<occupancySet><occupancy/></occupancySet><trajectory>", 1),
    "dangling.xml": cr.replace('<adjacentLeft ref="2"', '<adjacentLeft ref="424242"', 1),
    "tinystep.xml": cr.replace('timeStepSize="0.1"', 'timeStepSize="1e-300"'),
    "longgoal.xml": cr.replace("<intervalEnd>40</intervalEnd>", "<intervalEnd>1e15</intervalEnd>", 1),
    "deepshape.xml": cr.replace("<shape>", "<shape>" + "<shapeGroup>" * 100000 + "</shapeGroup>" * 100000, 1),
    "hugebound.xml": cr.replace("<leftBound>", "<leftBound>" + lanelet_pts, 1),
    "noproblem.xml": cr[: cr.find("<planningProblem")] + "</commonRoad>\n",
    "binary.xml": bytes(range(256)) * 8,
}
for name, content in xml_cases.items():
    p = write(name, content)
    sol = os.path.join(tmp, "sol_" + name)
    expect_exit2(["simulate", "--scenario", p, "--solution", sol], name, out_file=sol)

# --- track CSV ---------------------------------------------------------------------------
head = "# x_m,y_m,w_tr_right_m,w_tr_left_m\n"
csv_cases = {
    "empty.csv": "",
    "headeronly.csv": head,
    "truncated.csv": head + "0,0,3,3\n10,0,3,3\n20,0,3",
    "nan.csv": head + "0,0,3,3\n10,nan,3,3\n20,5,3,3\n",
    "negative.csv": head + "0,0,3,3\n10,0,-3,3\n20,5,3,3\n",
    "wrongcols.csv": head + "0,0,3\n10,0,3\n20,5,3\n",
    "text.csv": head + "a,b,c,d\n",
    "million.csv": head + "".join(f"{i * 0.01},{(i % 7) * 0.001},3,3\n" for i in range(1_000_000)),
    "binary.csv": bytes(range(256)) * 8,
}
for name, content in csv_cases.items():
    p = write(name, content)
    out = os.path.join(tmp, "gen_" + name + ".json")
    expect_exit2(["generate", "--track", p, "--obstacles", "3", "--seed", "1", "--out", out], name, out_file=out)

# --- ROS maps: YAML, PGM, PNG ------------------------------------------------------------
write("ok.pgm", b"P5\n4 3\n255\n" + bytes([254] * 12))
good_yaml = "image: ok.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
yaml_cases = {
    "empty.yaml": "",
    "truncated.yaml": good_yaml[:30],
    "nan.yaml": good_yaml.replace("0.05", ".nan"),
    "negative.yaml": good_yaml.replace("0.05", "-0.05"),
    "wrongtype.yaml": good_yaml.replace("0.05", "fine"),
    "noimage.yaml": good_yaml.replace("ok.pgm", "missing.pgm"),
    "badyaml.yaml": "image: [unclosed\n",
    "huge.yaml": good_yaml.replace("ok.pgm", "huge.pgm"),
    "shortimg.yaml": good_yaml.replace("ok.pgm", "short.pgm"),
    "zero.yaml": good_yaml.replace("ok.pgm", "zero.pgm"),
    "badpng.yaml": good_yaml.replace("ok.pgm", "bad.png"),
    "hugepng.yaml": good_yaml.replace("ok.pgm", "huge.png"),
}
write("huge.pgm", b"P5\n20000 20000\n255\n" + bytes(1000))
write("short.pgm", b"P5\n100 100\n255\n" + bytes(50))
write("zero.pgm", b"P5\n0 0\n255\n")
write("bad.png", b"\x89PNG\r\n\x1a\n" + bytes(100))
ihdr = b"IHDR" + struct.pack(">IIBBBBB", 20000, 20000, 8, 0, 0, 0, 0)
write("huge.png", b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + ihdr + struct.pack(">I", zlib.crc32(ihdr)) + bytes(64))
for name, content in yaml_cases.items():
    p = write(name, content)
    out = os.path.join(tmp, "plan_" + name + ".png")
    expect_exit2(["plan", "--grid", p, "--speed", "3", "--figure", out], name, out_file=out)

# --- point clouds ------------------------------------------------------------------------
cloud_cases = {
    "empty.bin": (b"", "kitti"),
    "ragged.bin": (struct.pack("<4f", 1, 2, 0, 0) + b"\x00\x01\x02", "kitti"),
    "nan.bin": (struct.pack("<8f", 1, 2, 0, 0, float("nan"), 2, 0, 0), "kitti"),
    "inf.bin": (struct.pack("<5f", float("inf"), 2, 0, 0, 1), "nuscenes"),
    "nus_ragged.bin": (struct.pack("<4f", 1, 2, 0, 0), "nuscenes"),
}
for name, (content, fmt) in cloud_cases.items():
    p = write(name, content)
    out = os.path.join(tmp, "cloud_" + name + ".png")
    expect_exit2(["plan", "--pointcloud", p, "--format", fmt, "--speed", "3", "--figure", out], name, out_file=out)
# The ground model's and free space's parameters, and the region counted: refused before any
# output (the cloud itself is fine).
good_cloud = write("good.bin", struct.pack("<8f", 5, 1, -1.7, 0, 8, -2, 0.5, 0))
for flag, value, name in [("--ground-model", "plane", "ground_model"), ("--ground-bin", "0", "ground_bin"),
                          ("--ground-sectors", "0", "ground_sectors"), ("--ground-tolerance", "nan", "ground_tolerance"),
                          ("--free-space-bins", "40000", "free_space_bins"),
                          ("--obstacle-min-height", "-0.1", "obstacle_min_height")]:
    out = os.path.join(tmp, "cloud_param.png")
    expect_exit2(["plan", "--pointcloud", good_cloud, "--format", "kitti", "--speed", "3", flag, value, "--figure", out],
                 name, out_file=out)
out = os.path.join(tmp, "cloud_region.png")
expect_exit2(["plan", "--pointcloud", good_cloud, "--format", "kitti", "--speed", "3", "--region", "5", "1", "0", "1",
              "--figure", out, "--json"], "region", out_file=out)
# A 2 GB claim: a sparse file of 2 GiB.
big = os.path.join(tmp, "claim2GB.bin")
with open(big, "wb") as f:
    f.truncate(2 * 1024 ** 3)
expect_exit2(["plan", "--pointcloud", big, "--format", "kitti", "--speed", "3"], "claim2GB.bin")
os.remove(big)

# --- tuning logs -------------------------------------------------------------------------
scen = os.path.join(SCEN, "obstacle_avoidance_6mps.json")
targs = ["tune", "--params", "a0,a2", "--algorithm", "LN_BOBYQA", "--budget", "3", "--train", scen, "--test", scen]
log_cases = {
    "header": "eval,x,y\n0,1,2\n",
    "nan": None,
    "text": None,
}
good_dir = os.path.join(tmp, "tune_good")
r = subprocess.run([BIN, *targs, "--out", good_dir], capture_output=True, text=True, timeout=600)
if r.returncode != 0:
    fail(f"tune: {r.stderr}")
else:
    good_log = open(os.path.join(good_dir, "log.csv")).read().splitlines()
    row = good_log[1].split(",")
    nan_row = ",".join(row[:3] + ["nan"] + row[4:])
    log_cases["nan"] = "\n".join([good_log[0], nan_row] + good_log[2:]) + "\n"
    log_cases["text"] = "\n".join([good_log[0], good_log[1].replace(row[1], "zero", 1)] + good_log[2:]) + "\n"
    for name, content in log_cases.items():
        d = os.path.join(tmp, "tune_" + name)
        os.makedirs(d, exist_ok=True)
        write(os.path.join(d, "log.csv"), content)
        expect_exit2([*targs, "--out", d, "--resume"], "log.csv", out_file=os.path.join(d, "tune.json"))

# --- command-line flags ------------------------------------------------------------------
flag_cases = [
    (["fan", "--speed", "nan"], "speed"),
    (["fan", "--speed", "1e400"], "speed"),
    (["fan", "--speed", "-1"], "speed"),
    (["fan", "--speed", "5", "--count", "-3"], "count"),
    (["fan", "--speed", "5", "--count", "100000000"], "count"),
    (["plan", "--grid", write("ok.yaml", good_yaml), "--speed", "inf"], "speed"),
    (["sweep", "--param", "a0", "--range", "1:0:0", "--scenarios", scen], "range"),
    (["sweep", "--param", "a0", "--range", "0:1:1000000000", "--scenarios", scen], "range"),
    (["sweep", "--param", "bogus", "--range", "0:1:3", "--scenarios", scen], "bogus"),
    (["tune", "--params", "a0,a2", "--algorithm", "LN_BOBYQA", "--budget", "-5", "--train", scen, "--test", scen], "budget"),
    (["compare", "--scenarios", scen, "--jobs", "0"], "jobs"),
    (["simulate", "--scenario", scen, "--threads", "100000"], "threads"),
    (["simulate", "--scenario", scen, "--seed", "-1"], "seed"),
]
for args, frag in flag_cases:
    expect_exit2(args, frag)

print(f"bad_inputs: {cases} cases,", "ok" if fail.count == 0 else f"{fail.count} failure(s)")
sys.exit(1 if fail.count else 0)
