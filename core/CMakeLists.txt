# The library: every piece of planner logic lives here; the programs are thin layers over it.
add_library(tentacles_core
  src/geometry/clothoid.cpp
  src/planner/fan.cpp
  src/perception/grid.cpp
  src/perception/ros_map.cpp
  src/geometry/geometry.cpp
  src/sim/world.cpp
  src/sim/rasterize.cpp
  src/sim/lidar.cpp
  src/perception/point_cloud.cpp
  src/perception/ground.cpp
  src/perception/ground_zones.cpp
  src/perception/cloud_grid.cpp
  src/base/csv.cpp
  src/geometry/reference_path.cpp
  src/geometry/nearest_batch.cpp
  src/planner/classify.cpp
  src/planner/criteria.cpp
  src/planner/select.cpp
  src/planner/planner.cpp
  src/planner/zone_table.cpp
  src/planner/zone_scan.cpp
  src/planner/fan_tables.cpp
  src/agent/vehicle.cpp
  src/agent/tracking.cpp
  src/sim/goal.cpp
  src/agent/reference_tracker.cpp
  src/sim/sensing.cpp
  src/agent/lane_prediction.cpp
  src/sim/drivable_area.cpp
  src/sim/collision.cpp
  src/sim/run_metrics.cpp
  src/agent/speed_policy.cpp
  src/agent/reference_offset.cpp
  src/agent/observation.cpp
  src/agent/prediction.cpp
  src/agent/recovery.cpp
  src/agent/agent.cpp
  src/agent/idm.cpp
  src/sim/traffic.cpp
  src/sim/simulation.cpp
  src/sim/agents.cpp
  src/peers/peer_agent.cpp
  src/peers/route.cpp
  src/peers/idm_lane.cpp
  src/peers/polynomial.cpp
  src/peers/frenet.cpp
  src/formats/run.cpp
  src/base/field_table.cpp
  src/base/json_reader.cpp
  src/formats/config_json.cpp
  src/formats/track_csv.cpp
  src/formats/scenario_reader.cpp
  src/formats/scenario_writer.cpp
  src/formats/commonroad_xml.cpp
  src/formats/commonroad_obstacles.cpp
  src/formats/commonroad_reader.cpp
  src/formats/lanelet_route.cpp
  src/perception/lanelet.cpp
  src/formats/commonroad_costs.cpp
  src/formats/commonroad_solution.cpp
  src/formats/commonroad_vehicle.cpp
  src/formats/commonroad_check.cpp
  src/formats/ks_feasibility.cpp
  src/base/io.cpp
  src/formats/json_io.cpp
  src/base/provenance.cpp
  src/base/simd.cpp
  src/base/data_root.cpp
)
add_library(tentacles::core ALIAS tentacles_core)
target_include_directories(tentacles_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(tentacles_core PUBLIC cxx_std_20)
target_link_libraries(tentacles_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE tentacles_warnings yaml-cpp PNG::PNG pugixml::pugixml NLopt::nlopt)

string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set_source_files_properties(src/base/provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "TENTACLES_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";TENTACLES_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";TENTACLES_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";TENTACLES_CXX_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}\"")
set_source_files_properties(src/base/data_root.cpp PROPERTIES COMPILE_DEFINITIONS
  "TENTACLES_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

# The sensor stages vectorise their square roots and floors, which errno and trapping would keep
# scalar (the values are the same either way; nothing here reads the floating-point flags).
set_source_files_properties(src/perception/ground.cpp src/perception/ground_zones.cpp src/perception/cloud_grid.cpp src/sim/lidar.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
