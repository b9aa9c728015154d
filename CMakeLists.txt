cmake_minimum_required(VERSION 3.25)
project(tentacles VERSION 0.1.0 LANGUAGES CXX)

# Every dependency is a Debian package found through its CMake config (scripts/packages.txt).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(benchmark REQUIRED)
find_package(GTest REQUIRED)
find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(pugixml REQUIRED)
# MPI is optional: distributed compare/tune/sweep (--mpi) when Open MPI is installed.
find_package(MPI COMPONENTS CXX QUIET)
option(TENTACLES_MPI "build the --mpi distributed runs" ${MPI_CXX_FOUND})
if(TENTACLES_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "TENTACLES_MPI is ON but no MPI was found (install libopenmpi-dev)")
endif()
message(STATUS "tentacles: MPI ${TENTACLES_MPI}")

# The Python module is optional: built when pybind11 and the Python headers are installed (the
# rest of the project builds without them). Its shared object links the static libraries, so
# they are position-independent; -fno-semantic-interposition keeps their calls inlinable.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # the system Python the project's scripts use
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(tentacles_python_default ON)
else()
  set(tentacles_python_default OFF)
endif()
option(TENTACLES_PYTHON "build the Python module (python/)" ${tentacles_python_default})
if(TENTACLES_PYTHON AND NOT (Python3_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "TENTACLES_PYTHON is ON but pybind11 or the Python headers were not found "
                      "(install pybind11-dev python3-dev)")
endif()
message(STATUS "tentacles: Python module ${TENTACLES_PYTHON}")
if(TENTACLES_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

# ISO C++ (no GNU extensions) and no FMA contraction: the engines must agree to the last bit.
set(CMAKE_CXX_EXTENSIONS OFF)
add_compile_options(-ffp-contract=off)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings for the project's own targets only, linked PRIVATE.
add_library(tentacles_warnings INTERFACE)
target_compile_options(tentacles_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                    -Wno-sign-conversion)

enable_testing()
add_subdirectory(core)
add_subdirectory(studies)
add_subdirectory(bench)
if(TENTACLES_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(tests)
