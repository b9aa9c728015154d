"""The REPORT's section on the Python call's overhead."""
import os

from sections.common import load


def python_section(results, w):
    path = os.path.join(results, "bench", "python_overhead.json")
    if not os.path.exists(path):
        return
    data = load(path)
    cases = data["cases"]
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
    agent = data.get("agent")
    if agent:
        w("### A Python agent in the closed loop\n")
        w(f"A Python agent that returns a constant command, run by `tentacles.simulate(..., agent=obj)` on "
          f"`{agent['scenario']}` ({agent['control_steps']} control steps, one Python call each). Its planning steps, "
          f"timed in C++ around the call (the observation built with the whole grid and the objects, the call, the "
          f"command read): p50 {agent['planning_step_p50_us']:.1f} µs, p99 {agent['planning_step_p99_us']:.1f} µs. "
          f"A control step of the whole run, wall time: {agent['python_step_us']:.2f} µs against "
          f"{agent['cpp_step_us']:.2f} µs with the C++ agent `idm_lane` on the same scenario, an overhead of "
          f"{agent['overhead_per_step_us']:.2f} µs a step (medians of 5 runs).\n")
