add_executable(tentacles_bench bench_main.cpp)
target_link_libraries(tentacles_bench PRIVATE tentacles::core benchmark::benchmark tentacles_warnings)
target_compile_definitions(tentacles_bench PRIVATE TENTACLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
