#!/usr/bin/python3
"""The run viewer and the comparison index, in headless Chromium (Debian chromium).

- cycles.json against the run: one record per planning cycle (plan_cycles), and each cycle's
  selected tentacle and fallback state equal to trajectory.csv's at that time and to the
  metrics' fallback count.
- viewer.html opened at a cycle, then stepped with the arrow keys: the DOM shows the selected
  tentacle, fallback state and cycle index of cycles.json at the cycle reached.
- a screenshot that is not blank, and no network request (Chromium's net log, and no request
  the page's Content-Security-Policy refused).
- compare --out --runs: index.html lists every run with a link to its viewer.

Usage: viewer_check.py TENTACLES_BINARY SOURCE_DIR
"""
import csv
import html.parser
import json
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]
SCENARIOS = os.path.join(SRC, "datasets", "scenarios")
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL:", msg)


def chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    sys.exit("viewer_check: chromium is not installed (scripts/packages.txt lists it; scripts/setup installs it)")


def browse(url, tmp, *extra):
    """One headless Chromium run on a file URL: its stdout and stderr, and the net log's events."""
    netlog = os.path.join(tmp, "netlog.json")
    args = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--disable-default-apps", f"--user-data-dir={os.path.join(tmp, 'profile')}",
            "--enable-logging=stderr", "--v=0", f"--log-net-log={netlog}", "--net-log-capture-mode=Everything",
            "--window-size=1500,1000", *extra, url]
    r = subprocess.run(args, capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        fail(f"chromium exit {r.returncode}: {r.stderr[-500:]}")
    log = {}
    if os.path.exists(netlog):
        with open(netlog) as f:
            text = f.read()
        try:
            log = json.loads(text)
        except json.JSONDecodeError:
            try:  # a log cut at exit: close its event list
                log = json.loads(text.rstrip().rstrip(",") + "]}")
            except json.JSONDecodeError as e:
                fail(f"net log does not parse: {e}")
    return r.stdout, r.stderr, page_requests(log)


def page_requests(log):
    """The URLs the page asked for (a request with the page as its initiator), beyond its own file.
    The browser's own background requests (updates, time) have no initiator: "not an origin"."""
    types = log.get("constants", {}).get("logEventTypes", {})
    start = types.get("URL_REQUEST_START_JOB")
    urls = set()
    for e in log.get("events", []):
        p = e.get("params") or {}
        url = p.get("url")
        if e.get("type") == start and url and p.get("initiator") != "not an origin":
            if not url.startswith(("file:", "data:")):
                urls.add(url)
    return urls


class Ids(html.parser.HTMLParser):
    """The text of every element with an id."""

    def __init__(self):
        super().__init__()
        self.text, self.stack = {}, []

    def handle_starttag(self, tag, attrs):
        self.stack.append(dict(attrs).get("id"))

    def handle_endtag(self, tag):
        if self.stack:
            self.stack.pop()

    def handle_data(self, data):
        if self.stack and self.stack[-1]:
            self.text[self.stack[-1]] = self.text.get(self.stack[-1], "") + data


def dom_ids(dom):
    p = Ids()
    p.feed(dom)
    return p.text


def check_cycles(run_dir):
    with open(os.path.join(run_dir, "cycles.json")) as f:
        data = json.load(f)
    with open(os.path.join(run_dir, "metrics.json")) as f:
        metrics = json.load(f)
    with open(os.path.join(run_dir, "trajectory.csv")) as f:
        rows = {round(float(r["t"]), 3): r for r in csv.DictReader(f)}
    cycles = data["cycles"]
    if len(cycles) != metrics["plan_cycles"]:
        fail(f"{run_dir}: {len(cycles)} cycles, plan_cycles {metrics['plan_cycles']}")
    if sum(c["fallback"] for c in cycles) != metrics["fallback_cycles"]:
        fail(f"{run_dir}: fallback cycles differ from the metrics")
    for k, c in enumerate(cycles):
        row = rows.get(round(c["t"], 3))
        if row is None:
            fail(f"{run_dir}: cycle {k} at t = {c['t']} has no trajectory row")
            continue
        if int(row["selected"]) != c["selected"] or int(row["fallback"]) != int(c["fallback"]):
            fail(f"{run_dir}: cycle {k}: selected {c['selected']} / fallback {c['fallback']}, "
                 f"trajectory {row['selected']} / {row['fallback']}")
        n = len(c["tentacles"]["navigable"])
        if not 0 <= c["selected"] < n:
            fail(f"{run_dir}: cycle {k}: selected {c['selected']} outside the fan of {n}")
        g = c["grid"]
        if sum(g["blocked_runs"]) != (g["ix1"] - g["ix0"] + 1) * (g["iy1"] - g["iy0"] + 1):
            fail(f"{run_dir}: cycle {k}: the run lengths do not cover the box")
    return cycles


def check_viewer(run_dir, cycles, tmp):
    # Open two cycles before the first fallback cycle and step there with the arrow keys.
    first_fallback = next((k for k, c in enumerate(cycles) if c["fallback"]), None)
    if first_fallback is None or first_fallback < 2:
        fail(f"{run_dir}: the test run needs a fallback cycle after cycle 2")
        return
    start = first_fallback - 2
    url = "file://" + os.path.abspath(os.path.join(run_dir, "viewer.html")) + \
        f"#cycle={start}&keys=ArrowRight,ArrowRight"
    dom, err, requests = browse(url, tmp, "--dump-dom")
    ids = dom_ids(dom)
    want = cycles[first_fallback]
    got = (ids.get("cycle-index"), ids.get("selected"), ids.get("fallback"))
    expect = (str(first_fallback), str(want["selected"]), "yes" if want["fallback"] else "no")
    if got != expect:
        fail(f"viewer at cycle {start} + 2 arrow keys shows (cycle, selected, fallback) {got}, cycles.json {expect}")
    if "fallback" not in (ids.get("banner") or ""):
        fail(f"no fallback banner at the fallback cycle {first_fallback}: {ids.get('banner')!r}")
    # And a cycle that is not a fallback, reached by the hash alone.
    normal = next(k for k, c in enumerate(cycles) if not c["fallback"] and k > 3)
    dom, _, more = browse(url.split("#")[0] + f"#cycle={normal}", tmp, "--dump-dom")
    requests |= more
    ids = dom_ids(dom)
    if (ids.get("selected"), ids.get("fallback")) != (str(cycles[normal]["selected"]), "no"):
        fail(f"viewer at cycle {normal}: {ids.get('selected')}, {ids.get('fallback')}")
    shot = os.path.join(tmp, "shot.png")
    _, err2, more = browse(url, tmp, f"--screenshot={shot}")
    requests |= more
    if not os.path.exists(shot):
        fail("no screenshot")
    else:
        img = mpimg.imread(shot)
        colours = len({tuple(p) for p in (img[::7, ::7, :3] * 255).astype(int).reshape(-1, 3)})
        if img.std() < 0.05 or colours < 50:
            fail(f"the screenshot looks blank: std {img.std():.3f}, {colours} colours")
    if requests:
        fail(f"the viewer made network requests: {sorted(requests)[:5]}")
    for log in (err, err2):
        if "Refused to" in log or "Content Security Policy" in log:
            fail("the page tried a request its policy refused: " +
                 next(line for line in log.splitlines() if "Refused" in line or "Content Security" in line))
        if "Uncaught" in log:
            fail("a script error: " + next(line for line in log.splitlines() if "Uncaught" in line))


def check_index(tmp):
    out = os.path.join(tmp, "compare")
    scen = ",".join(os.path.join(SCENARIOS, n + ".json") for n in ("obstacle_avoidance_6mps", "narrow_gate_10mps"))
    r = subprocess.run([BIN, "compare", "--scenarios", scen, "--families", "clothoid,circular/clothoid",
                        "--out", out, "--runs"], capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        fail(f"compare --runs: exit {r.returncode}: {r.stderr[-300:]}")
        return
    with open(os.path.join(out, "compare.json")) as f:
        runs = json.load(f)["runs"]
    dom, err, requests = browse("file://" + os.path.abspath(os.path.join(out, "index.html")), tmp, "--dump-dom")
    links = [line for line in dom.split("<a ")[1:]]
    if len(links) != len(runs):
        fail(f"index.html: {len(links)} viewer links for {len(runs)} runs")
    for run in runs:
        folder = run["scenario"] + "_" + run["family"].replace("/", "-")
        viewer = os.path.join(out, "runs", folder, "viewer.html")
        if not os.path.exists(viewer):
            fail(f"no viewer for {folder}")
        if f'href="runs/{folder}/viewer.html"' not in dom:
            fail(f"index.html links no viewer for {folder}")
        check_cycles(os.path.join(out, "runs", folder))
    if f"{len(runs)} of {len(runs)} runs" not in dom:
        fail("index.html does not count its runs")
    if requests:
        fail(f"index.html made network requests: {sorted(requests)[:5]}")


def check_the_request_check(tmp):
    """The net-log check sees a page's request: a page that loads an image from the network."""
    page = os.path.join(tmp, "asks.html")
    with open(page, "w") as f:
        f.write('<!DOCTYPE html><html><body><img src="http://127.0.0.1:9/probe.png"></body></html>')
    _, _, requests = browse("file://" + page, tmp, "--dump-dom")
    if "http://127.0.0.1:9/probe.png" not in requests:
        fail(f"the request check misses a page's request (saw {sorted(requests)})")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = os.path.join(tmp, "run")
        r = subprocess.run([BIN, "simulate", "--scenario", os.path.join(SCENARIOS, "obstacle_avoidance_6mps.json"),
                            "--out", run_dir, "--no-plots"], capture_output=True, text=True, timeout=300)
        if r.returncode != 0:
            sys.exit(f"simulate --out: exit {r.returncode}: {r.stderr}")
        for name in ("cycles.json", "viewer.html"):
            if not os.path.exists(os.path.join(run_dir, name)):
                sys.exit(f"simulate --out wrote no {name}")
        cycles = check_cycles(run_dir)
        check_the_request_check(tmp)
        check_viewer(run_dir, cycles, tmp)
        check_index(tmp)
    if failures:
        sys.exit(f"viewer_check: {len(failures)} failure(s)")
    print("viewer_check: cycles.json, viewer.html and index.html hold")


if __name__ == "__main__":
    main()
