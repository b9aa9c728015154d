"""The REPORT's run-viewer section."""
import os


def viewer_section(results, w):
    run = os.path.join("runs", "obstacle_avoidance_6mps_clothoid")
    if not os.path.exists(os.path.join(results, run, "viewer.html")):
        return
    w("## Run viewer\n")
    w(f"`{run}/viewer.html` (with `cycles.json` beside it): the run cycle by cycle, opened from disk with no network;")
    w("`tentacles simulate --out DIR` writes one for every run, `compare --out DIR --runs` one per run linked from")
    w("`DIR/index.html`. Here cycle 90, where no tentacle is navigable (the fallback banner): the grid the planner read")
    w("(red), the fan coloured by combined score (green best, yellow worst, grey not navigable), the chosen tentacle")
    w("(white), and the speed, steering, lateral error and yaw rate with the cycle's cursor.\n")
    if os.path.exists(os.path.join(results, run, "viewer.png")):
        w(f"![run viewer]({run}/viewer.png)\n")
