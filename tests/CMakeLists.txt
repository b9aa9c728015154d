include(GoogleTest)
add_executable(tentacles_tests
  test_clothoid.cpp
  test_fan.cpp
  test_grid.cpp
  test_classify.cpp
  test_critics.cpp
  test_criteria.cpp
  test_select.cpp
  test_sensors.cpp
  test_ground.cpp
  test_engines.cpp
  test_simulation.cpp
  test_traffic.cpp
  test_peers.cpp
  test_studies.cpp
  test_commonroad.cpp
  test_geometry.cpp
  test_tracking.cpp
  test_scenario_io.cpp
  test_speed_policy.cpp
  test_reference_offset.cpp
  test_agent.cpp
  test_recovery.cpp
  test_simd.cpp
  test_goal.cpp
  test_fallback_brake.cpp
  test_lru_cache.cpp
  test_prediction.cpp
  test_lane_prediction.cpp
  test_statistics.cpp
  test_run_metrics.cpp
  test_commonroad_check.cpp
  test_ground_eval.cpp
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

# Same inputs and seed, byte-identical results (timing aside), across runs and 1 or 2 threads.
add_test(NAME determinism COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/determinism.py
                                  $<TARGET_FILE:tentacles> ${PROJECT_SOURCE_DIR}/datasets/scenarios)
# The Python module against the command line it mirrors (importable from the build tree).
if(TENTACLES_PYTHON)
  add_test(NAME python_api COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_api.py
                                   $<TARGET_FILE:tentacles> ${PROJECT_SOURCE_DIR}/datasets/scenarios
                                   ${TENTACLES_TEST_DATA_ROOT})
  set_tests_properties(python_api PROPERTIES ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:tentacles_python>")
  add_test(NAME python_examples COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_examples.py
                                        ${PROJECT_SOURCE_DIR}/examples/python ${TENTACLES_TEST_DATA_ROOT})
  set_tests_properties(python_examples PROPERTIES ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:tentacles_python>")
endif()
# The committed results/ describe themselves (provenance in or beside every file).
add_test(NAME results_provenance COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/results_provenance.py
                                         ${PROJECT_SOURCE_DIR}/results)
# The run viewer and the comparison index in headless Chromium: the DOM at a cycle against
# cycles.json, a screenshot that is not blank, no network request.
add_test(NAME viewer_browser COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer_check.py
                                     $<TARGET_FILE:tentacles> ${PROJECT_SOURCE_DIR})
# Malformed inputs of every kind: exit 2, one message naming the file, no output, no crash or hang.
add_test(NAME bad_inputs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.py
                                 $<TARGET_FILE:tentacles> ${TENTACLES_TEST_DATA_ROOT}
                                 ${PROJECT_SOURCE_DIR}/datasets/scenarios)

# MPI: 2 ranks on localhost against the single-process runs (builds with MPI only).
find_program(MPIRUN_EXECUTABLE mpirun)
if(TENTACLES_MPI AND MPIRUN_EXECUTABLE)
  add_test(NAME mpi_check COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi_check.py
                                  $<TARGET_FILE:tentacles> ${PROJECT_SOURCE_DIR}/datasets/scenarios)
  set_tests_properties(mpi_check PROPERTIES RUN_SERIAL TRUE)
endif()

# libFuzzer targets (clang builds with TENTACLES_FUZZ, the asan preset): the readers of every
# input format, seeded from datasets/ and the data root, each run by ctest for a short fixed time.
option(TENTACLES_FUZZ "build the libFuzzer targets (clang only)" OFF)
set(TENTACLES_FUZZ_SECONDS 15 CACHE STRING "seconds each fuzz target runs under ctest")
# A fixed seed: the suite's short runs explore the same inputs each time (CI gives one verdict per
# commit); scripts/fuzz runs longer with random seeds to find new inputs.
set(TENTACLES_FUZZ_SEED 1 CACHE STRING "libFuzzer seed of the ctest runs")
if(TENTACLES_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus)
  add_test(NAME fuzz_corpus COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/make_corpus.py
                                    ${corpus} ${PROJECT_SOURCE_DIR} ${TENTACLES_TEST_DATA_ROOT})
  set_tests_properties(fuzz_corpus PROPERTIES FIXTURES_SETUP fuzz_corpus)
  foreach(t scenario_json commonroad track_csv ros_map point_cloud)
    add_executable(fuzz_${t} fuzz/fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE tentacles::core)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz_${t} COMMAND fuzz_${t} -max_total_time=${TENTACLES_FUZZ_SECONDS}
                                    -seed=${TENTACLES_FUZZ_SEED} -timeout=10 -rss_limit_mb=2048 -max_len=1048576
                                    -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz_${t}_ ${corpus}/${t})
    set_tests_properties(fuzz_${t} PROPERTIES FIXTURES_REQUIRED fuzz_corpus)
  endforeach()
endif()
# The README's figures that follow the code (its layout table, the params sections) against it.
add_test(NAME readme_figures COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_figures.py
                                     ${PROJECT_SOURCE_DIR})
# The codebase's shape: functions of a screen, core files of at most 600 lines (and the Python's), a closed loop
# that includes no file format.
add_test(NAME code_shape COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/code_shape.py
                                 ${PROJECT_SOURCE_DIR})
