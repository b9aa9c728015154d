include(GoogleTest)
add_executable(tentacles_tests
  test_clothoid.cpp
  test_fan.cpp
  test_grid.cpp
  test_classify.cpp
  test_sensors.cpp
  test_engines.cpp
  test_simulation.cpp
  test_studies.cpp
  test_commonroad.cpp
)
# The third-party data beside the checkout (README, Data); TENTACLES_DATA_ROOT overrides it.
if(DEFINED ENV{TENTACLES_DATA_ROOT})
  set(TENTACLES_TEST_DATA_ROOT "$ENV{TENTACLES_DATA_ROOT}")
else()
  get_filename_component(TENTACLES_TEST_DATA_ROOT "${PROJECT_SOURCE_DIR}/../shared/datasets" ABSOLUTE)
endif()
target_compile_definitions(tentacles_tests PRIVATE TENTACLES_TEST_DATA_ROOT="${TENTACLES_TEST_DATA_ROOT}"
                                                  TENTACLES_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tentacles_tests PRIVATE tentacles::core tentacles_studies GTest::gtest_main tentacles_warnings pugixml::pugixml)
gtest_discover_tests(tentacles_tests DISCOVERY_TIMEOUT 60)

# The command line's contract: exit codes and JSON output, through the real binary.
add_test(NAME cli_contract COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_contract.py
                                   $<TARGET_FILE:tentacles>)

# An independent Python implementation of the planner's definitions against `tentacles plan`.
add_test(NAME independent_plan_check COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/independent_plan_check.py
                                             $<TARGET_FILE:tentacles>)
