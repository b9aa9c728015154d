// Helpers shared by the test suites.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "tentacles/base/error.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/perception/grid.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles::testing {

// Runs f and expects an InputError whose message contains `fragment`.
template <typename F>
void expect_input_error(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no InputError, expected one mentioning '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// A fresh folder under the system temporary directory.
inline std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("tentacles_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Marks the cell holding (x, y) in the vehicle frame.
inline void set_cell(OccupancyGrid& g, double x, double y, Cell c) {
  const int ix = static_cast<int>(std::floor((x - g.spec.origin_x) / g.spec.resolution));
  const int iy = static_cast<int>(std::floor((y - g.spec.origin_y) / g.spec.resolution));
  g.at(ix, iy) = c;
}

// The reference engine's decision on `g` at speed v and steering `steer`, with the default fan,
// along the x axis.
inline Decision plan_reference_on(const OccupancyGrid& g, double v, double steer,
                                  Family family = Family::clothoid, const PlannerParams& p = {}) {
  return plan_reference(make_fan(family, FanParams{}, v, steer), pack(g), ReferencePath::x_axis(),
                        p);
}

// A seeded random grid: `blobs` random discs of occupied (or unknown) cells.
inline OccupancyGrid random_grid(const GridSpec& spec, std::uint64_t seed, int blobs) {
  std::mt19937_64 rng(seed);
  OccupancyGrid g(spec, Cell::free);
  std::uniform_real_distribution<double> ux(spec.origin_x,
                                            spec.origin_x + spec.nx * spec.resolution);
  std::uniform_real_distribution<double> uy(spec.origin_y,
                                            spec.origin_y + spec.ny * spec.resolution);
  std::uniform_real_distribution<double> ur(0.1, 2.5);
  for (int b = 0; b < blobs; ++b) {
    const double cx = ux(rng), cy = uy(rng), r = ur(rng);
    const Cell value = (rng() % 4 == 0) ? Cell::unknown : Cell::occupied;
    for (int iy = 0; iy < spec.ny; ++iy) {
      const double dy = spec.centre_y(iy) - cy;
      if (std::abs(dy) > r) continue;
      for (int ix = 0; ix < spec.nx; ++ix) {
        const double dx = spec.centre_x(ix) - cx;
        if (dx * dx + dy * dy <= r * r) g.at(ix, iy) = value;
      }
    }
  }
  return g;
}

// A scenario given as JSON text, run on the fast engine at table speed (the closed-loop
// commands' defaults) after `adjust` sets what the test varies, without snapshots.
template <typename F>
RunResult run_scenario_text(const std::string& text, F&& adjust) {
  SimConfig c;
  c.engine.engine = Engine::fast;
  c.engine.off_bin = OffBin::nearest;
  const Scenario s = parse_scenario(text, "test.json", c, ".");
  adjust(c);
  c.snapshot_every = 0;
  return simulate(s, c);
}

}  // namespace tentacles::testing
