#!/usr/bin/python3
"""Writes results/REPORT.md from the files the default study produced (results/bench/latest.json from
tentacles_bench, results/engine/tables.json, results/fans/fan_table.md and each study's own files).
Each REPORT section is one module of studies/plots/sections/, called here in the REPORT's order.
Usage: report.py RESULTS_DIR"""
import os
import sys

from sections.closed_loop import closed_loop, closed_loop_section
from sections.common import load
from sections.cycle import bound_section, planning_cycle_section, stages_section, targets_section
from sections.figures import fan_table_section, figures_section, sweeps_section
from sections.ground_quality import ground_quality_section
from sections.peers import bench_agents_section, peers_section
from sections.perception import perception_section
from sections.python_overhead import python_section
from sections.real_data import real_data_section
from sections.studies import study_sections
from sections.summary import head_section
from sections.tuned import tuned_section
from sections.throughput import agent_cycle_section, throughput_section
from sections.viewer import viewer_section


def report(results):
    """The REPORT's text."""
    bench = load(os.path.join(results, "bench", "latest.json"))
    tables = load(os.path.join(results, "engine", "tables.json"))
    ctx = bench["context"]
    runs = {b["name"]: b for b in bench["benchmarks"] if b.get("run_type", "iteration") == "iteration"}
    out = []
    w = out.append
    head_section(results, runs, ctx, w)
    planning_cycle_section(runs, w)
    targets_section(runs, tables, w)
    throughput_section(runs, results, float(ctx.get("mhz_per_cpu", 2000)), w)
    agent_cycle_section(runs, w)
    perception_section(runs, results, w)
    ground_quality_section(results, w)
    viewer_section(results, w)
    python_section(results, w)
    bound_section(runs, ctx, w)
    stages_section(runs, w)
    study_sections(results, w)
    figures_section(results, w)
    cl = closed_loop(results)
    closed_loop_section(cl, w)
    peers_section(cl, w)
    bench_agents_section(runs, w)
    tuned_section(results, w)
    real_data_section(results, w)
    sweeps_section(results, w)
    fan_table_section(results, w)
    return "\n".join(out) + "\n"


def main(results):
    text = report(results)
    tmp = os.path.join(results, "REPORT.md.tmp")
    with open(tmp, "w") as fo:
        fo.write(text)
    os.replace(tmp, os.path.join(results, "REPORT.md"))


if __name__ == "__main__":
    main(sys.argv[1])
