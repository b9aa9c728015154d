#!/usr/bin/python3
"""The command line's contract, through the real binary: JSON keys and values against an
independent Python implementation of the fan formulas, and exit code 2 with a message on bad input.
Usage: cli_contract.py PATH/TO/tentacles"""
import json
import os
import math
import re
import shutil
import subprocess
import sys

BIN = sys.argv[1]
SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the project
failures = 0


def check(cond, what):
    global failures
    if not cond:
        failures += 1
        print("FAIL:", what)


def run(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=120)


def ref_point(k0, sigma, klim, s, n=4000):
    """Position on the saturated clothoid by composite Simpson over the saturated curvature."""
    s_sat = s
    if sigma != 0:
        target = klim if sigma > 0 else -klim
        s_sat = min(max((target - k0) / sigma, 0.0), s)

    def theta(t):
        if t <= s_sat:
            return k0 * t + 0.5 * sigma * t * t
        th_sat = k0 * s_sat + 0.5 * sigma * s_sat * s_sat
        return th_sat + (klim if sigma > 0 else -klim) * (t - s_sat)

    def simpson(a, b, f):
        if b <= a:
            return 0.0
        h = (b - a) / n
        acc = f(a) + f(b)
        for i in range(1, n):
            acc += (4 if i % 2 else 2) * f(a + i * h)
        return acc * h / 3

    x = simpson(0, s_sat, lambda t: math.cos(theta(t))) + simpson(s_sat, s, lambda t: math.cos(theta(t)))
    y = simpson(0, s_sat, lambda t: math.sin(theta(t))) + simpson(s_sat, s, lambda t: math.sin(theta(t)))
    return x, y


def check_fan(family, v, steer):
    r = run("fan", "--speed", str(v), "--steer", str(steer), "--family", family, "--json")
    check(r.returncode == 0, f"fan {family} {v} {steer} exit {r.returncode}: {r.stderr}")
    j = json.loads(r.stdout)
    for key in ["family", "speed", "steer", "params", "length", "collision_distance", "kappa0",
                "kappa_max", "kappa_limit", "dc", "tentacles"]:
        check(key in j, f"key {key}")
    L = 7 * v - 5 if v > 1 else 2.0
    lc = max(v * v / 1.5, 2.0)
    klim = math.tan(0.5) / 2.61
    kmax = min(3.0 / (v * v), klim) if v > 0 else klim
    k0 = math.tan(steer) / 2.61
    check(abs(j["length"] - L) < 1e-12, "length")
    check(abs(j["collision_distance"] - lc) < 1e-12, "Lc")
    check(abs(j["kappa_max"] - kmax) < 1e-12, "kappa_max")
    check(len(j["tentacles"]) == 41, "41 tentacles")
    for t in j["tentacles"][::8]:
        i = t["index"]
        if family == "clothoid":
            sigma = (-kmax - k0) / lc + i * (2 * kmax / lc) / 40
            kap0 = k0
        else:
            sigma = 0.0
            kap0 = -kmax + i * 2 * kmax / 40
        check(abs(t["sharpness"] - sigma) < 1e-12, f"sharpness {i}")
        pts = t["points"]
        check(pts[0][0] == 0.0 and abs(pts[-1][0] - L) < 1e-12, "first and last s")
        for p in pts[:: max(1, len(pts) // 5)] + [pts[-1]]:
            x, y = ref_point(kap0, sigma, klim, p[0])
            check(abs(p[1] - x) < 1e-6 and abs(p[2] - y) < 1e-6,
                  f"{family} v={v} steer={steer} tentacle {i} s={p[0]}: {p[1:3]} vs {(x, y)}")


for family in ["clothoid", "circular"]:
    for v, steer in [(0.0, 0.0), (0.5, 0.4), (3.0, -0.3), (6.0, 0.1), (10.0, 0.3), (15.0, -0.5), (4.37, 0.123)]:
        check_fan(family, v, steer)

r = run("fan", "--speed", "6", "--steer", "0.1", "--json")
check(json.loads(r.stdout)["params"]["count"] == 41, "params.count")
check(run("fan", "--speed", "6").returncode == 0, "table output")
check(run("fan", "--speed", "6", "--family", "vh2008", "--json").returncode == 0, "vh2008")

for bad in [["--speed", "31"], ["--speed", "-1"], ["--speed", "nan"], ["--speed", "inf"],
            ["--speed", "5", "--steer", "0.6"], ["--speed", "5", "--steer", "nan"],
            ["--speed", "5", "--count", "1"], ["--speed", "5", "--wheelbase", "0"],
            ["--speed", "5", "--lateral-accel-max", "-1"], ["--speed", "5", "--comfort-decel-max", "0"],
            ["--speed", "5", "--step", "0"], ["--speed", "abc"], ["--speed", "5", "--family", "x"],
            ["--speed", "5", "--no-such-flag"], []]:
    r = run("fan", *bad)
    check(r.returncode == 2, f"fan {bad}: exit {r.returncode}")
    check(r.stdout == "", f"fan {bad}: no output on stdout")
    check(r.stderr.strip() != "", f"fan {bad}: a message on stderr")

# plan: a map the test writes, a reference CSV, and every kind of bad input.
import os
import tempfile

tmp = tempfile.mkdtemp(prefix="tentacles_cli_")
W = 400
pix = bytearray([254] * (W * W))
for iy in range(195, 205):  # an obstacle 20 m ahead on the x axis
    for ix in range(279, 282):
        pix[(W - 1 - iy) * W + ix] = 0
open(os.path.join(tmp, "m.pgm"), "wb").write(b"P5\n%d %d\n255\n" % (W, W) + bytes(pix))
open(os.path.join(tmp, "m.yaml"), "w").write("image: m.pgm\nresolution: 0.25\norigin: [-50, -50, 0]\n")
open(os.path.join(tmp, "ref.csv"), "w").write("x,y\n0,1\n50,1\n")
open(os.path.join(tmp, "ref1.csv"), "w").write("x,y\n0,1\n")
open(os.path.join(tmp, "refbad.csv"), "w").write("0,1\n5,nan\n")
open(os.path.join(tmp, "bad.yaml"), "w").write("image: [m.pgm\n")
open(os.path.join(tmp, "nopgm.yaml"), "w").write("image: none.pgm\nresolution: 0.25\norigin: [0, 0, 0]\n")
m = os.path.join(tmp, "m.yaml")
r = run("plan", "--grid", m, "--speed", "6", "--json")
check(r.returncode == 0, f"plan: {r.stderr}")
j = json.loads(r.stdout)
for key in ["family", "speed", "steer", "collision_distance", "dc", "selected", "fallback", "deceleration", "tentacles"]:
    check(key in j, f"plan key {key}")
for key in ["index", "navigable", "obstacle_distance", "clearance", "curvature", "trajectory", "combined"]:
    check(key in j["tentacles"][0], f"plan tentacle key {key}")
check(j["tentacles"][20]["obstacle_distance"] is not None and not j["tentacles"][20]["navigable"], "obstacle ahead")
check(j["tentacles"][j["selected"]]["navigable"], "selected is navigable")
prov = j.get("provenance", {})
check(all(k in prov for k in ["git_sha", "build_type", "compiler", "cpu", "threads", "seed"]) and
      prov.get("config", {}).get("speed") == 6 and prov["config"].get("input") == m, "plan --json records its provenance")
check(run("plan", "--grid", m, "--speed", "6", "--reference", os.path.join(tmp, "ref.csv"), "--json").returncode == 0, "reference csv")
for bad in [["--grid", os.path.join(tmp, "none.yaml"), "--speed", "6"],
            ["--grid", os.path.join(tmp, "bad.yaml"), "--speed", "6"],
            ["--grid", os.path.join(tmp, "nopgm.yaml"), "--speed", "6"],
            ["--grid", m, "--speed", "6", "--reference", os.path.join(tmp, "ref1.csv")],
            ["--grid", m, "--speed", "6", "--reference", os.path.join(tmp, "refbad.csv")],
            ["--grid", m, "--speed", "6", "--reference", os.path.join(tmp, "missing.csv")],
            ["--grid", m, "--speed", "nan"], ["--grid", m, "--speed", "6", "--a0", "-1"],
            ["--grid", m, "--speed", "6", "--engine", "warp"],
            ["--pointcloud", os.path.join(tmp, "m.pgm"), "--format", "kitti", "--speed", "3"],
            ["--speed", "6"]]:
    r = run("plan", *bad)
    check(r.returncode == 2, f"plan {bad}: exit {r.returncode}")
    check(r.stdout == "" and r.stderr.strip() != "", f"plan {bad}: one message on stderr, none on stdout")

# simulate, generate, compare, tune: outputs, exit codes, resume.
short = os.path.join(tmp, "short.json")
json.dump({"name": "short", "duration": 6.0,
           "road": {"centerline": [[-20, 0], [60, 0]], "width_left": 5.25, "width_right": 5.25},
           "obstacles": [{"shape": "circle", "center": [30, 0.3], "radius": 0.5}],
           "ego": {"x": 0, "y": 0, "heading": 0, "speed": 6.0}, "target_speed": 6.0}, open(short, "w"))
out = os.path.join(tmp, "run")
r = run("simulate", "--scenario", short, "--out", out, "--json")
check(r.returncode == 0, f"simulate: {r.stderr}")
m = json.loads(r.stdout)
for key in ["collision", "completed", "time", "distance", "min_clearance", "lateral_security_distance",
            "rms_lateral_error", "max_lateral_error", "rms_yaw_rate", "max_yaw_rate", "max_sideslip",
            "rms_steering_rate", "max_lateral_accel", "rms_jerk", "fallback_cycles", "planning_latency_us", "provenance"]:
    check(key in m, f"metrics key {key}")
for f in ["metrics.json", "trajectory.csv", "trajectory.png", "signals.png"]:
    check(os.path.exists(os.path.join(out, f)), f"simulate wrote {f}")
check(open(os.path.join(out, "trajectory.csv")).readline().strip() == "t,x,y,psi,v,yaw_rate,beta,steer,e,selected,fallback,v_cmd,speed_reason",
      "trajectory.csv columns")
bad = os.path.join(tmp, "bad.json")
open(bad, "w").write('{"road": {"centerline": [[0, 0], [10, 0]]}, "obstacles": [{"shape": "circle", "center": [5, 0], "radius": "big"}]}')
for args in [["--scenario", bad], ["--scenario", os.path.join(tmp, "none.json")], ["--scenario", short, "--family", "spiral"],
             ["--scenario", short, "--sensor", "radar"], ["--scenario", short, "--threads", "0"],
             ["--scenario", short, "--traffic", "replayed"]]:
    r = run("simulate", *args)
    check(r.returncode == 2 and r.stderr.strip() != "" and r.stdout == "", f"simulate {args}: exit {r.returncode}")
r = run("simulate", "--scenario", bad)
check("/obstacles/0/radius" in r.stderr, "the error names the JSON pointer")
# CommonRoad: a real file runs and writes a solution; broken ones exit 2 with the file and line.
data_root = os.environ.get("TENTACLES_DATA_ROOT") or os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "datasets")
cr_dir = os.path.join(data_root, "commonroad", "scenarios")
if os.path.isdir(cr_dir):
    tut = os.path.join(cr_dir, "ZAM_Tutorial-1_2_T-1.xml")
    sol = os.path.join(tmp, "solution.xml")
    r = run("simulate", "--scenario", tut, "--solution", sol, "--json")
    check(r.returncode == 0 and os.path.exists(sol), f"simulate CommonRoad: {r.stderr}")
    m = json.loads(r.stdout)
    check("goal_reached" in m and "commonroad_costs" in m and set(m["commonroad_costs"]) >= {"JB1", "SA1", "SM1", "WX1"},
          "CommonRoad metrics: goal and costs")
    r = run("simulate", "--scenario", tut, "--traffic", "reactive", "--json")
    check(r.returncode == 0 and "valid" in json.loads(r.stdout).get("official", {}),
          f"simulate CommonRoad with reactive traffic: the official verdict ({r.stderr})")
    check("KS2:SM1:ZAM_Tutorial-1_1_T-1:2020a" in open(sol).read(), "solution benchmark id")
    # The peers by name: a solution file the official checks judge, as the tentacles' are.
    for peer in ("idm_lane", "frenet"):
        psol = os.path.join(tmp, f"{peer}.xml")
        r = run("simulate", "--scenario", tut, "--agent", peer, "--solution", psol, "--json")
        pm = json.loads(r.stdout) if r.returncode == 0 else {}
        check(pm.get("agent") == peer and "valid" in pm.get("official", {}) and os.path.exists(psol),
              f"simulate --agent {peer}: the official verdict and a solution ({r.stderr})")
        r = run("check-solution", "--scenario", tut, "--solution", psol, "--json")
        check(r.returncode in (0, 1) and json.loads(r.stdout)["valid"] == pm.get("official", {}).get("valid"),
              f"check-solution on {peer}'s file agrees with its run's verdict")
    r = run("simulate", "--scenario", tut, "--agent", "nope")
    check(r.returncode == 2 and "idm_lane" in r.stderr and "frenet" in r.stderr and r.stdout == "",
          f"an unknown agent exits 2 naming the agents: {r.stderr}")
    text = open(tut).read()
    for name, broken, frag in [("v2018b.xml", text.replace('commonRoadVersion="2020a"', 'commonRoadVersion="2018b"'), "2018b"),
                               ("nan.xml", text.replace("<x>15.0</x>", "<x>nan</x>", 1), "nan"),
                               ("cut.xml", text[: len(text) // 3], "XML error")]:
        bad_xml = os.path.join(tmp, name)
        open(bad_xml, "w").write(broken)
        sol2 = os.path.join(tmp, name + ".solution.xml")
        r = run("simulate", "--scenario", bad_xml, "--solution", sol2)
        check(r.returncode == 2 and name in r.stderr and frag in r.stderr and not os.path.exists(sol2),
              f"simulate {name}: exit {r.returncode}, {r.stderr.strip()}")
    r = run("simulate", "--scenario", short, "--solution", os.path.join(tmp, "x.xml"))
    check(r.returncode == 2 and "not a CommonRoad scenario" in r.stderr, "--solution needs a CommonRoad scenario")
    r = run("simulate", "--scenario", tut, "--solution", os.path.join(tmp, "y.xml"), "--cost", "ZZ1")
    check(r.returncode == 2 and not os.path.exists(os.path.join(tmp, "y.xml")), "--cost checked before the run")
    # check-solution: the run's own file agrees with the run's verdict; exit 0 valid, 1 not, 2 bad input.
    r = run("check-solution", "--scenario", tut, "--solution", sol, "--json")
    v = json.loads(r.stdout) if r.stdout else {}
    check(r.returncode == (0 if m["official"]["valid"] else 1) and v.get("valid") == m["official"]["valid"],
          f"check-solution on the run's own file: exit {r.returncode}, {r.stderr.strip()}")
    check(v.get("checks", {}).get("start", {}).get("passed") is True, "the run's solution starts at the initial state")
    moved = os.path.join(tmp, "moved.xml")
    first_x = re.search(r"<x>([-0-9.]+)</x>", open(sol).read()).group(1)
    open(moved, "w").write(open(sol).read().replace(f"<x>{first_x}</x>", f"<x>{float(first_x) - 1.42:.6f}</x>", 1))
    r = run("check-solution", "--scenario", tut, "--solution", moved, "--json")
    check(r.returncode == 1 and json.loads(r.stdout)["checks"]["start"]["first_failing_step"] == 0,
          f"a solution at the rear axle fails the start check: exit {r.returncode}")
    other = os.path.join(cr_dir, "USA_US101-4_1_T-1.xml")
    for name, text2, frag in [("notxml.xml", "not xml", "XML error"),
                              ("gap.xml", re.sub(r"<time>1</time>", "<time>2</time>", open(sol).read(), count=1), "missing"),
                              ("model.xml", open(sol).read().replace("KS2:", "QQ2:"), "QQ")]:
        p = os.path.join(tmp, name)
        open(p, "w").write(text2)
        r = run("check-solution", "--scenario", tut, "--solution", p)
        check(r.returncode == 2 and name in r.stderr and frag in r.stderr and r.stdout == "",
              f"check-solution {name}: exit {r.returncode}, {r.stderr.strip()}")
    r = run("check-solution", "--scenario", other, "--solution", sol)
    check(r.returncode == 2 and "a solution for ZAM_Tutorial" in r.stderr, f"check-solution on another scenario: {r.stderr.strip()}")
    # compare --solutions: the run's own file as another planner's family, judged the same way.
    ext = os.path.join(tmp, "ext")
    os.makedirs(ext, exist_ok=True)
    shutil.copy(sol, os.path.join(ext, "tutorial.xml"))
    r = run("compare", "--scenarios", tut, "--families", "clothoid", "--solutions", f"mine={ext}",
            "--out", os.path.join(tmp, "cmp_ext"))
    cj = json.load(open(os.path.join(tmp, "cmp_ext", "compare.json"))) if r.returncode == 0 else {}
    fams = {f["family"]: f["successes"] for f in cj.get("families", [])}
    check(r.returncode == 0 and fams.get("mine") == fams.get("clothoid") and cj["external"][0]["ties"] == 1,
          f"compare --solutions: {r.returncode} {fams} {r.stderr.strip()}")
    r = run("compare", "--scenarios", tut, "--solutions", "clothoid=" + ext, "--out", os.path.join(tmp, "cmp_bad"))
    check(r.returncode == 2 and "built-in" in r.stderr, f"compare --solutions with a built-in name: {r.stderr.strip()}")
else:
    check(False, f"no CommonRoad data at {cr_dir}")
# ground-eval: a frame pair, a folder of pairs where one bad frame is reported and the rest go on,
# and bad input with exit 2 naming the file and the value.
sk = os.path.join(data_root, "lidar", "semantickitti")
frames = os.path.join(tmp, "frames")
os.makedirs(frames, exist_ok=True)
for name in ("a", "b"):
    shutil.copy(os.path.join(sk, "seq00_000000.bin"), os.path.join(frames, name + ".bin"))
    shutil.copy(os.path.join(sk, "seq00_000000.label"), os.path.join(frames, name + ".label"))
r = run("ground-eval", "--cloud", os.path.join(sk, "seq00_000000.bin"), "--repeats", "2", "--json")
ge = json.loads(r.stdout) if r.returncode == 0 else {}
check(r.returncode == 0 and ge["protocol"] == "patchwork" and ge["ground_model"] == "zones"
      and ge["time"]["repeats"] == 2 and ge["frames"][0]["points"] == 124668
      and ge["frames"][0]["corridor"]["agrees"] and ge["provenance"]["config"]["protocol"] == "patchwork",
      f"ground-eval on the shared frame: {r.returncode} {r.stderr.strip()}")
r = run("ground-eval", "--cloud", frames, "--repeats", "1", "--json")
gf = json.loads(r.stdout) if r.returncode == 0 else {}
check(r.returncode == 0 and len(gf["frames"]) == 2 and gf["total"]["tp"] == 2 * ge["total"]["tp"],
      f"ground-eval over a folder: {r.returncode} {r.stderr.strip()}")
open(os.path.join(frames, "b.label"), "wb").write(b"\0" * 12)
r = run("ground-eval", "--cloud", frames, "--repeats", "1", "--json")
gf = json.loads(r.stdout) if r.returncode == 0 else {}
check(r.returncode == 0 and len(gf["frames"]) == 1 and "b.label: 3 labels for 124668 points" in r.stderr
      and len(gf["errors"]) == 1, f"ground-eval: one bad frame reported, the rest judged: {r.stderr.strip()}")
for args, frag in [(["--cloud", os.path.join(frames, "b.bin")], "b.label: 3 labels"),
                   (["--cloud", os.path.join(frames, "none.bin")], "none.bin"),
                   (["--cloud", os.path.join(frames, "a.bin"), "--protocol", "loose"], "loose"),
                   (["--cloud", os.path.join(frames, "a.bin"), "--repeats", "0"], "repeats = 0"),
                   (["--cloud", os.path.join(frames, "a.bin"), "--pitch", "45"], "pitch = 45"),
                   (["--cloud", os.path.join(frames, "a.bin"), "--zone-max-range", "1"], "zone_max_range")]:
    r = run("ground-eval", *args, "--json")
    check(r.returncode == 2 and frag in r.stderr and r.stdout == "", f"ground-eval {args}: {r.returncode} {r.stderr.strip()}")
r = run("plan", "--grid", os.path.join(SRC, "datasets", "maps", "none.yaml"), "--speed", "3", "--save-labels",
        os.path.join(tmp, "l.csv"))
check(r.returncode == 2 and not os.path.exists(os.path.join(tmp, "l.csv")), "plan --save-labels needs a point cloud")
gen = os.path.join(tmp, "gen.json")
r = run("generate", "--obstacles", "3", "--seed", "5", "--out", gen)
check(r.returncode == 0 and os.path.exists(gen), f"generate: {r.stderr}")
r2 = run("generate", "--obstacles", "3", "--seed", "5")
check(json.loads(r2.stdout) == json.load(open(gen)), "generate is deterministic for a seed")
check(json.load(open(gen))["provenance"]["config"] == {"generator": "random_road", "track": "", "obstacles": 3, "seed": 5,
                                                       "speed": 10.0, "duration": 0.0}, "generate records its provenance")
check(run("generate", "--track", "racetracks/tracks/NoSuchTrack.csv").returncode == 2, "generate: missing track")
# generate --count writes a reproducible road suite; each file records its generator arguments.
suite_a, suite_b = os.path.join(tmp, "suite_a"), os.path.join(tmp, "suite_b")
check(run("generate", "--count", "6", "--seed", "4", "--out", suite_a).returncode == 0, "generate --count")
run("generate", "--count", "6", "--seed", "4", "--out", suite_b)
names = sorted(os.listdir(suite_a))
check(len(names) == 6 and names == sorted(os.listdir(suite_b))
      and all(open(os.path.join(suite_a, n)).read() == open(os.path.join(suite_b, n)).read() for n in names),
      "generate --count is reproducible for a seed")
g0 = json.load(open(os.path.join(suite_a, names[0])))["provenance"]["config"]
check(g0["generator"] == "road_suite" and g0["seed"] == 4 and g0["index"] == 0 and "speed" in g0["difficulty"]
      and 4.0 <= g0["difficulty"]["speed"] <= 15.0, f"a suite file records its generator: {g0}")
speeds = {json.load(open(os.path.join(suite_a, n)))["target_speed"] for n in names}
check(len(speeds) == 6, "the suite's roads differ in difficulty")
r = run("generate", "--count", "3")
check(r.returncode == 2 and "--out" in r.stderr and not r.stdout, f"generate --count without --out: {r.stderr}")
cmp_dir = os.path.join(tmp, "cmp")
r = run("compare", "--scenarios", short + "," + gen, "--families", "clothoid,circular", "--out", cmp_dir)
check(r.returncode == 0, f"compare: {r.stderr}")
c = json.load(open(os.path.join(cmp_dir, "compare.json")))
check(len(c["runs"]) == 4 and len(c["claims"]) == 4, "compare: 2 scenarios x 2 families, 4 claims (lateral and longitudinal smoothness apart)")
check(all(os.path.getsize(os.path.join(cmp_dir, p)) > 0 for p in ["compare_success.png", "compare_pairs.png"]),
      "compare: the success and paired-difference plots")
check(all(k in c["provenance"] for k in ["git_sha", "build_type", "compiler", "cpu", "threads", "seed", "config"]), "provenance")
check(run("compare", "--scenarios", tmp + "/nothing_here").returncode == 2, "compare: bad list")
# In a batch one bad file is reported and the others still run (exit 0); all bad: exit 2, no output.
bad_cmp = os.path.join(tmp, "bad_in_batch.json")
open(bad_cmp, "w").write('{"name": 3}')
cmp2 = os.path.join(tmp, "cmp2")
r = run("compare", "--scenarios", short + "," + bad_cmp, "--families", "clothoid", "--out", cmp2)
c2 = json.load(open(os.path.join(cmp2, "compare.json")))
check(r.returncode == 0 and "bad_in_batch.json" in r.stderr and len(c2["runs"]) == 1
      and len(c2["load_errors"]) == 1 and "bad_in_batch.json" in c2["load_errors"][0],
      f"compare: a bad file in a batch is reported and the rest run: {r.stderr}")
# --suite NAME names a scenario set (resolution tested in test_studies.cpp: running the whole
# paper suite here would take minutes under the sanitizers); exactly one of --scenarios and --suite.
r = run("compare", "--suite", "nope", "--out", os.path.join(tmp, "cmp_nope"))
check(r.returncode == 2 and "nope" in r.stderr and not os.path.exists(os.path.join(tmp, "cmp_nope", "compare.json")),
      "compare: an unknown suite")
check(run("compare", "--suite", "paper", "--scenarios", short).returncode == 2, "compare: --suite and --scenarios")
# tune takes --train and --test, or --suite alone (split alternately).
r = run("tune", "--out", os.path.join(tmp, "tune_none"))
check(r.returncode == 2 and "--suite" in r.stderr, f"tune: no scenario set: {r.stderr}")
r = run("tune", "--suite", "paper", "--train", short, "--out", os.path.join(tmp, "tune_both"))
check(r.returncode == 2 and not os.path.exists(os.path.join(tmp, "tune_both")),
      f"tune: --suite with --train: {r.stderr}")
r = run("tune", "--suite", "nope", "--out", os.path.join(tmp, "tune_nope"))
check(r.returncode == 2 and "nope" in r.stderr, f"tune: an unknown suite: {r.stderr}")
cmp3 = os.path.join(tmp, "cmp3")
r = run("compare", "--scenarios", bad_cmp, "--families", "clothoid", "--out", cmp3)
check(r.returncode == 2 and "bad_in_batch.json" in r.stderr and not os.path.exists(cmp3),
      f"compare: every file bad is an error, with no output: {r.stderr}")
tdir = os.path.join(tmp, "tune")
targs = ["tune", "--train", short, "--test", short, "--params", "a0,a2,Lc", "--algorithm", "LN_BOBYQA", "--out", tdir]
r = run(*targs, "--budget", "4")
check(r.returncode == 0, f"tune: {r.stderr}")
rows = open(os.path.join(tdir, "log.csv")).read().strip().splitlines()
check(len(rows) == 5, f"tune log: header + 4 evaluations, got {len(rows)}")
r = run(*targs, "--budget", "7", "--resume")
check(r.returncode == 0, f"tune --resume: {r.stderr}")
t = json.load(open(os.path.join(tdir, "tune.json")))
check(t["resumed_evaluations"] == 4 and t["evaluations"] == 7, f"resume replayed 4 of 7: {t['resumed_evaluations']}, {t['evaluations']}")
rows2 = open(os.path.join(tdir, "log.csv")).read().strip().splitlines()
check(rows2[:5] == rows, "resume keeps the logged evaluations")
tdir2 = os.path.join(tmp, "tune2")
targs2 = ["tune", "--train", short, "--test", short, "--params", "a0,a2,Lc", "--algorithm", "LN_BOBYQA", "--budget", "7", "--out", tdir2]
check(run(*targs2).returncode == 0, "tune again")
t2 = json.load(open(os.path.join(tdir2, "tune.json")))
check(t2["params"] == t["params"] and t2["train"] == t["train"] and t2["test"] == t["test"], "the same seed gives the same result twice")
# best_params.json: the best point as a params file; simulate --params reproduces the objective.
best = os.path.join(tdir2, "best_params.json")
bp = json.load(open(best))
check(set(bp) == {"provenance", "planner", "fan"} and set(bp["fan"]) == {"lc_scale"}, f"best_params sections: {sorted(bp)}")
r = run("simulate", "--scenario", short, "--params", best, "--json")
check(r.returncode == 0, f"simulate --params: {r.stderr}")
m = json.loads(r.stdout)
dur = json.load(open(short)).get("duration", 60.0)
obj = (1000.0 if m["collision"] or not m["completed"] else 0.0) + m["rms_lateral_error"] + m["rms_steer"] + \
    m["rms_steering_rate"] + 0.1 * m["rms_accel"] + 0.1 * m["rms_jerk"] + m["time"] / dur
check(abs(obj - t2["train"]["best"]) <= 1e-9 * max(1.0, abs(obj)), f"simulate --params best_params.json gives the tuned objective: {obj} vs {t2['train']['best']}")
check(m["provenance"]["config"]["fan"]["lc_scale"] == bp["fan"]["lc_scale"], "the params file's value is recorded")
# tune --params best_params.json starts from the file's values.
tdir3 = os.path.join(tmp, "tune3")
r = run("tune", "--train", short, "--test", short, "--params", best, "--algorithm", "LN_BOBYQA", "--budget", "2", "--out", tdir3)
check(r.returncode == 0, f"tune --params FILE: {r.stderr}")
t3 = json.load(open(os.path.join(tdir3, "tune.json")))
check(t3["params"]["Lc"]["start"] == bp["fan"]["lc_scale"] and t3["params"]["a0"]["start"] == bp["planner"]["a0"],
      f"tune starts from the params file: {t3['params']}")
badp = os.path.join(tmp, "badparams.json")
for text, frag in [('{"fan": {"nope": 1}}', "/fan/nope"), ('{"wheels": {}}', "/wheels"), ('{"planner": {"a0": -1}}', "/planner/a0"), ('[1]', "must be an object")]:
    open(badp, "w").write(text)
    r = run("simulate", "--scenario", short, "--params", badp)
    check(r.returncode == 2 and "badparams.json" in r.stderr and frag in r.stderr, f"bad params file {text}: {r.stderr.strip()}")
r = run("simulate", "--scenario", short, "--params", os.path.join(tmp, "missing.json"))
check(r.returncode == 2 and "missing.json" in r.stderr, "missing params file")
check(run("tune", "--train", short, "--test", short, "--algorithm", "NOPE", "--out", tdir).returncode == 2, "tune: bad algorithm")
check(run("tune", "--train", short, "--test", short, "--params", "a9", "--out", tdir).returncode == 2, "tune: bad param")
# In a batch one bad file is reported and the batch goes on, tune included; a set left empty stops it.
tbad = os.path.join(tmp, "tune_bad")
r = run("tune", "--train", f"{short},{bad}", "--test", short, "--budget", "2", "--algorithm", "LN_BOBYQA", "--out", tbad)
tj = json.load(open(os.path.join(tbad, "tune.json"))) if r.returncode == 0 else {}
check(r.returncode == 0 and "bad" in r.stderr and len(tj.get("load_errors", [])) == 1,
      f"tune: a bad training file is reported and left out: {r.returncode} {r.stderr.strip()[-200:]}")
r = run("tune", "--train", bad, "--test", short, "--budget", "2", "--out", os.path.join(tmp, "tune_bad2"))
check(r.returncode == 2 and "no scenario loaded" in r.stderr, f"tune: a training set left empty: {r.stderr.strip()[-200:]}")
# A peer's cost weight tunes by name.
r = run("tune", "--family", "frenet", "--train", short, "--test", short, "--params", "frenet.k_jerk", "--budget", "2",
        "--algorithm", "LN_BOBYQA", "--out", os.path.join(tmp, "tune_frenet"))
check(r.returncode == 0 and "k_jerk" in open(os.path.join(tmp, "tune_frenet", "best_params.json")).read(),
      f"tune --family frenet --params frenet.k_jerk: {r.stderr.strip()[-200:]}")
# Without --params a family tunes its own five: frenet its cost weights, idm_lane its IDM model.
for fam, key in (("frenet", "frenet.k_speed"), ("idm_lane", "idm_lane.headway"), ("circular", "dc")):
    out = os.path.join(tmp, "tune_own_" + fam)
    r = run("tune", "--family", fam, "--train", short, "--test", short, "--budget", "2", "--algorithm", "LN_BOBYQA", "--out", out)
    params = json.load(open(os.path.join(out, "tune.json")))["params"] if r.returncode == 0 else {}
    check(len(params) == 5 and key in params, f"tune --family {fam} tunes its own five: {list(params)} {r.stderr.strip()[-200:]}")
# A parameter the agent does not read, or a bound its rule refuses, is an input error.
for fam, params, bounds in (("frenet", "a0", ""), ("idm_lane", "frenet.k_jerk", ""), ("clothoid", "idm_lane.headway", ""),
                            ("idm_lane", "idm_lane.accel_max", "idm_lane.accel_max=0:2")):
    out = os.path.join(tmp, "tune_wrong")
    r = run("tune", "--family", fam, "--train", short, "--test", short, "--params", params, *(["--bounds", bounds] if bounds else []), "--out", out)
    check(r.returncode == 2 and params in r.stderr and not os.path.exists(out), f"tune --family {fam} --params {params}: {r.returncode} {r.stderr.strip()[-200:]}")
# tune --families: each tuned with the same budget, then both comparisons on the test set.
fdir = os.path.join(tmp, "tune_families")
r = run("tune", "--families", "clothoid,idm_lane", "--train", short, "--test", f"{short},{bad}", "--budget", "2",
        "--algorithm", "LN_BOBYQA", "--out", fdir)
fj = json.load(open(os.path.join(fdir, "families.json"))) if r.returncode == 0 else {}
tuned = json.load(open(os.path.join(fdir, "test_tuned", "compare.json"))) if r.returncode == 0 else {}
check(r.returncode == 0 and [f["family"] for f in fj.get("families", [])] == ["clothoid", "idm_lane"] and fj["budget"] == 2
      and len(fj["load_errors"]) == 1 and sorted(f["family"] for f in tuned["families"]) == ["clothoid", "idm_lane"]
      and all(json.load(open(os.path.join(fdir, f, "tune.json")))["evaluations"] == 2 for f in ("clothoid", "idm_lane")),
      f"tune --families: {r.returncode} {r.stderr.strip()[-300:]}")
r = run("tune", "--families", "clothoid", "--params", "a0", "--train", short, "--test", short, "--out", os.path.join(tmp, "tf2"))
check(r.returncode == 2, f"tune --families with --params: {r.returncode}")

# A tuning study killed with SIGKILL loses at most the evaluation in flight and resumes to the
# same result as an uninterrupted run.
import signal
import time
kdir, udir = os.path.join(tmp, "killed"), os.path.join(tmp, "uninterrupted")
kargs = ["tune", "--train", short + "," + short, "--test", short, "--params", "a0,Lc", "--algorithm", "LN_SBPLX", "--budget", "10"]
check(run(*kargs, "--out", udir).returncode == 0, "uninterrupted tune")


def start_tune_until_logged(out, lines=4):
    """Starts the tune and returns once its log holds `lines` lines (header included)."""
    proc = subprocess.Popen([BIN, *kargs, "--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline:
        try:
            if len(open(os.path.join(out, "log.csv")).read().splitlines()) >= lines:
                break
        except FileNotFoundError:
            pass
        time.sleep(0.05)
    return proc


proc = start_tune_until_logged(kdir)
proc.send_signal(signal.SIGKILL)
proc.wait()
with open(os.path.join(kdir, "log.csv"), "a") as f:
    f.write("7,0.3")  # as if killed in the middle of writing a line
r = run(*kargs, "--out", kdir, "--resume")
check(r.returncode == 0, f"resume after SIGKILL: {r.stderr}")
ku, kk = json.load(open(os.path.join(udir, "tune.json"))), json.load(open(os.path.join(kdir, "tune.json")))
check(kk["resumed_evaluations"] >= 3, f"resumed {kk['resumed_evaluations']} evaluations")
check(kk["params"] == ku["params"] and kk["train"] == ku["train"], "resumed study reaches the uninterrupted result")
check(open(os.path.join(kdir, "log.csv")).read() == open(os.path.join(udir, "log.csv")).read(), "the logs agree line for line")

# The same with SIGINT (Ctrl-C): the study stops, no tune.json, and --resume completes it.
idir = os.path.join(tmp, "interrupted")
proc = start_tune_until_logged(idir)
proc.send_signal(signal.SIGINT)
proc.wait()
check(proc.returncode != 0 and not os.path.exists(os.path.join(idir, "tune.json")), "SIGINT stops the study before its result")
r = run(*kargs, "--out", idir, "--resume")
check(r.returncode == 0, f"resume after SIGINT: {r.stderr}")
check(open(os.path.join(idir, "log.csv")).read() == open(os.path.join(udir, "log.csv")).read(), "SIGINT: the logs agree")

print(f"cli_contract: {'ok' if failures == 0 else str(failures) + ' failures'}")
sys.exit(1 if failures else 0)
