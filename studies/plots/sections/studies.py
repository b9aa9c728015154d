"""The REPORT's sections that the study's own markdown files hold: the comparison, tracking, prediction,
tuning, MPI and the tables."""
import os

from sections.common import load


def markdown_section(results, w, rel, title, intro, after="", cut=None):
    """A section from one of the study's markdown files, when the study wrote it."""
    path = os.path.join(results, rel)
    if not os.path.exists(path):
        return
    w(f"## {title}\n")
    if intro:
        w(intro + "\n")
    with open(path) as fs:
        text = fs.read()
    w(text.split(cut)[0] if cut else text)
    if after:
        w(after + "\n")


def study_sections(results, w):
    """Each study's markdown, in the REPORT's order, with what the reader needs to read it."""
    def section(*args, **kwargs):
        markdown_section(results, w, *args, **kwargs)

    section("compare/compare.md", "Clothoid versus circular tentacles (closed loop, shipped scenarios)",
            "Fast engine, nearest bin, I&I controller, sensor `map`. Every run: `results/compare/compare.{json,csv}`.\n"
            "The circular fan's classification radius is 2 × vehicle width = 3.6 m (the issue's definition): its zone is\n"
            "7.2 m wide, wider than any gap in these scenarios, so the circular planner mostly stops in fallback; the claims\n"
            "are only compared where both families got past an obstacle or completed.")
    section("tracking/tracking.md", "Tracking with the default gains (K = λ = 2 1/s, ρ previewed 1 s)", "",
            after="Pure pursuit settles inside a circle by about Ld²κ/2 (Ld its look-ahead), as geometry dictates.")
    section("compare_predict_moving/compare.md", "Moving obstacles: the plain grid against `predict_moving`",
            "The same runs with the moving obstacles' predicted positions (every 0.5 s over 3 s) projected into the grid.",
            cut="\n### The paper's claims")
    section("tune/tune.md", "Offline tuning (NLopt)",
            "Train: obstacle_avoidance_6mps, narrow_gate_10mps, slalom_6mps and the random roads of seeds 1 and 2; test:\n"
            "winding_road_6mps, narrow_gate_15mps, crossing_6mps and the random roads of seeds 3 and 4 (written to\n"
            "`results/tune/scenarios/`). Tuning never sees the test set. Every evaluation: `results/tune/log.csv`; the\n"
            "summary: `results/tune/tune.json`.")
    bj = os.path.join(results, "tune_200x10", "wall.json")
    if os.path.exists(bj):
        b = load(bj)
        section("tune_200x10/tune.md", "Tuning speed: 200 evaluations on 10 scenarios",
                f"The issue's target, measured: {b['algorithm']} for {b['evaluations']} evaluations on "
                f"{', '.join(x.removesuffix('.json') for x in b['scenarios'])} (every shipped scenario but the track laps, and\n"
                f"the random roads of seeds 1 and 2), {b['jobs']} runs in parallel. Wall time "
                f"**{b['wall_seconds']:.1f} s** (target ≤ {b['target_seconds']} s; `results/tune_200x10/wall.json`). "
                "The held-out set is\nthe random road of seed 3 only; this run is a timing, the tuning study is the one above.")
    section("mpi/mpi_bench.md", "Scaling out with MPI (`--mpi`)",
            "`scripts/mpi_bench`: the same comparison under `mpirun -np 1` and `-np 2` on this machine (results identical\n"
            "to a single process: `tests/mpi_check.py`).")
    with open(os.path.join(results, "engine", "tables.md")) as fmd:
        w("## Tables and off-bin states\n")
        w(fmd.read())
