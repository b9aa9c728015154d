# The `tentacles` command line and the study drivers: thin programs over tentacles::core.
add_executable(tentacles
  main.cpp
  options.cpp
  cmd_fan.cpp
  cmd_plan.cpp
  cmd_simulate.cpp
  cmd_generate.cpp
  cmd_compare.cpp
  cmd_tune.cpp
  study_tune.cpp
  study_compare.cpp
  cmd_study.cpp
  run_output.cpp
  study_fans.cpp
  study_engine.cpp
)
target_link_libraries(tentacles PRIVATE tentacles::core CLI11::CLI11 NLopt::nlopt tentacles_warnings)
target_compile_definitions(tentacles PRIVATE TENTACLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
