#!/usr/bin/python3
"""The committed results/ describe themselves: every JSON file holds a provenance object with the
git SHA, build type, compiler, CPU, threads, seed and resolved configuration (the benchmark: in
Google Benchmark's context), every CommonRoad solution file carries it in a comment, and every
other file (CSV, PNG, markdown) has a JSON with provenance beside it.
Usage: results_provenance.py RESULTS_DIR"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from result_files import Failures  # noqa: E402

results = sys.argv[1]
fail = Failures()
KEYS = ["git_sha", "build_type", "compiler", "cpu", "threads", "seed", "config"]
described = set()  # folders with a JSON that holds provenance
others = []
for folder, _, files in os.walk(results):
    for name in sorted(files):
        path = os.path.join(folder, name)
        if name.endswith(".json"):
            try:
                j = json.load(open(path))
            except ValueError as e:
                fail(f"{path}: not JSON ({e})")
                continue
            if name == "latest.json" and "context" in j:  # Google Benchmark's own format
                missing = [k for k in ["git_sha", "build_type", "compiler", "cpu_model", "flags"]
                           if k not in j["context"]]
            else:
                prov = j.get("provenance", {}) if isinstance(j, dict) else {}
                missing = [k for k in KEYS if k not in prov]
                if not missing:
                    described.add(folder)
            if missing:
                fail(f"{path}: provenance lacks {', '.join(missing)}")
        elif name.endswith(".xml"):
            if "provenance: {" not in open(path).read(4096):
                fail(f"{path}: no provenance comment")
        else:
            others.append((folder, path))
for folder, path in others:
    if os.path.samefile(folder, results) and os.path.basename(path) == "REPORT.md":
        if "- git: `" not in open(path).read():
            fail(f"{path}: no git SHA")
    elif folder not in described:
        fail(f"{path}: no JSON with provenance beside it")
print(f"results_provenance: {len(described)} folders described,",
      "ok" if fail.count == 0 else f"{fail.count} failure(s)")
sys.exit(1 if fail.count else 0)
