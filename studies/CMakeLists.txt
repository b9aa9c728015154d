# The study drivers (a library the tests use too) and the `tentacles` command line over them.
add_library(tentacles_studies STATIC
  study_fans.cpp
  study_engine.cpp
  study_compare.cpp
  external_solutions.cpp
  passability.cpp
  study_tune.cpp
  study_tune_families.cpp
  study_sweep.cpp
  run_output.cpp
  scenario_gen.cpp
  study_tracking.cpp
  run_jobs.cpp
  mpi_runs.cpp
  default_study.cpp
  statistics.cpp
  suites.cpp
  run_viewer.cpp
  ground_eval.cpp
)
# The viewer's pages are files of the repository (studies/viewer/), compiled in as strings so that
# the binary writes them wherever it runs; editing one re-runs this step.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html ${CMAKE_CURRENT_SOURCE_DIR}/viewer/index.html)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html TENTACLES_VIEWER_PAGE)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer/index.html TENTACLES_INDEX_PAGE)
configure_file(viewer/pages.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_pages.hpp @ONLY)
target_include_directories(tentacles_studies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(tentacles_studies PUBLIC tentacles::core NLopt::nlopt PRIVATE tentacles_warnings)
target_compile_definitions(tentacles_studies PRIVATE TENTACLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TENTACLES_MPI)
  target_link_libraries(tentacles_studies PUBLIC MPI::MPI_CXX)
  target_compile_definitions(tentacles_studies PUBLIC TENTACLES_HAVE_MPI)
endif()

# The subcommands, a library the executable and the Python module share.
add_library(tentacles_cli STATIC
  command_line.cpp
  options.cpp
  cmd_fan.cpp
  cmd_plan.cpp
  cmd_check_solution.cpp
  cmd_ground_eval.cpp
  cmd_simulate.cpp
  cmd_generate.cpp
  cmd_compare.cpp
  cmd_tune.cpp
  cmd_sweep.cpp
  cmd_study.cpp
)
target_link_libraries(tentacles_cli PUBLIC tentacles_studies CLI11::CLI11 PRIVATE tentacles_warnings)
target_compile_definitions(tentacles_cli PRIVATE TENTACLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                TENTACLES_VERSION="${PROJECT_VERSION}")

add_executable(tentacles main.cpp)
target_link_libraries(tentacles PRIVATE tentacles_cli tentacles_warnings)
