#include "tentacles/formats/commonroad_solution.hpp"

#include <cmath>
#include <cstdio>
#include <pugixml.hpp>
#include <set>
#include <sstream>

#include "tentacles/base/error.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_check.hpp"
#include "tentacles/formats/commonroad_vehicle.hpp"

namespace tentacles {

void check_cost_function(const std::string& cost) {
  static const std::set<std::string> costs{"JB1", "SA1", "SM1", "SM2", "SM3", "WX1"};
  if (!costs.count(cost))
    throw InputError("--cost = \"" + printable(cost) +
                     "\" is not a CommonRoad cost function "
                     "(JB1, SA1, SM1, SM2, SM3, WX1)");
}

std::string commonroad_solution_xml(const Scenario& s, const std::vector<TrajectoryRow>& rows,
                                    const VehicleParams& vp, const std::string& cost,
                                    const std::string& note) {
  const CommonRoadInfo& info = *s.commonroad;
  check_cost_function(cost);
  const std::string vehicle = commonroad_vehicle_id(vp);
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  if (!note.empty()) {
    std::string text = " " + note + " ";
    // "--" may not appear inside an XML comment.
    for (std::size_t i = text.find("--"); i != std::string::npos; i = text.find("--", i))
      text.replace(i, 2, "- -");
    doc.append_child(pugi::node_comment).set_value(text.c_str());
  }
  pugi::xml_node root = doc.append_child("CommonRoadSolution");
  root.append_attribute("benchmark_id") =
      (vehicle + ":" + cost + ":" + info.benchmark_id + ":2020a").c_str();
  pugi::xml_node traj = root.append_child("ksTrajectory");
  traj.append_attribute("planningProblem") = std::to_string(info.planning_problem_id).c_str();
  char buf[64];
  auto add = [&](pugi::xml_node n, const char* name, double v) {
    std::snprintf(buf, sizeof buf, "%.6f", v);
    n.append_child(name).text() = buf;
  };
  // The states as the checker reads them: the position b ahead of the rear axle, where the KS
  // model (the loop's vehicle, model = ks) keeps the car's, and its steering angle and speed.
  for (const KsSolutionState& st : solution_states(rows, info.dt)) {
    pugi::xml_node ks = traj.append_child("ksState");
    add(ks, "x", st.x);
    add(ks, "y", st.y);
    add(ks, "steeringAngle", st.steer);
    add(ks, "velocity", st.v);
    add(ks, "orientation", st.psi);
    ks.append_child("time").text() = st.time_step;
  }
  std::ostringstream os;
  doc.save(os, "  ");
  return os.str();
}

}  // namespace tentacles
