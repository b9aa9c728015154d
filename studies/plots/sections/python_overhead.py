"""The REPORT's section on the Python call's overhead."""
import os

from sections.common import load


def python_section(results, w):
    path = os.path.join(results, "bench", "python_overhead.json")
    if not os.path.exists(path):
        return
    cases = load(path)["cases"]
    w("## Python call overhead (`tentacles.Planner.plan`)\n")
    w("The same planner and grid timed two ways in one process (`bench/python_overhead.py`, "
      "`results/bench/python_overhead.json`): the C++ cycle alone (`Planner.bench`, timed in C++) and the Python "
      "call around it (perf_counter), alternating in blocks. The overhead is the difference of the medians: "
      "argument conversion, a planner over the shared tables per call, the GIL released and taken back, the "
      "Decision object.\n")
    w("| scene / speed | C++ cycle p50 / p99 [µs] | Python call p50 / p99 [µs] | overhead p50 [µs] |")
    w("|---|---:|---:|---:|")
    for name, c in cases.items():
        w(f"| {name} | {c['cpp_p50_us']:.2f} / {c['cpp_p99_us']:.2f} | {c['python_p50_us']:.2f} / "
          f"{c['python_p99_us']:.2f} | {c['overhead_p50_us']:.2f} |")
    w("")
