# The `tentacles` command line and the study drivers: thin programs over tentacles::core.
add_executable(tentacles
  main.cpp
  options.cpp
  cmd_fan.cpp
  cmd_plan.cpp
  cmd_study.cpp
  study_fans.cpp
  study_engine.cpp
)
target_link_libraries(tentacles PRIVATE tentacles::core CLI11::CLI11 tentacles_warnings)
