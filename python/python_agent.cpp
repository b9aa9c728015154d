#include "python_agent.hpp"

#include <pybind11/numpy.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <memory>

#include "observation_dict.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/stage_timer.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles::pyapi {

namespace {

// What the agent is told before it drives, as the C++ agents' Mission, and its car and clock.
py::dict mission_dict(const AgentContext& ctx) {
  const Mission& m = ctx.mission;
  py::array_t<double> ref({static_cast<py::ssize_t>(m.reference.points.size()), py::ssize_t{2}});
  auto w = ref.mutable_unchecked<2>();
  for (std::size_t i = 0; i < m.reference.points.size(); ++i) {
    w(static_cast<py::ssize_t>(i), 0) = m.reference.points[i].x();
    w(static_cast<py::ssize_t>(i), 1) = m.reference.points[i].y();
  }
  const VehicleParams& v = ctx.config.vehicle;
  py::dict car;
  car["wheelbase"] = v.wheelbase();
  car["length"] = v.length;
  car["width"] = v.width;
  car["steer_max"] = v.steer_max;
  car["accel_max"] = v.accel_max;
  car["decel_max"] = v.decel_max;
  py::dict d;
  d["reference"] = ref;
  d["closed"] = m.closed;
  d["target_speed"] = m.target_speed;
  d["speed_limit"] = m.speed_limit;
  d["goal_s"] = m.goal_s;
  d["goal_t_start"] = m.goal_t_start;
  d["goal_t_end"] = m.goal_t_end;
  d["vehicle"] = car;
  d["plan_period"] = ctx.config.plan_period;
  d["control_period"] = control_period(ctx.config);
  return d;
}

class PythonAgent : public Driver {
 public:
  PythonAgent(const py::object& agent, const AgentContext& ctx, std::string name)
      : name_(std::move(name)), per_plan_(control_steps_per_plan(ctx.config)) {
    const py::gil_scoped_acquire gil;
    agent_ = py::module_::import("copy").attr("deepcopy")(agent);
    mission_ = mission_dict(ctx);
  }
  ~PythonAgent() override {
    const py::gil_scoped_acquire gil;
    agent_ = py::object();
    mission_ = py::object();
  }

  Command step(const Observation& obs) override {
    record_.planned = plans_next();
    record_.latencies_us.clear();
    const auto t0 = std::chrono::steady_clock::now();
    Command cmd;
    {
      const py::gil_scoped_acquire gil;
      try {
        cmd = command_from(agent_.attr("step")(observation(obs)), "agent " + name_ + " step()");
      } catch (py::error_already_set& e) {
        throw std::runtime_error("agent " + name_ + ": " + e.what());
      }
    }
    if (record_.planned) {
      record_.latencies_us.push_back(microseconds_since(t0));
      record_.candidates = 1;
    }
    ++steps_;
    return cmd;
  }
  bool plans_next() const override { return steps_ % per_plan_ == 0; }
  const AgentRecord& record() const override { return record_; }

 private:
  // The observation as the Python Agent reads it; the grid and the objects on planning steps.
  py::dict observation(const Observation& obs) {
    py::dict d;
    d["t"] = obs.t;
    d["ego"] = ego_dict(obs.ego);
    d["planned"] = record_.planned;
    d["mission"] = mission_;
    if (record_.planned) {
      d["grid"] = Grid(obs.grid->sense(CellBox::all(obs.grid->spec())));
      py::list objects;
      for (const ObservedObject& o : obs.objects) objects.append(object_dict(o));
      d["objects"] = objects;
    }
    return d;
  }

  std::string name_;
  py::object agent_;
  py::object mission_;  // a dict; not a py::dict member, whose default would need the GIL
  int per_plan_;
  std::size_t steps_{0};
  AgentRecord record_;
};

}  // namespace

AddedAgents::AddedAgents(const py::dict& agents) {
  try {
    for (const auto& [name, agent] : agents)
      add(py::str(name).cast<std::string>(), py::reinterpret_borrow<py::object>(agent));
  } catch (...) {
    for (const std::string& n : names_) remove_agent(n);
    throw;
  }
}

AddedAgents::AddedAgents(const std::string& name, const py::object& agent) {
  add(name, agent);
}

void AddedAgents::add(const std::string& name, const py::object& agent) {
  const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!plain) throw InputError("agent '" + name + "': a name of letters, digits, '_' and '-' only");
  if (!py::hasattr(agent, "step"))
    throw InputError("agent " + name + ": " + std::string(py::repr(agent)) +
                     " has no step(observation) method");
  // Shared without the GIL (the registry copies its factories anywhere), released with it.
  const std::shared_ptr<py::object> held(new py::object(agent), [](py::object* o) {
    const py::gil_scoped_acquire gil;
    delete o;
  });
  add_agent({name, "a Python agent", [held, name](const AgentContext& ctx) {
               return std::make_unique<PythonAgent>(*held, ctx, name);
             }});
  names_.push_back(name);
}

AddedAgents::~AddedAgents() {
  for (const std::string& n : names_) remove_agent(n);
}

}  // namespace tentacles::pyapi
