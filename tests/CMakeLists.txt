include(GoogleTest)
add_executable(tentacles_tests
  test_clothoid.cpp
  test_fan.cpp
)
target_link_libraries(tentacles_tests PRIVATE tentacles::core GTest::gtest_main tentacles_warnings)
gtest_discover_tests(tentacles_tests DISCOVERY_TIMEOUT 60)

# The command line's contract: exit codes and JSON output, through the real binary.
add_test(NAME cli_contract COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_contract.py
                                   $<TARGET_FILE:tentacles>)
