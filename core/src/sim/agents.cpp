#include "tentacles/sim/agents.hpp"

#include <algorithm>
#include <mutex>

#include "tentacles/agent/agent.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/peers/frenet.hpp"
#include "tentacles/peers/idm_lane.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles {

namespace {

std::unique_ptr<Driver> tentacles_agent(const AgentContext& c) {
  return std::make_unique<Agent>(c.config, c.mission, c.grid, c.tables);
}

std::unique_ptr<Driver> idm_lane(const AgentContext& c) {
  const SimConfig& s = c.config;
  return std::make_unique<IdmLaneAgent>(s.idm_lane, s.vehicle, s.controller, s.speed,
                                        control_steps_per_plan(s), c.mission);
}

std::unique_ptr<Driver> frenet(const AgentContext& c) {
  const SimConfig& s = c.config;
  return std::make_unique<FrenetAgent>(s.frenet, s.vehicle, s.controller, s.speed,
                                       s.fan.lateral_accel_max, control_steps_per_plan(s),
                                       c.mission);
}

// The built-in agents: one line each.
const std::vector<AgentEntry>& built_in() {
  static const std::vector<AgentEntry> t{
      {"clothoid", "clothoid tentacles (Chebly et al. 2015)", tentacles_agent},
      {"circular", "circular tentacles (von Hundelshausen et al. 2008, the paper's baseline)",
       tentacles_agent},
      {"vh2008", "von Hundelshausen's own speed sets and lengths", tentacles_agent},
      {"idm_lane", "the route's lane centre with IDM on the lead, no avoidance (nuPlan's IDM)",
       idm_lane},
      {"frenet", "Frenet-frame sampling, quintic lateral and quartic longitudinal (Werling 2010)",
       frenet},
  };
  return t;
}

std::mutex& added_mutex() {
  static std::mutex m;
  return m;
}
std::vector<AgentEntry>& added() {
  static std::vector<AgentEntry> v;
  return v;
}

}  // namespace

std::vector<AgentEntry> agent_entries() {
  std::vector<AgentEntry> all = built_in();
  const std::lock_guard<std::mutex> lock(added_mutex());
  all.insert(all.end(), added().begin(), added().end());
  return all;
}

bool is_agent(const std::string& name) {
  const auto all = agent_entries();
  return std::any_of(all.begin(), all.end(), [&](const AgentEntry& e) { return e.name == name; });
}

void add_agent(AgentEntry entry) {
  if (is_agent(entry.name)) throw InputError("agent '" + entry.name + "': the name is taken");
  const std::lock_guard<std::mutex> lock(added_mutex());
  added().push_back(std::move(entry));
}

void remove_agent(const std::string& name) {
  const std::lock_guard<std::mutex> lock(added_mutex());
  auto& v = added();
  v.erase(std::remove_if(v.begin(), v.end(), [&](const AgentEntry& e) { return e.name == name; }),
          v.end());
}

std::string agent_name(const SimConfig& c) {
  return c.agent.empty() ? to_string(c.family) : c.agent;
}

std::unique_ptr<Driver> make_agent(const AgentContext& context) {
  const std::string name = agent_name(context.config);
  for (const AgentEntry& e : agent_entries())
    if (e.name == name) return e.make(context);
  throw InputError("agent '" + name + "': no such agent");
}

void set_agent(SimConfig& c, const std::string& name) {
  if (const auto family = enum_from<Family>(name)) {
    c.family = *family;
    c.agent.clear();
    return;
  }
  if (!is_agent(name)) {
    std::string names;
    for (const AgentEntry& e : agent_entries()) names += (names.empty() ? "" : ", ") + e.name;
    throw InputError("agent '" + name + "': no such agent (the agents: " + names + ")");
  }
  c.agent = name;
}

}  // namespace tentacles
