# The library: every piece of planner logic lives here; the programs are thin layers over it.
add_library(tentacles_core
  src/clothoid.cpp
  src/fan.cpp
  src/grid.cpp
  src/ros_map.cpp
  src/geometry.cpp
  src/world.cpp
  src/rasterize.cpp
  src/lidar.cpp
  src/point_cloud.cpp
  src/ground.cpp
  src/cloud_grid.cpp
  src/csv.cpp
  src/reference_path.cpp
  src/nearest_batch.cpp
  src/classify.cpp
  src/criteria.cpp
  src/select.cpp
  src/planner.cpp
  src/zone_table.cpp
  src/zone_scan.cpp
  src/fan_tables.cpp
  src/vehicle.cpp
  src/tracking.cpp
  src/goal.cpp
  src/reference_tracker.cpp
  src/sensing.cpp
  src/lane_prediction.cpp
  src/drivable_area.cpp
  src/collision.cpp
  src/run_metrics.cpp
  src/speed_policy.cpp
  src/reference_offset.cpp
  src/observation.cpp
  src/prediction.cpp
  src/agent.cpp
  src/simulation.cpp
  src/run.cpp
  src/field_table.cpp
  src/json_reader.cpp
  src/config_json.cpp
  src/track_csv.cpp
  src/scenario_reader.cpp
  src/scenario_writer.cpp
  src/commonroad_xml.cpp
  src/commonroad_obstacles.cpp
  src/commonroad_reader.cpp
  src/lanelet_route.cpp
  src/commonroad_costs.cpp
  src/commonroad_solution.cpp
  src/io.cpp
  src/json_io.cpp
  src/provenance.cpp
  src/data_root.cpp
)
add_library(tentacles::core ALIAS tentacles_core)
target_include_directories(tentacles_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(tentacles_core PUBLIC cxx_std_20)
target_link_libraries(tentacles_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE tentacles_warnings yaml-cpp PNG::PNG pugixml::pugixml)

string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set_source_files_properties(src/provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "TENTACLES_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";TENTACLES_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";TENTACLES_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";TENTACLES_CXX_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}\"")
set_source_files_properties(src/data_root.cpp PROPERTIES COMPILE_DEFINITIONS
  "TENTACLES_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

# The sensor stages vectorise their square roots and floors, which errno and trapping would keep
# scalar (the values are the same either way; nothing here reads the floating-point flags).
set_source_files_properties(src/ground.cpp src/cloud_grid.cpp src/lidar.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
