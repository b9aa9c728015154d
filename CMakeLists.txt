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
add_subdirectory(tests)
