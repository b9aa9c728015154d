add_executable(tentacles_bench bench_main.cpp)
target_link_libraries(tentacles_bench PRIVATE tentacles::core benchmark::benchmark tentacles_warnings)
