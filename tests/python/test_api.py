"""The Python module against the command line it mirrors (unittest, system python3).

Usage: PYTHONPATH=build/release/python python3 tests/python/test_api.py TENTACLES_BIN SCENARIOS_DIR DATA_ROOT
"""
import concurrent.futures
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import tentacles

BIN, SCENARIOS, DATA = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
# Fields that are timings or records of how a result was made (scripts/same_results' list).
TIMING = {"provenance", "wall_seconds", "real_time_factor", "planning_latency_us", "stage_seconds", "agent_cycle"}


def cli_json(*args):
    r = subprocess.run([BIN, *args, "--json"], capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise AssertionError(f"{args}: exit {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in TIMING}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def random_grid(seed, n=400, blobs=40):
    """A seeded grid of occupied squares and a few unknown cells, the car's surroundings free."""
    rng = np.random.default_rng(seed)
    g = np.zeros((n, n), np.uint8)
    for _ in range(blobs):
        iy, ix = rng.integers(0, n - 8, 2)
        g[iy:iy + rng.integers(1, 8), ix:ix + rng.integers(1, 8)] = 1
    g[rng.integers(0, n, 200), rng.integers(0, n, 200)] = 2
    c = n // 2
    g[c - 12:c + 12, c - 12:c + 12] = 0
    return g


def save_pgm_map(array, resolution, origin, yaml_path):
    """The grid as map_server writes one, independently of the module: PGM row 0 at the top."""
    ny, nx = array.shape
    pixels = np.where(array == 0, 254, np.where(array == 1, 0, 205)).astype(np.uint8)[::-1]
    pgm = yaml_path.with_suffix(".pgm")
    pgm.write_bytes(f"P5\n{nx} {ny}\n255\n".encode() + pixels.tobytes())
    yaml_path.write_text(f"image: {pgm.name}\nresolution: {resolution}\norigin: [{origin[0]}, {origin[1]}, 0.0]\n"
                         "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")


class FanMatchesTheCommandLine(unittest.TestCase):
    def test_every_value_to_the_last_digit(self):
        for family, speed, steer in [("clothoid", 6.0, 0.1), ("circular", 3.0, 0.0), ("vh2008", 10.0, -0.2)]:
            cli = cli_json("fan", "--speed", str(speed), "--steer", str(steer), "--family", family,
                           "--wheelbase", "2.7")
            fan = tentacles.fan(speed, steer, family, wheelbase=2.7)
            for key in ["length", "collision_distance", "kappa0", "kappa_max", "kappa_limit", "dc"]:
                self.assertEqual(getattr(fan, key), cli[key], f"{family} {key}")
            self.assertEqual(len(fan.tentacles), len(cli["tentacles"]))
            for t, c in zip(fan.tentacles, cli["tentacles"]):
                self.assertEqual((t.index, t.kappa0, t.sharpness, t.length),
                                 (c["index"], c["kappa0"], c["sharpness"], c["length"]))
                self.assertTrue(np.array_equal(t.points(0.25), np.array(c["points"])), f"{family} {t.index}")


class PlanMatchesTheCommandLineOnTheSameMap(unittest.TestCase):
    def test_numpy_grid_and_pgm_map_decide_alike(self):
        with tempfile.TemporaryDirectory() as d:
            for seed, speed, steer, engine in [(1, 6.0, 0.0, "fast"), (2, 3.0, 0.1, "reference"),
                                               (3, 10.0, -0.05, "scalar"), (4, 6.0, 0.02, "fast")]:
                array = random_grid(seed)
                origin = (-50.0, -50.0)
                yaml = pathlib.Path(d) / f"g{seed}.yaml"
                save_pgm_map(array, 0.25, origin, yaml)
                grid = tentacles.Grid.from_numpy(array, 0.25, origin)
                self.assertTrue(np.array_equal(grid.to_numpy(), array))
                self.assertTrue(np.array_equal(tentacles.Grid.from_ros_map(str(yaml)).to_numpy(), array))
                py = tentacles.plan(grid, speed, steer, engine=engine).to_dict(engine)
                cli = cli_json("plan", "--grid", str(yaml), "--speed", str(speed), "--steer", str(steer),
                               "--engine", engine)
                # The command line also counts the input grid's cells: the same grid's.
                self.assertEqual(cli.pop("grid_cells"), {"free": int((array == 0).sum()),
                                                         "occupied": int((array == 1).sum()),
                                                         "unknown": int((array == 2).sum())})
                # And the agent's command, under the paper's constant speed: the target speed, or
                # the fallback brake.
                command = cli.pop("command")
                self.assertEqual(command["speed_reason"], "fallback" if py["fallback"] else "target")
                self.assertEqual(command["speed"], speed)
                self.assertEqual(command["brake"] > 0, py["fallback"])
                self.assertEqual(strip(py), strip(cli), f"seed {seed}")

    def test_decision_arrays_are_the_records(self):
        grid = tentacles.Grid.from_numpy(random_grid(7), 0.25, (-50.0, -50.0))
        d = tentacles.plan(grid, 6.0, reference=np.array([[-10.0, 1.0], [100.0, 1.0]]))
        records = d.to_dict()["tentacles"]
        self.assertEqual(len(d.navigable), 41)
        for i, r in enumerate(records):
            self.assertEqual(bool(d.navigable[i]), r["navigable"])
            self.assertEqual(d.combined[i], r["combined"])
            if r["obstacle_distance"] is None:
                self.assertTrue(np.isnan(d.obstacle_distance[i]))
            else:
                self.assertEqual(d.obstacle_distance[i], r["obstacle_distance"])


class AgentStepsAsTheCommandLinePlans(unittest.TestCase):
    def test_one_step_is_plans_and_objects_move_the_reference(self):
        for seed, speed, steer in [(1, 6.0, 0.0), (2, 3.0, 0.1), (3, 10.0, -0.05)]:
            grid = tentacles.Grid.from_numpy(random_grid(seed), 0.25, (-50.0, -50.0))
            agent = tentacles.Agent({"speed_policy": {"mode": "constant"}}, engine="reference",
                                    target_speed=speed, grid=grid)
            cmd = agent.step({"t": 0.0, "ego": {"v": speed, "steer": steer}, "grid": grid})
            d = tentacles.plan(grid, speed, steer, engine="reference")
            self.assertEqual((cmd["selected"], cmd["fallback"]), (d.selected, d.fallback), f"seed {seed}")
            self.assertTrue(cmd["planned"])
            self.assertEqual(cmd["speed_reason"], "fallback" if d.fallback else "target")
        # A car standing on the reference 15 m ahead moves the reference aside (the offset), so
        # the agent steers away from it; without it the free grid keeps the car straight.
        free = tentacles.Grid.from_numpy(np.zeros((400, 400), np.uint8), 0.25, (-50.0, -50.0))
        ego = {"v": 6.0}
        straight = tentacles.Agent(grid=free).step({"ego": ego, "grid": free})
        blocked = np.zeros((400, 400), np.uint8)
        blocked[200 - 4:200 + 4, 200 + 56:200 + 72] = 1  # the car's cells: x 14-18 m, y -1-1 m
        grid = tentacles.Grid.from_numpy(blocked, 0.25, (-50.0, -50.0))
        car = {"shape": "rectangle", "center": [16.0, 0.0], "length": 4.0, "width": 2.0}
        aside = tentacles.Agent(grid=grid).step({"ego": ego, "grid": grid, "objects": [car]})
        self.assertEqual(straight["steer"], 0.0)
        self.assertNotEqual(aside["selected"], straight["selected"])
        with self.assertRaisesRegex(ValueError, "missing \"v\""):
            tentacles.Agent(grid=free).step({"ego": {}, "grid": free})
        with self.assertRaisesRegex(ValueError, "shape \"blob\""):
            tentacles.Agent(grid=free).step({"ego": ego, "grid": free, "objects": [{"shape": "blob"}]})


class PointCloudMatchesTheCommandLine(unittest.TestCase):
    def test_ground_models_give_the_command_lines_grid(self):
        cloud = str(DATA / "lidar" / "kitti" / "kitti_000008.bin")
        for model in ("local", "flat"):
            grid = tentacles.Grid.from_point_cloud(cloud, "kitti", ground_model=model).to_numpy()
            cli = cli_json("plan", "--pointcloud", cloud, "--format", "kitti", "--speed", "3",
                           "--ground-model", model)
            self.assertEqual(cli["grid_cells"], {"free": int((grid == 0).sum()), "occupied": int((grid == 1).sum()),
                                                 "unknown": int((grid == 2).sum())}, model)
        with self.assertRaisesRegex(ValueError, "ground_model = 'plane'"):
            tentacles.Grid.from_point_cloud(cloud, ground_model="plane")
        with self.assertRaisesRegex(ValueError, "unknown parameter 'ground'"):
            tentacles.Grid.from_point_cloud(cloud, ground="flat")


class GroundEvalMatchesAnIndependentCount(unittest.TestCase):
    """ground-eval's figures on the shared SemanticKITTI frame, recomputed here from the labels with
    numpy (the Patchwork protocol as the dataset's README states it) and the module's per-point classes,
    which `plan --save-labels` writes too."""

    FRAME = DATA / "lidar" / "semantickitti" / "seq00_000000"

    def independent(self, classes, protocol):
        scan = np.fromfile(str(self.FRAME) + ".bin", dtype="<f4").reshape(-1, 4)
        semantic = np.fromfile(str(self.FRAME) + ".label", dtype="<u4") & 0xFFFF
        surface = np.isin(semantic, [40, 44, 48, 49, 60])
        truth = surface | (np.isin(semantic, [72]) | ((semantic == 70) & (scan[:, 2] < -1.3))
                           if protocol == "patchwork" else False)
        judged = ~np.isin(semantic, [0, 1])
        said = classes == 0  # ground
        tp, fp = int((said & truth & judged).sum()), int((said & ~truth & judged).sum())
        fn = int((~said & truth & judged).sum())
        return tp, fp, fn

    def test_every_model_and_protocol(self):
        cloud = str(self.FRAME) + ".bin"
        for model in ("zones", "local", "flat"):
            seg = tentacles.segment_ground(cloud, ground_model=model)
            self.assertEqual(seg["classes"][0], "ground")
            for protocol in ("patchwork", "strict"):
                tp, fp, fn = self.independent(seg["label"], protocol)
                j = cli_json("ground-eval", "--cloud", cloud, "--ground-model", model, "--protocol", protocol,
                             "--repeats", "1")
                t = j["total"]
                self.assertEqual((t["tp"], t["fp"], t["fn"]), (tp, fp, fn), (model, protocol))
                self.assertAlmostEqual(t["f1"], 200.0 * tp / (2 * tp + fp + fn), places=9)
                self.assertAlmostEqual(t["precision"], 100.0 * tp / (tp + fp), places=9)
                self.assertEqual(j["protocol"], protocol)
        # The default model, on this frame, above Patchwork++'s published F1 (96.5).
        seg = tentacles.segment_ground(cloud)
        self.assertEqual(seg["ground_model"], "zones")
        tp, fp, fn = self.independent(seg["label"], "patchwork")
        self.assertGreaterEqual(200.0 * tp / (2 * tp + fp + fn), 96.5)

    def test_save_labels_and_numpy_points_give_the_same_classes(self):
        cloud = str(self.FRAME) + ".bin"
        seg = tentacles.segment_ground(cloud)
        scan = np.fromfile(cloud, dtype="<f4").reshape(-1, 4)
        again = tentacles.segment_ground(scan[:, :3])
        np.testing.assert_array_equal(again["label"], seg["label"])
        np.testing.assert_array_equal(again["height"], seg["height"])
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "labels.csv")
            subprocess.run([BIN, "plan", "--pointcloud", cloud, "--speed", "3", "--save-labels", out],
                           check=True, capture_output=True)
            rows = open(out).read().splitlines()
        self.assertEqual(rows[0], "class,height")
        names = [r.split(",")[0] for r in rows[1:]]
        self.assertEqual(names, [seg["classes"][c] for c in seg["label"]])
        with self.assertRaisesRegex(ValueError, "point 1 coordinate z = nan"):
            tentacles.segment_ground(np.array([[1, 2, 3], [4, 5, np.nan]], np.float32))
        with self.assertRaisesRegex(ValueError, "\\(n, 3\\)"):
            tentacles.segment_ground(np.zeros((4, 2), np.float32))


class SimulateMatchesTheCommandLine(unittest.TestCase):
    def test_shipped_scenario(self):
        for name, family in [("obstacle_avoidance_6mps", "clothoid"), ("crossing_6mps", "circular")]:
            path = str(SCENARIOS / f"{name}.json")
            metrics, trajectory = tentacles.simulate(path, family=family)
            cli = cli_json("simulate", "--scenario", path, "--family", family)
            self.assertEqual(strip(metrics), strip(cli), name)
        # The trajectory is the one `simulate --out` writes (trajectory.csv, 4-5 decimals).
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([BIN, "simulate", "--scenario", path, "--family", family, "--out", d, "--no-plots"],
                           check=True, capture_output=True, timeout=600)
            csv = np.genfromtxt(f"{d}/trajectory.csv", delimiter=",", names=True, dtype=None, encoding=None)
        self.assertEqual(len(trajectory), len(csv))
        for column in ["t", "x", "y", "psi", "v", "steer", "v_cmd"]:
            self.assertTrue(np.allclose(trajectory[column], csv[column], atol=1e-4, rtol=0), column)
        self.assertTrue(np.array_equal(trajectory["selected"], csv["selected"]))
        self.assertTrue(np.array_equal(trajectory["fallback"], csv["fallback"].astype(bool)))
        self.assertTrue(np.array_equal(trajectory["speed_reason"], csv["speed_reason"]))

    def test_a_dict_scenario_and_params_equal_the_files(self):
        path = SCENARIOS / "obstacle_avoidance_6mps.json"
        scenario = json.loads(path.read_text())
        params = {"planner": {"a0": 0.2}}
        with tempfile.TemporaryDirectory() as d:
            pfile = pathlib.Path(d) / "p.json"
            pfile.write_text(json.dumps(params))
            cli = cli_json("simulate", "--scenario", str(path), "--params", str(pfile))
        metrics, _ = tentacles.simulate(scenario, params=params)
        a, b = strip(metrics), strip(cli)
        self.assertEqual(a.pop("scenario_file"), "scenario")  # a dict has no file; the rest is equal
        b.pop("scenario_file")
        self.assertEqual(a, b)


class BadInputRaisesValueError(unittest.TestCase):
    def test_messages_name_the_problem(self):
        cases = [
            (lambda: tentacles.fan(-3.0), "speed = -3"),
            (lambda: tentacles.fan(6.0, wheelbase=-1.0), "fan wheelbase = -1 must be > 0"),
            (lambda: tentacles.fan(6.0, no_such_field=1), "unknown parameter 'no_such_field'"),
            (lambda: tentacles.fan(6.0, family="spiral"), "spiral"),
            (lambda: tentacles.Grid.from_numpy(np.full((10, 10), 3, np.uint8), 0.25, (0.0, 0.0)), "= 3"),
            (lambda: tentacles.Grid.from_numpy(np.zeros(10, np.uint8), 0.25, (0.0, 0.0)), "2-D"),
            (lambda: tentacles.Grid.from_numpy(np.zeros((4, 4), np.uint8), -1.0, (0.0, 0.0)), "resolution"),
            (lambda: tentacles.Grid.from_ros_map("/no/such/map.yaml"), "/no/such/map.yaml"),
            (lambda: tentacles.Grid.from_point_cloud("/no/such.bin"), "/no/such.bin"),
            (lambda: tentacles.simulate("/no/such.json"), "/no/such.json: file not found"),
            (lambda: tentacles.simulate({"duration": -1}), "/duration"),
            (lambda: tentacles.simulate(str(SCENARIOS / "slalom_6mps.json"), params={"planner": {"a9": 1}}), "a9"),
            (lambda: tentacles.Planner(engine="warp"), "warp"),
            (lambda: tentacles.Planner(params={"fan": {"count": 0}}), "count"),
            (lambda: tentacles.plan(tentacles.Grid.from_numpy(np.zeros((40, 40), np.uint8), 0.25, (-5.0, -5.0)),
                                    6.0, reference=np.zeros((3, 3))), "reference"),
            (lambda: tentacles.compare(scenarios="/no/such/dir", out=tempfile.mkdtemp()), "/no/such/dir"),
            (lambda: tentacles.tune(train=str(SCENARIOS / "slalom_6mps.json"), test=str(SCENARIOS / "slalom_6mps.json"),
                                    params="a0", budget=-5), "budget"),
        ]
        for call, fragment in cases:
            with self.assertRaises(ValueError) as e:
                call()
            self.assertIn(fragment, str(e.exception))


class PlannerRunsFromTwoThreads(unittest.TestCase):
    def test_identical_results_in_parallel(self):
        planner = tentacles.Planner(engine="fast", off_bin="nearest")
        grids = [tentacles.Grid.from_numpy(random_grid(s), 0.25, (-50.0, -50.0)) for s in range(6)]
        states = [(g, v, steer) for g in grids for v in (3.0, 6.0, 10.0) for steer in (-0.1, 0.0, 0.13)]

        def run(state):
            d = planner.plan(*state)
            return d.selected, d.fallback, d.combined.tobytes(), d.obstacle_distance.tobytes()

        alone = [run(s) for s in states]
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            for _ in range(3):
                self.assertEqual(list(pool.map(run, states)), alone)


class CompareAndTuneWriteWhatTheCommandLineWrites(unittest.TestCase):
    def test_check_solution_is_the_command_lines(self):
        scen = str(DATA / "commonroad" / "scenarios" / "ZAM_Tutorial-1_2_T-1.xml")
        with tempfile.TemporaryDirectory() as d:
            sol = f"{d}/solution.xml"
            subprocess.run([BIN, "simulate", "--scenario", scen, "--solution", sol], capture_output=True,
                           timeout=600, check=True)
            verdict = tentacles.check_solution(scen, sol)
            r = subprocess.run([BIN, "check-solution", "--scenario", scen, "--solution", sol, "--json"],
                               capture_output=True, timeout=600)
            cli = json.loads(r.stdout)
            self.assertEqual(r.returncode, 0 if cli["valid"] else 1)
            self.assertEqual(verdict["checks"], cli["checks"])
            self.assertEqual(verdict["valid"], cli["valid"])
            with self.assertRaisesRegex(ValueError, "no <ksTrajectory>"):
                pathlib.Path(f"{d}/empty.xml").write_text('<CommonRoadSolution benchmark_id="KS2:SM1:X:2020a"/>')
                tentacles.check_solution(scen, f"{d}/empty.xml")

    def test_compare(self):
        with tempfile.TemporaryDirectory() as d:
            scen = str(SCENARIOS / "obstacle_avoidance_6mps.json")
            self.assertEqual(tentacles.compare(scenarios=scen, families=["clothoid", "circular"],
                                               out=f"{d}/py", jobs=1), 0)
            r = subprocess.run([BIN, "compare", "--scenarios", scen, "--families", "clothoid,circular",
                                "--out", f"{d}/cli", "--jobs", "1"], capture_output=True, timeout=600)
            self.assertEqual(r.returncode, 0)
            py = json.loads(pathlib.Path(f"{d}/py/compare.json").read_text())
            cli = json.loads(pathlib.Path(f"{d}/cli/compare.json").read_text())
            self.assertEqual(json.dumps(strip(py)).replace(f"{d}/py", ""),
                             json.dumps(strip(cli)).replace(f"{d}/cli", ""))


class Forward:
    """A Python agent that hands each observation to the C++ tentacle agent, as Agent.step reads it."""

    def __init__(self):
        self.agent = None

    def step(self, obs):
        if self.agent is None:
            m = obs["mission"]
            self.agent = tentacles.Agent(reference=m["reference"], target_speed=m["target_speed"],
                                         speed_limit=m["speed_limit"],
                                         grid=obs["grid"])
        return self.agent.step(obs)


class PythonAgents(unittest.TestCase):
    SCENARIO = {"name": "box", "duration": 12,
                "road": {"centerline": [[0, 0], [200, 0]], "width_left": 3.5, "width_right": 3.5},
                "obstacles": [{"shape": "rectangle", "center": [40, 0.5], "length": 4, "width": 2},
                              {"shape": "circle", "center": [90, -6], "radius": 0.5, "velocity": [0, 0.8]}],
                "ego": {"speed": 6}, "target_speed": 6}

    def test_the_observation_and_command_are_the_cpp_agents(self):
        # The tentacle agent inside a Python agent drives exactly as the built-in one (tentacles.Agent plans
        # between bin centres exactly, simulate's default is the nearest bin: both exact here).
        m, rows = tentacles.simulate(self.SCENARIO, family="clothoid", off_bin="exact")
        pm, prows = tentacles.simulate(self.SCENARIO, agent=Forward(), off_bin="exact")
        self.assertEqual(pm["agent"], "Forward")
        self.assertEqual(len(rows), len(prows))
        for name in ("x", "y", "psi", "v", "steer"):
            np.testing.assert_array_equal(rows[name], prows[name], err_msg=name)
        self.assertFalse(m["collision"])

    def test_compare_runs_python_agents_beside_the_families(self):
        with tempfile.TemporaryDirectory() as d:
            scen = f"{d}/box.json"
            pathlib.Path(scen).write_text(json.dumps(self.SCENARIO))
            self.assertEqual(tentacles.compare(scenarios=scen, families=["clothoid", "idm_lane"], out=d,
                                               jobs=2, off_bin="exact", agents={"forward": Forward()}), 0)
            runs = json.loads(pathlib.Path(f"{d}/compare.json").read_text())["runs"]
            by = {r["family"]: r for r in runs}
            self.assertEqual(sorted(by), ["clothoid", "forward", "idm_lane"])
            self.assertEqual(by["forward"]["distance"], by["clothoid"]["distance"])
            self.assertFalse(by["idm_lane"]["completed"])  # no avoidance: it waits behind the box

    def test_bad_agents_are_named(self):
        with self.assertRaisesRegex(ValueError, "no step"):
            tentacles.simulate(self.SCENARIO, agent=object())
        with self.assertRaisesRegex(ValueError, "no such agent.*idm_lane"):
            tentacles.simulate(self.SCENARIO, agent="nope")

        class Wrong:
            def step(self, obs):
                return {"steer": 0.0}

        with self.assertRaisesRegex(ValueError, 'step\\(\\): missing "speed"'):
            tentacles.simulate(self.SCENARIO, agent=Wrong())
        with self.assertRaisesRegex(ValueError, "the name is taken"):
            tentacles.compare(scenarios="x.json", agents={"clothoid": Forward()})


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=1)
