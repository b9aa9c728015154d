"""The REPORT's figures: the fans, the paper's scenarios, the real frames, the tuning and the sweeps, and
the fan table."""
import os

from sections.common import load


def figures_section(results, w):
    """The fans, the paper's figures' scenarios and the real frames."""
    w("## Figures\n")
    w("Fans like the paper's Fig. 3:\n\n![fans](fans/fans.png)\n")
    for name, title in [("obstacle_avoidance_6mps", "Obstacle avoidance (Fig. 7) and dynamic variables (Fig. 8)"),
                        ("narrow_gate_10mps", "The narrow gate at 10 m/s")]:
        w(f"### {title}\n")
        for fam in ["clothoid", "circular", "vh2008"]:
            d = f"runs/{name}_{fam}"
            if os.path.exists(os.path.join(results, d, "trajectory.png")):
                w(f"{fam}: ![{name} {fam}]({d}/trajectory.png)\n")
        d = f"runs/{name}_clothoid/signals.png"
        if os.path.exists(os.path.join(results, d)):
            w(f"clothoid, dynamic variables: ![signals]({d})\n")
    for name in ["kitti", "nuscenes"]:
        pj = os.path.join(results, "real", f"{name}_plan.json")
        if os.path.exists(pj):
            pl = load(pj)
            nav = sum(t["navigable"] for t in pl["tentacles"])
            w(f"### Real frame: {name} (Fig. 10)\n")
            w(f"`tentacles plan --pointcloud … --format {name} --speed 3`: {nav} of {len(pl['tentacles'])} tentacles navigable, "
              f"tentacle {pl['selected']} chosen{' (fallback)' if pl['fallback'] else ''}. Green free, red occupied, blue unknown "
              f"(counted as occupied); white: the fan, the chosen tentacle and its zone.\n")
            w(f"![{name}](real/{name}_plan.png)\n")


def sweeps_section(results, w):
    """Tuning's convergence, the sweeps and their best points."""
    for d, title in [("tune/convergence.png", "Tuning convergence"), ("sweep_a0_a2/sweep.png", "Sweep a0 × a2 (obstacle avoidance, slalom)"),
                     ("sweep_dc_speed/sweep.png", "Sweep dc scale × speed (narrow gate)")]:
        if os.path.exists(os.path.join(results, d)):
            w(f"### {title}\n\n![{title}]({d})\n")
    for d in ["sweep_a0_a2", "sweep_dc_speed"]:
        sj = os.path.join(results, d, "sweep.json")
        if os.path.exists(sj):
            sw = load(sj)
            w(f"{d}: best mean objective {sw['best']:.4g} at {sw['best_at']} (every point: `results/{d}/sweep.csv`).\n")


def fan_table_section(results, w):
    """The fan quantities the study tabulated."""
    with open(os.path.join(results, "fans", "fan_table.md")) as fmd:
        w("")
        w(fmd.read().replace("# Fan quantities", "## Fan quantities"))
