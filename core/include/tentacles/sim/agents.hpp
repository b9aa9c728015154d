// The agents the loop can run, by name: the tentacle families (clothoid, circular, vh2008), the
// peers (peers/), and any added while the process runs (a Python object). Adding a C++ agent
// takes its file and one line in agents.cpp's table (docs/AGENTS.md).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tentacles/agent/driver.hpp"
#include "tentacles/agent/mission.hpp"
#include "tentacles/planner/fan_tables.hpp"

namespace tentacles {

struct SimConfig;

// What an agent is made from, once per run.
struct AgentContext {
  const SimConfig& config;
  const Mission& mission;
  const GridSpec& grid;               // the geometry of every observation's grid
  std::shared_ptr<FanTables> tables;  // the tentacle families' zone tables (may be null)
};
using AgentFactory = std::function<std::unique_ptr<Driver>(const AgentContext&)>;

struct AgentEntry {
  std::string name, description;
  AgentFactory make;
};

// The built-in agents, and those added: their names and what they are.
std::vector<AgentEntry> agent_entries();
bool is_agent(const std::string& name);
// Adds an agent for the rest of the process (a name already taken: InputError), and removes it.
void add_agent(AgentEntry entry);
void remove_agent(const std::string& name);

// The run's agent: SimConfig::agent, else the tentacle agent of SimConfig::family.
std::unique_ptr<Driver> make_agent(const AgentContext& context);
// Sets config's agent by name: a family's name sets the family (and no other agent). An unknown
// name: InputError naming it and every agent.
void set_agent(SimConfig& config, const std::string& name);
// The agent a configuration runs, by name.
std::string agent_name(const SimConfig& config);

}  // namespace tentacles
