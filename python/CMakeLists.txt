# The Python module `tentacles` (pybind11 from Debian), built into build/<preset>/python/:
#   PYTHONPATH=build/release/python python3 -c "import tentacles"
# `cmake --install` puts it in the system Python's site-packages.
pybind11_add_module(tentacles_python module.cpp observation_dict.cpp python_agent.cpp)
set_target_properties(tentacles_python PROPERTIES OUTPUT_NAME tentacles
                                                  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(tentacles_python PRIVATE tentacles_cli)
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE TENTACLES_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
install(TARGETS tentacles_python LIBRARY DESTINATION ${TENTACLES_PYTHON_SITE})
