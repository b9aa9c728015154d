#!/usr/bin/python3
"""An independent implementation of the planner's definitions (issue: reference engine), in plain
Python, against `tentacles plan` with every engine, on maps this script makes from seeds.
Tolerances of the issue: navigability identical except within 0.5 m of Lc; obstacle distances
within ±0.5 m; the selected tentacle identical wherever the best two combined scores differ by
more than 0.02; the fallback flagged whenever nothing is navigable.
Usage: independent_plan_check.py PATH/TO/tentacles"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile

BIN = sys.argv[1]
failures = 0


def fail(msg):
    global failures
    failures += 1
    print("FAIL:", msg)


def fan(v, d0):
    wheelbase, dmax, amax, acmax = 2.61, 0.5, 3.0, 1.5
    L = 7 * v - 5 if v > 1 else 2.0
    lc = max(v * v / acmax, 2.0)
    klim = math.tan(dmax) / wheelbase
    kmax = min(amax / (v * v), klim) if v > 0 else klim
    k0 = math.tan(d0) / wheelbase
    dc = 1.4 + 0.2 * v / 3 if v < 3 else 1.6 + 0.6 * (v - 3) / 15
    tentacles = []
    for i in range(41):
        sigma = (-kmax - k0) / lc + i * (2 * kmax / lc) / 40
        tentacles.append((sigma, sample(k0, sigma, klim, L)))
    return L, lc, kmax, dc, tentacles


def sample(k0, sigma, klim, L, step=0.25, sub=8):
    """Points every 0.25 m, the last at L, by Simpson on the saturated curvature."""
    def kappa(s):
        return max(-klim, min(klim, k0 + sigma * s))
    pts = []
    x = y = th = 0.0
    s = 0.0
    targets = [k * step for k in range(int(L / step + 1e-9) + 1)]
    if abs(targets[-1] - L) > 1e-9:
        targets.append(L)
    for t in targets:
        while s < t - 1e-12:
            h = min(t - s, step) / sub
            for _ in range(sub):
                # Simpson on heading: θ(s+τ) = θ + ∫κ; position by Simpson of cos/sin θ.
                th_mid = th + h / 6 * (kappa(s) + 4 * kappa(s + h / 4) + kappa(s + h / 2))
                th_end = th + h / 6 * (kappa(s) + 4 * kappa(s + h / 2) + kappa(s + h))
                x += h / 6 * (math.cos(th) + 4 * math.cos(th_mid) + math.cos(th_end))
                y += h / 6 * (math.sin(th) + 4 * math.sin(th_mid) + math.sin(th_end))
                th = th_end
                s += h
        pts.append((t, x, y, th))
    return pts


def classify(pts, dc, occ, n, res, origin):
    for (s, x, y, _) in pts:
        i0 = math.ceil((x - dc - origin) / res - 0.5)
        i1 = math.floor((x + dc - origin) / res - 0.5)
        j0 = math.ceil((y - dc - origin) / res - 0.5)
        j1 = math.floor((y + dc - origin) / res - 0.5)
        for j in range(max(j0, 0), min(j1, n - 1) + 1):
            cy = origin + (j + 0.5) * res
            for i in range(max(i0, 0), min(i1, n - 1) + 1):
                cx = origin + (i + 0.5) * res
                if (cx - x) ** 2 + (cy - y) ** 2 <= dc * dc and occ[j][i]:
                    return s
    return None


def plan(v, d0, occ, n, res, origin):
    L, lc, kmax, dc, tentacles = fan(v, d0)
    recs = []
    for i, (sigma, pts) in enumerate(tentacles):
        d = classify(pts, dc, occ, n, res, origin)
        nav = d is None or d >= lc
        clear = 0.0 if d is None else 2 - 2 / (1 + math.exp(-math.log(3) / 20 * d))
        curv = abs(sigma) / (2 * kmax / lc)
        sc = min(lc, L)
        # The point at min(Lc, L): interpolate the samples.
        p = min(pts, key=lambda q: abs(q[0] - sc))
        b = abs(p[2])
        alpha = abs(math.atan2(math.sin(p[3]), math.cos(p[3])))
        recs.append({"d": d, "nav": nav, "clear": clear, "curv": curv, "vd": b + 0.3 * alpha, "sigma": sigma})
    lo = min(r["vd"] for r in recs)
    hi = max(r["vd"] for r in recs)
    for r in recs:
        r["traj"] = (r["vd"] - lo) / (hi - lo) if hi > lo else 0.0
        r["comb"] = 0.1 * r["clear"] + 0.2 * r["curv"] + 0.5 * r["traj"]
    navs = [i for i, r in enumerate(recs) if r["nav"]]
    return lc, recs, navs


def write_map(path, occ, n, res, origin):
    pix = bytearray(n * n)
    for j in range(n):
        for i in range(n):
            pix[(n - 1 - j) * n + i] = 0 if occ[j][i] else 254
    open(path + ".pgm", "wb").write(b"P5\n%d %d\n255\n" % (n, n) + bytes(pix))
    open(path + ".yaml", "w").write(f"image: {os.path.basename(path)}.pgm\nresolution: {res}\norigin: [{origin}, {origin}, 0.0]\n")


tmp = tempfile.mkdtemp(prefix="tentacles_indep_")
n, res = 160, 0.25
origin = -n * res / 2
for case in range(16):
    rng = random.Random(4242 + case)
    occ = [[False] * n for _ in range(n)]
    for _ in range(rng.randint(0, 40)):
        cx, cy, r = rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(0.3, 2.0)
        if math.hypot(cx, cy) < 2.5 + r:
            continue
        for j in range(n):
            for i in range(n):
                if (origin + (i + 0.5) * res - cx) ** 2 + (origin + (j + 0.5) * res - cy) ** 2 <= r * r:
                    occ[j][i] = True
    v = rng.choice([2.0, 3.0, 3.7, 4.5])
    d0 = round(rng.uniform(-0.45, 0.45), 4)
    path = os.path.join(tmp, f"m{case}")
    write_map(path, occ, n, res, origin)
    lc, recs, navs = plan(v, d0, occ, n, res, origin)
    print(f"case {case}: v={v} steer={d0}: {len(navs)} of 41 navigable, {sum(r['d'] is not None for r in recs)} see an obstacle")
    for engine in ["reference", "scalar", "fast"]:
        r = subprocess.run([BIN, "plan", "--grid", path + ".yaml", "--speed", str(v), "--steer", str(d0),
                            "--engine", engine, "--json"], capture_output=True, text=True, timeout=300)
        if r.returncode != 0:
            fail(f"case {case} {engine}: exit {r.returncode}: {r.stderr}")
            continue
        j = json.loads(r.stdout)
        tag = f"case {case} v={v} steer={d0} {engine}"
        for i, t in enumerate(j["tentacles"]):
            mine = recs[i]
            if (mine["d"] is None) != (t["obstacle_distance"] is None):
                fail(f"{tag} tentacle {i}: obstacle {mine['d']} vs {t['obstacle_distance']}")
            elif mine["d"] is not None and abs(mine["d"] - t["obstacle_distance"]) > 0.5:
                fail(f"{tag} tentacle {i}: obstacle distance {mine['d']} vs {t['obstacle_distance']}")
            near_lc = mine["d"] is not None and abs(mine["d"] - lc) <= 0.5
            if mine["nav"] != t["navigable"] and not near_lc:
                fail(f"{tag} tentacle {i}: navigable {mine['nav']} vs {t['navigable']}")
        if not navs:
            if not j["fallback"]:
                fail(f"{tag}: nothing navigable, no fallback flagged")
        else:
            best = sorted(navs, key=lambda i: recs[i]["comb"])
            clear_winner = len(best) == 1 or recs[best[1]]["comb"] - recs[best[0]]["comb"] > 0.02
            if clear_winner and j["selected"] != best[0]:
                fail(f"{tag}: selected {j['selected']} vs {best[0]}")
            if j["fallback"]:
                fail(f"{tag}: fallback flagged with navigable tentacles")

print(f"independent_plan_check: {'ok' if failures == 0 else str(failures) + ' failures'}")
sys.exit(1 if failures else 0)
