#!/usr/bin/python3
"""A driving agent written in Python, run through `compare` beside the clothoid tentacles on the
same CommonRoad files, with the same metrics, statistics and official verdicts.

Usage: PYTHONPATH=build/release/python python3 examples/python/python_agent.py SCENARIO... OUT_DIR
"""
import sys

import numpy as np

import tentacles


class LaneKeeper:
    """Pure pursuit on the route; brakes to stand 8 m behind anything within 2 m of it ahead."""

    def __init__(self):
        self.gap = np.inf  # [m] to the nearest object on the route ahead

    def step(self, obs):
        ref, ego, car = obs["mission"]["reference"], obs["ego"], obs["mission"]["vehicle"]
        here = np.array([ego["x"], ego["y"]])
        i = int(np.argmin(np.hypot(*(ref - here).T)))
        along = np.r_[0.0, np.cumsum(np.hypot(*np.diff(ref[i:], axis=0).T))]
        if obs["planned"]:  # objects come with the planning steps, every 0.1 s
            self.gap = np.inf
            for o in obs["objects"]:
                k = np.argmin(np.hypot(*(ref[i:] - np.array(o["center"])).T))
                if np.hypot(*(ref[i + k] - o["center"])) < 2.0 and 0.0 < along[k] < 60.0:
                    self.gap = min(self.gap, along[k])
        look = ref[i + min(int(np.searchsorted(along, max(3.0, 0.8 * ego["v"]))), len(along) - 1)]
        alpha = np.arctan2(*(look - here)[::-1]) - ego["psi"]
        steer = np.arctan2(2.0 * car["wheelbase"] * np.sin(alpha), np.hypot(*(look - here)))
        speed = min(obs["mission"]["target_speed"], np.sqrt(4.0 * max(0.0, self.gap - 8.0)))
        return {"steer": float(steer), "speed": float(speed)}


if __name__ == "__main__":
    *scenarios, out = sys.argv[1:]
    tentacles.compare(scenarios=",".join(scenarios), families=["clothoid"], out=out,
                      agents={"lane_keeper": LaneKeeper()})
