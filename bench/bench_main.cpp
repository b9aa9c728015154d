// tentacles_bench: per-stage and per-cycle microbenchmarks (Google Benchmark).
//
// Full cycles are named PlanCycle/<engine>/<scene>/v<speed>/t<threads>[/g400], and the whole
// agent's AgentCycle/fast/<scene>/v<speed>/t1[/g400] beside them. The planning cycle takes the
// bit-packed grid and the vehicle state, and returns the decision and the feedforward steering
// command of the selected tentacle; its percentiles are of the steady cycle, after a short
// untimed warm-up, and its first (cold-cache) call is reported as cold_us. Every benchmark times
// each call itself and reports p50_us, p99_us and max_us (Google Benchmark 1.7 aggregates only
// means).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "tentacles/agent/agent.hpp"
#include "tentacles/base/data_root.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/base/simd.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/perception/ground.hpp"
#include "tentacles/perception/point_cloud.hpp"
#include "tentacles/planner/planner.hpp"
#include "tentacles/sim/agents.hpp"
#include "tentacles/sim/lidar.hpp"
#include "tentacles/sim/rasterize.hpp"
#include "tentacles/sim/simulation.hpp"
#include "tentacles/sim/world.hpp"

namespace {

using namespace tentacles;
using Clock = std::chrono::steady_clock;

// Per-call timings → percentile counters.
class CallTimer {
 public:
  template <typename F>
  void time(F&& f) {
    const auto t0 = Clock::now();
    f();
    samples_.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  std::size_t count() const { return samples_.size(); }
  void report(benchmark::State& state) {
    if (samples_.empty()) return;
    std::sort(samples_.begin(), samples_.end());
    auto pct = [&](double q) {
      const auto i = static_cast<std::size_t>(q * static_cast<double>(samples_.size()));
      return samples_[std::min(samples_.size() - 1, i)];
    };
    state.counters["p50_us"] = pct(0.50);
    state.counters["p99_us"] = pct(0.99);
    state.counters["max_us"] = samples_.back();
  }

 private:
  std::vector<double> samples_;
};

// The scenes of the full-cycle benchmarks, on the 800 × 800 or the 400 × 400 grid.
World paper_road() {
  World w;
  w.has_road = true;
  w.road.centerline = {{-100, 0}, {300, 0}};
  w.road.width_left = {3.5, 3.5};
  w.road.width_right = {3.5, 3.5};
  Obstacle o;
  o.center = {30, 0.3};
  o.radius = 1.0;
  w.obstacles = {o};
  return w;
}

OccupancyGrid make_scene(const std::string& scene, const GridSpec& spec) {
  if (scene == "empty") return OccupancyGrid(spec, Cell::free);
  if (scene == "road") return rasterize(paper_road(), Pose2{}, spec);
  if (scene == "kitti") {
    const PointCloud cloud =
        read_point_cloud(dataset_path("lidar/kitti/kitti_000008.bin"), CloudFormat::kitti);
    return cloud_to_grid(cloud, spec, default_cloud_params(CloudFormat::kitti));
  }
  // clutter: seeded random discs, none within 3 m of the vehicle.
  OccupancyGrid g(spec, Cell::free);
  std::mt19937_64 rng(2015);
  const double half = 0.5 * spec.nx * spec.resolution;
  std::uniform_real_distribution<double> u(-half, half), r(0.2, 1.5);
  for (int b = 0; b < static_cast<int>(spec.cell_count() / 2000); ++b) {
    Obstacle o;
    o.center = {u(rng), u(rng)};
    o.radius = r(rng);
    if (o.center.norm() < 3.0 + o.radius) continue;
    World w;
    w.obstacles = {o};
    const OccupancyGrid one = rasterize(w, Pose2{}, spec);
    for (std::size_t k = 0; k < g.cells.size(); ++k)
      if (one.cells[k] == Cell::occupied) g.cells[k] = Cell::occupied;
  }
  return g;
}

// Tables are built once per grid geometry and family and shared by every benchmark.
std::shared_ptr<FanTables> tables_for(const GridSpec& spec, Family family = Family::clothoid) {
  static std::map<std::pair<int, Family>, std::shared_ptr<FanTables>> cache;
  auto& t = cache[{spec.nx, family}];
  if (!t) {
    t = std::make_shared<FanTables>(family, FanParams{}, PlannerParams{}.sample_step, spec,
                                    BinSpec{});
    t->build_all(2);
  }
  return t;
}

const BitGrid& scene_bits(const std::string& scene, const GridSpec& spec) {
  static std::map<std::pair<std::string, int>, BitGrid> cache;
  auto key = std::make_pair(scene, spec.nx);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, pack(make_scene(scene, spec))).first;
  return it->second;
}

// The runs a table engine cannot skip: every run of each tentacle's first chunk with a blocked
// cell, where the exact first sample must be found (a lower bound on the fast engine's reads).
double first_hit_runs(const TableView& v, const BitGrid& grid) {
  const ZoneTable& t = *v.table;
  double runs = 0;
  for (const TentacleZone& tz : t.tentacles)
    for (std::uint32_t ci = tz.first_chunk; ci < tz.first_chunk + tz.chunk_count; ++ci) {
      const ZoneChunk& ch = t.chunks[ci];
      bool hit = false;
      for (std::uint32_t r = ch.first_run; r < ch.first_run + ch.run_count && !hit; ++r) {
        const ZoneRun& run = t.runs[r];
        const int iy = v.mirrored ? grid.spec.ny - 1 - run.row : run.row;
        const int ix0 = run.word * 64 + run.bit;
        hit = grid.any_blocked(iy, ix0, ix0 + run.len - 1);
      }
      if (hit) {
        runs += ch.run_count;
        break;
      }
    }
  return runs;
}

void plan_cycle(benchmark::State& state, Engine engine, std::string scene, double speed,
                int threads, int n) {
  const GridSpec spec = GridSpec::ego_centred(n, n, 0.25);
  const BitGrid& bits = scene_bits(scene, spec);
  EngineConfig cfg;
  cfg.engine = engine;
  cfg.threads = threads;
  Planner planner(Family::clothoid, FanParams{}, PlannerParams{}, spec, cfg,
                  engine == Engine::reference ? nullptr : tables_for(spec));
  const ReferencePath ref = ReferencePath::x_axis();
  const double wheelbase = FanParams{}.wheelbase;
  CallTimer timer;
  int selected = 0;
  // The first call, cold (the caches hold the last benchmark's tables), is reported apart as
  // cold_us; then up to 100 untimed calls (at most 5 ms), so that p50 and p99 are the steady
  // cycle's, not a short run's warm-up.
  const auto c0 = Clock::now();
  benchmark::DoNotOptimize(planner.plan(bits, speed, 0.0, ref));
  const auto c1 = Clock::now();
  state.counters["cold_us"] = std::chrono::duration<double, std::micro>(c1 - c0).count();
  for (int k = 0; k < 100 && Clock::now() - c1 < std::chrono::milliseconds(5); ++k)
    benchmark::DoNotOptimize(planner.plan(bits, speed, 0.0, ref));
  for (auto _ : state) {
    timer.time([&] {
      const Decision d = planner.plan(bits, speed, 0.0, ref);
      // Feedforward steering of the selected tentacle, one cycle (0.1 s) ahead.
      const double s = std::min(speed * 0.1, planner.fan().tentacles[d.selected].length);
      const double steer = std::atan(wheelbase * planner.fan().tentacles[d.selected].path.kappa(s));
      benchmark::DoNotOptimize(steer);
      selected = d.selected;
    });
  }
  timer.report(state);
  state.counters["selected"] = selected;
  if (engine != Engine::reference) {
    // The bytes the fast engine's union pass reads: its masks and as many grid words.
    const auto tables = tables_for(spec);
    const TableView view = tables->bin(tables->nearest_speed(speed), 0).view;
    state.counters["union_bytes"] = static_cast<double>(view.table->union_masks.size() * 16);
    state.counters["first_hit_runs"] = first_hit_runs(view, bits);
  }
  state.SetItemsProcessed(state.iterations() * FanParams{}.count);
}

// The whole agent cycle on the same scenes and speeds (AgentCycle/fast/<scene>/v<speed>/t1[/g400]):
// the grid handed over (FixedGrid restores the cells the last cycle read), packed, the reference
// window and its offset, the planner, the speed policy (and its search where nothing is
// navigable) and the tracking command; every step plans (control period = plan period). Its
// stages' mean times are reported as <stage>_us.
void agent_cycle(benchmark::State& state, std::string scene, double speed, int n) {
  const GridSpec spec = GridSpec::ego_centred(n, n, 0.25);
  FixedGrid source(make_scene(scene, spec));
  AgentParams p;
  p.engine.engine = Engine::fast;
  p.controller.period = p.plan_period;
  Mission mission;
  mission.reference = ReferencePath::x_axis();
  mission.target_speed = speed;
  Agent agent(p, mission, spec, tables_for(spec));
  Observation obs;
  obs.ego.vx = speed;
  obs.grid = &source;
  const auto c0 = Clock::now();
  benchmark::DoNotOptimize(agent.step(obs));
  state.counters["cold_us"] = std::chrono::duration<double, std::micro>(Clock::now() - c0).count();
  for (int k = 0; k < 100; ++k) benchmark::DoNotOptimize(agent.step(obs));
  StageTimer laps;
  StageSeconds stages;
  agent.time_stages(&laps, &stages);
  CallTimer timer;
  for (auto _ : state) timer.time([&] { benchmark::DoNotOptimize(agent.step(obs)); });
  timer.report(state);
  const double per_call =
      1e6 / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  state.counters["sense_us"] = stages.sense * per_call;
  state.counters["pack_us"] = stages.pack * per_call;
  state.counters["plan_us"] = stages.plan * per_call;
  state.counters["policy_us"] = stages.policy * per_call;
  state.counters["track_us"] = stages.track * per_call;
  state.counters["selected"] = agent.record().decision.selected;
  state.counters["searched"] = agent.record().searched;
  state.SetItemsProcessed(state.iterations() * FanParams{}.count);
}

// Every registered agent's step on the same scenes (AgentCycle/<agent>/<scene>/v<speed>/t1): the
// agent as the loop makes it (agents.hpp), its defaults, every step a plan (control period = plan
// period), the 800² grid; beside p50 and p99, the candidates it checks per µs of the step.
void named_agent_cycle(benchmark::State& state, std::string name, std::string scene, double speed) {
  const GridSpec spec = GridSpec::ego_centred(800, 800, 0.25);
  FixedGrid source(make_scene(scene, spec));
  SimConfig c;
  c.engine.engine = Engine::fast;
  set_agent(c, name);
  c.controller.period = c.plan_period;
  Mission mission;
  mission.reference = ReferencePath::x_axis();
  mission.target_speed = speed;
  const auto driver =
      make_agent({c, mission, spec,
                  agent_name(c) == to_string(c.family) ? tables_for(spec, c.family) : nullptr});
  Observation obs;
  obs.ego.vx = speed;
  obs.grid = &source;
  for (int k = 0; k < 20; ++k) benchmark::DoNotOptimize(driver->step(obs));
  CallTimer timer;
  double candidates = 0.0;
  for (auto _ : state) {
    timer.time([&] { benchmark::DoNotOptimize(driver->step(obs)); });
    candidates += static_cast<double>(driver->record().candidates);
  }
  // frenet's step takes milliseconds: its percentiles from 100 steps at least, whatever the time.
  while (timer.count() < 100) timer.time([&] { benchmark::DoNotOptimize(driver->step(obs)); });
  timer.report(state);
  const double steps =
      static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  state.counters["candidates"] = candidates / steps;
  state.counters["candidates_per_us"] = candidates / steps / state.counters["p50_us"];
}

// Per stage -----------------------------------------------------------------------------------

void fan_exact(benchmark::State& state, double speed) {
  CallTimer timer;
  for (auto _ : state)
    timer.time([&] {
      const Fan fan = make_fan(Family::clothoid, FanParams{}, speed, 0.1);
      benchmark::DoNotOptimize(sample_fan(fan, 0.25));
    });
  timer.report(state);
}

void fan_table(benchmark::State& state, double speed) {
  auto tables = tables_for(GridSpec::paper_simulation());
  CallTimer timer;
  for (auto _ : state)
    timer.time([&] {
      benchmark::DoNotOptimize(
          tables->bin(tables->nearest_speed(speed), tables->nearest_steer(0.1)));
    });
  timer.report(state);
}

void table_build_one(benchmark::State& state, double speed) {
  const Fan fan = make_fan(Family::clothoid, FanParams{}, speed, 0.1);
  CallTimer timer;
  for (auto _ : state)
    timer.time([&] {
      benchmark::DoNotOptimize(build_zone_table(fan, 0.25, GridSpec::paper_simulation()));
    });
  timer.report(state);
}

// Off-bin states: the exact policy builds the state's own zones every call.
void off_bin_exact(benchmark::State& state, double speed) {
  const GridSpec spec = GridSpec::paper_simulation();
  const BitGrid& bits = scene_bits("clutter", spec);
  EngineConfig cfg;
  cfg.engine = Engine::fast;
  Planner planner(Family::clothoid, FanParams{}, PlannerParams{}, spec, cfg, tables_for(spec));
  CallTimer timer;
  int n = 0;
  for (auto _ : state) {
    const double steer = 0.011 + 1e-6 * (n++ % 2);  // never on a bin, never the cached state
    timer.time([&] {
      benchmark::DoNotOptimize(planner.plan(bits, speed, steer, ReferencePath::x_axis()));
    });
  }
  timer.report(state);
}

void table_build_all(benchmark::State& state, int threads) {
  for (auto _ : state) {
    FanTables t(Family::clothoid, FanParams{}, 0.25, GridSpec::paper_simulation(), BinSpec{});
    const double seconds = t.build_all(threads);
    state.counters["build_s"] = seconds;
    state.counters["bytes_MB"] = static_cast<double>(t.bytes()) / 1e6;
    state.counters["tables"] = static_cast<double>(t.built_tables());
    const FanTables::Memory mem = t.memory();
    state.counters["runs_MB"] = static_cast<double>(mem.runs) / 1e6;
    state.counters["chunks_MB"] = static_cast<double>(mem.chunks) / 1e6;
    state.counters["offsets_MB"] = static_cast<double>(mem.offsets) / 1e6;
    state.counters["unions_MB"] = static_cast<double>(mem.unions) / 1e6;
    state.counters["fans_MB"] = static_cast<double>(mem.fans) / 1e6;
  }
}

void grid_pack(benchmark::State& state, int n) {
  const OccupancyGrid g = make_scene("clutter", GridSpec::ego_centred(n, n, 0.25));
  CallTimer timer;
  for (auto _ : state) timer.time([&] { benchmark::DoNotOptimize(pack(g)); });
  timer.report(state);
}

// One scan of the simulated LIDAR as the closed loop takes it: the cells' beams and ranges, fixed
// in the car's frame, computed once (cold_us times the first scan, which computes them).
void lidar_scan(benchmark::State& state) {
  const World w = paper_road();
  const GridSpec spec = GridSpec::paper_simulation();
  const auto c0 = Clock::now();
  const LidarCells cells(spec, LidarParams{}, CellBox::all(spec));
  benchmark::DoNotOptimize(
      simulate_lidar(w, Pose2{}, cells, spec, LidarParams{}, 1, CellBox::all(spec)));
  state.counters["cold_us"] = std::chrono::duration<double, std::micro>(Clock::now() - c0).count();
  CallTimer timer;
  for (auto _ : state)
    timer.time([&] {
      benchmark::DoNotOptimize(
          simulate_lidar(w, Pose2{}, cells, spec, LidarParams{}, 1, CellBox::all(spec)));
    });
  timer.report(state);
}

const PointCloud& frame(const std::string& name) {
  static const PointCloud kitti =
      read_point_cloud(dataset_path("lidar/kitti/kitti_000008.bin"), CloudFormat::kitti);
  static const PointCloud nuscenes = read_point_cloud(
      dataset_path("lidar/nuscenes/n015_lidar_top.pcd.bin"), CloudFormat::nuscenes);
  return name == "kitti" ? kitti : nuscenes;
}
CloudParams frame_params(const std::string& name) {
  return default_cloud_params(name == "kitti" ? CloudFormat::kitti : CloudFormat::nuscenes);
}

// The point cloud to the 800 × 800 grid: the fast builder or the reference ray march, each with
// the ground segmentation; the first call (which computes the cells' bins) is cold_us.
void cloud_grid(benchmark::State& state, std::string name, bool reference) {
  const PointCloud& cloud = frame(name);
  const CloudParams p = frame_params(name);
  const GridSpec spec = GridSpec::paper_simulation();
  auto build = [&] {
    return reference ? cloud_to_grid_reference(cloud, spec, p) : cloud_to_grid(cloud, spec, p);
  };
  const auto c0 = Clock::now();
  const OccupancyGrid g = build();
  state.counters["cold_us"] = std::chrono::duration<double, std::micro>(Clock::now() - c0).count();
  state.counters["occupied"] = static_cast<double>(g.count(Cell::occupied));
  state.counters["free"] = static_cast<double>(g.count(Cell::free));
  CallTimer timer;
  for (auto _ : state) timer.time([&] { benchmark::DoNotOptimize(build()); });
  timer.report(state);
  state.counters["points"] = static_cast<double>(cloud.x.size());
}

void ground_segmentation(benchmark::State& state, std::string name) {
  const PointCloud& cloud = frame(name);
  const CloudParams p = frame_params(name);
  CallTimer timer;
  for (auto _ : state) timer.time([&] { benchmark::DoNotOptimize(segment_ground(cloud, p)); });
  timer.report(state);
  state.counters["points"] = static_cast<double>(cloud.x.size());
}

// Sensor to command: the raw KITTI cloud in memory to the grid, packed, planned by the fast
// engine on one thread at 10 m/s, and the selected tentacle's feedforward steering.
void sensor_cycle(benchmark::State& state, std::string name) {
  const PointCloud& cloud = frame(name);
  const CloudParams p = frame_params(name);
  const GridSpec spec = GridSpec::paper_simulation();
  EngineConfig cfg;
  cfg.engine = Engine::fast;
  cfg.threads = 1;
  Planner planner(Family::clothoid, FanParams{}, PlannerParams{}, spec, cfg, tables_for(spec));
  const ReferencePath ref = ReferencePath::x_axis();
  const double speed = 10.0, wheelbase = FanParams{}.wheelbase;
  auto cycle = [&] {
    const Decision d = planner.plan(pack(cloud_to_grid(cloud, spec, p)), speed, 0.0, ref);
    const Tentacle& t = planner.fan().tentacles[d.selected];
    return std::atan(wheelbase * t.path.kappa(std::min(speed * 0.1, t.length)));
  };
  for (int k = 0; k < 3; ++k) benchmark::DoNotOptimize(cycle());  // warm: cells and tables
  CallTimer timer;
  for (auto _ : state) timer.time([&] { benchmark::DoNotOptimize(cycle()); });
  timer.report(state);
}

void classification(benchmark::State& state, Engine engine, std::string scene, double speed) {
  const GridSpec spec = GridSpec::paper_simulation();
  const BitGrid& bits = scene_bits(scene, spec);
  auto tables = tables_for(spec);
  const FanTables::Bin bin = tables->bin(tables->nearest_speed(speed), 0);
  const std::vector<SampledPath> samples = sample_fan(*bin.fan, 0.25);
  CallTimer timer;
  for (auto _ : state)
    timer.time([&] {
      if (engine == Engine::reference)
        benchmark::DoNotOptimize(
            classify_reference(samples, bin.fan->dc, bin.fan->collision_distance, bits));
      else if (engine == Engine::scalar)
        benchmark::DoNotOptimize(classify_table_scalar(bin.view, *bin.fan, bits));
      else
        benchmark::DoNotOptimize(classify_table_fast(bin.view, *bin.fan, bits, 1));
    });
  timer.report(state);
}

void scoring_and_selection(benchmark::State& state, bool select_only) {
  const GridSpec spec = GridSpec::paper_simulation();
  auto tables = tables_for(spec);
  const FanTables::Bin bin = tables->bin(tables->nearest_speed(10.0), 0);
  const auto classes = classify_table_fast(bin.view, *bin.fan, scene_bits("clutter", spec), 1);
  const ReferencePath ref = ReferencePath::x_axis();
  const PlannerParams params{};
  // The planner's own clearance lookup, made once as the planner makes it.
  const ClearanceTable clearance(params.clearance_half_distance, params.sample_step,
                                 tentacle_length(FanParams{}, FanParams{}.speed_max));
  const auto records = score(*bin.fan, classes, *bin.poses, ref, params, &clearance);
  CallTimer timer;
  for (auto _ : state)
    timer.time([&] {
      if (select_only)
        benchmark::DoNotOptimize(select(records, 10.0, params));
      else
        benchmark::DoNotOptimize(score(*bin.fan, classes, *bin.poses, ref, params, &clearance));
    });
  timer.report(state);
}

// The closed loop on a shipped scenario, its zone tables warm (built by the first run, as a batch
// shares them); the real-time factor is the simulated time over the wall time.
void simulate_run(benchmark::State& state, std::string name, std::string sensor) {
  SimConfig config;  // the command line's defaults: the fast engine, nearest bins
  config.engine.engine = Engine::fast;
  config.engine.off_bin = OffBin::nearest;
  const Scenario sc = load_scenario(
      std::string(TENTACLES_SOURCE_DIR) + "/datasets/scenarios/" + name + ".json", config);
  config.sensor.mode = parse_enum<SensorMode>(sensor, "sensor");
  validate(config);
  const std::shared_ptr<FanTables> tables = make_tables(config);
  (void)simulate(sc, config, tables);  // warm-up: builds the bins the run reads
  CallTimer timer;
  RunMetrics m;
  for (auto _ : state)
    timer.time([&] {
      m = simulate(sc, config, tables).metrics;
      benchmark::DoNotOptimize(m.distance);
    });
  timer.report(state);
  state.counters["simulated_s"] = m.time;
  state.counters["plan_cycles"] = m.plan_cycles;
  state.counters["real_time_factor"] = m.time / (state.counters["p50_us"] * 1e-6);
  // The last run's time per stage, in µs per planning cycle.
  const RunMetrics::Stages& st = m.stages;
  const std::pair<const char*, double> stages[] = {
      {"sense", st.sense}, {"predict", st.predict}, {"pack", st.pack},
      {"plan", st.plan},   {"policy", st.policy},   {"track", st.track},
      {"check", st.check}, {"measure", st.measure}, {"step", st.step}};
  for (const auto& [stage, seconds] : stages)
    state.counters[std::string("stage_us/") + stage] = seconds * 1e6 / m.plan_cycles;
}

template <typename F, typename... Args>
void add(const std::string& name, F f, Args... args) {
  benchmark::RegisterBenchmark(name.c_str(), f, args...)->Unit(benchmark::kMicrosecond);
}

const bool registered = [] {
  const BuildInfo b = build_info();
  benchmark::AddCustomContext("git_sha", b.git_sha);
  benchmark::AddCustomContext("build_type", b.build_type);
  benchmark::AddCustomContext("compiler", b.compiler);
  benchmark::AddCustomContext("flags", b.flags);
  benchmark::AddCustomContext("cpu_model", b.cpu);
  benchmark::AddCustomContext("simd_level", to_string(simd_level()));

  for (const double v : {3.0, 15.0}) {
    const std::string sv = std::to_string(static_cast<int>(v));
    add("Stage/FanExact/v" + sv, fan_exact, v);
    add("Stage/FanTable/v" + sv, fan_table, v);
    add("Stage/TableBuildOne/v" + sv, table_build_one, v);
  }
  benchmark::RegisterBenchmark("Stage/TableBuildAll/t2", table_build_all, 2)
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  add("Stage/OffBinExact/v6", off_bin_exact, 6.25);
  add("Stage/OffBinExact/v15", off_bin_exact, 14.75);
  add("Stage/GridPack/g800", grid_pack, 800);
  add("Stage/GridPack/g400", grid_pack, 400);
  add("Stage/LidarScan/g800", lidar_scan);
  for (const char* frame : {"kitti", "nuscenes"}) {
    add("Stage/PointCloudToGrid/" + std::string(frame), cloud_grid, std::string(frame), false);
    add("Stage/PointCloudToGrid/reference/" + std::string(frame), cloud_grid, std::string(frame),
        true);
    add("Stage/GroundSegmentation/" + std::string(frame), ground_segmentation, std::string(frame));
  }
  add("SensorCycle/kitti", sensor_cycle, std::string("kitti"));
  for (const Engine e : {Engine::reference, Engine::scalar, Engine::fast})
    for (const char* scene : {"empty", "clutter"})
      add("Stage/Classify/" + to_string(e) + "/" + scene + "/v10", classification, e,
          std::string(scene), 10.0);
  add("Stage/Score/v10", scoring_and_selection, false);
  for (const char* name : {"obstacle_avoidance_6mps", "winding_road_6mps"})
    for (const char* sensor : {"map", "lidar"})
      benchmark::RegisterBenchmark(("Simulate/" + std::string(name) + "/" + sensor).c_str(),
                                   simulate_run, std::string(name), std::string(sensor))
          ->Unit(benchmark::kMillisecond)
          ->MinTime(1.0);
  add("Stage/Select/v10", scoring_and_selection, true);

  for (const int n : {800, 400})
    for (const Engine e : {Engine::reference, Engine::scalar, Engine::fast})
      for (const char* scene : {"empty", "clutter", "road", "kitti"})
        for (const double v : {3.0, 6.0, 10.0, 15.0})
          for (const int threads : {1, 2}) {
            if (threads == 2 && e != Engine::fast)
              continue;  // reference and scalar are 1-thread engines
            std::string name = "PlanCycle/" + to_string(e) + "/" + scene + "/v" +
                               std::to_string(static_cast<int>(v)) + "/t" +
                               std::to_string(threads) + (n == 400 ? "/g400" : "");
            add(name, plan_cycle, e, std::string(scene), v, threads, n);
          }
  for (const int n : {800, 400})
    for (const char* scene : {"empty", "clutter", "road", "kitti"})
      for (const double v : {3.0, 6.0, 10.0, 15.0})
        add("AgentCycle/fast/" + std::string(scene) + "/v" + std::to_string(static_cast<int>(v)) +
                "/t1" + (n == 400 ? "/g400" : ""),
            agent_cycle, std::string(scene), v, n);
  for (const char* name : {"clothoid", "circular", "vh2008", "idm_lane", "frenet"})
    for (const char* scene : {"empty", "clutter", "road", "kitti"})
      for (const double v : {3.0, 6.0, 10.0, 15.0})
        add("AgentCycle/" + std::string(name) + "/" + scene + "/v" +
                std::to_string(static_cast<int>(v)) + "/t1",
            named_agent_cycle, std::string(name), std::string(scene), v);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
