"""Shared by the Python test drivers: the fields that measure the machine rather than the result,
and a failure counter."""

# Wall time, latency, and the thread and rank counts the provenance records.
TIMING = {"wall_seconds", "real_time_factor", "planning_latency_us", "latency_p50_us", "latency_p99_us",
          "latency_max_us", "threads", "mpi_ranks", "seconds", "eval_seconds", "projected_seconds", "date",
          "timing", "stage_seconds", "agent_cycle"}


def strip(x):
    """A parsed JSON value without its timing fields."""
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in TIMING}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x


class Failures:
    def __init__(self):
        self.count = 0

    def __call__(self, what):
        self.count += 1
        print("FAIL:", what)
