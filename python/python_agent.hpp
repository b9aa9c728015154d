// A Python object as an agent the loop runs (agents.hpp): its step(observation) -> command every
// control step, under the GIL, with the observation the Python Agent reads and the command it
// returns (observation_dict.hpp), and the mission once in every observation.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "tentacles/sim/agents.hpp"

namespace tentacles::pyapi {

namespace py = pybind11;

// Python objects added as agents by name while the guard lives: {"name": obj, ...}. Each run
// gets its own copy of obj (copy.deepcopy), so runs never share its state.
class AddedAgents {
 public:
  explicit AddedAgents(const py::dict& agents);
  AddedAgents(const std::string& name, const py::object& agent);
  ~AddedAgents();
  AddedAgents(const AddedAgents&) = delete;
  AddedAgents& operator=(const AddedAgents&) = delete;
  const std::vector<std::string>& names() const { return names_; }

 private:
  void add(const std::string& name, const py::object& agent);
  std::vector<std::string> names_;
};

}  // namespace tentacles::pyapi
