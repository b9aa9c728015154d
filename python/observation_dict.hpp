// The observation and the command as Python sees them: dicts, numpy arrays and Grid. The Python
// Agent reads an observation of this form and returns a command of it; a Python agent run by the
// loop (python_agent.hpp) is given the same and returns the same.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>

#include "tentacles/agent/driver.hpp"
#include "tentacles/agent/observation.hpp"
#include "tentacles/planner/planner.hpp"

namespace tentacles::pyapi {

namespace py = pybind11;

// A grid as the planner reads it: the cells and their packed bits.
struct Grid {
  OccupancyGrid cells;
  BitGrid bits;
  explicit Grid(OccupancyGrid g) : cells(std::move(g)), bits(pack(cells)) {}
};

// d[key] as a finite number; without the key, `fallback`, or an error when the key is required.
double number(const py::dict& d, const char* key, const std::string& where,
              std::optional<double> fallback = std::nullopt);
Vec2 pair_of(const py::handle& h, const std::string& where);

// {"shape": "circle" | "rectangle" | "polygon", "center", "radius" | "length", "width",
// "heading" | "points", "velocity", "moving"}: an object as the car's sensing reports it.
ObservedObject object_from(const py::dict& d, const std::string& where);
py::dict object_dict(const ObservedObject& o);

// {"x", "y", "psi", "v", "steer", "yaw_rate", "vy", "accel", "lateral_accel"}: the car's state
// (v its longitudinal speed, vy its lateral speed at the CoG); all but v default to 0.
VehicleState ego_from(const py::dict& d, const std::string& where);
py::dict ego_dict(const VehicleState& s);

// The tentacle agent's command and record: {steer, steer_reason, speed, speed_target,
// speed_reason, brake, planned, selected, fallback, searched}.
py::dict command_dict(const Command& c, const AgentRecord& r);
// A Python agent's command: {"steer": rad, "speed": m/s} and optionally "speed_target" (what
// the vehicle's speed loop tracks, else speed) and "brake" [m/s²].
Command command_from(const py::handle& out, const std::string& where);

}  // namespace tentacles::pyapi
