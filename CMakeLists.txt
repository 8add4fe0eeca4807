cmake_minimum_required(VERSION 3.25)
project(aggfit VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# Tests run optimized but with assertions on: RelWithDebInfo without NDEBUG.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g" CACHE STRING "" FORCE)

# The version every output records (engine/core/version.hpp), with the commit of a checkout:
# written at configure time and refreshed at every build (cmake/version.cmake).
find_package(Git QUIET)
set(AGGFIT_SOURCE_DIR ${PROJECT_SOURCE_DIR})
set(AGGFIT_BINARY_DIR ${PROJECT_BINARY_DIR})
set(AGGFIT_PROJECT_VERSION ${PROJECT_VERSION})
set(AGGFIT_GIT "${GIT_EXECUTABLE}")
include(cmake/version.cmake)
add_custom_target(aggfit_version
  COMMAND ${CMAKE_COMMAND} -DAGGFIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DAGGFIT_BINARY_DIR=${PROJECT_BINARY_DIR} -DAGGFIT_PROJECT_VERSION=${PROJECT_VERSION}
          "-DAGGFIT_GIT=${GIT_EXECUTABLE}" -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/version.cpp
  VERBATIM)

option(AGGFIT_WERROR "Treat warnings as errors" OFF)
option(AGGFIT_BUILD_TESTS "Build the test suite" ON)
option(AGGFIT_BUILD_BENCH "Build the benchmarks" ON)

# The six packages of the design, all from Debian's archive.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
# Front-end libraries (see README, "Dependencies").
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Math (Student's t quantile)
# The MPI backend of calibrations and sweeps (docs/cluster.md): on when MPI is found.
find_package(MPI COMPONENTS CXX QUIET)
option(AGGFIT_WITH_MPI "Build the MPI backend (mpirun -n K aggfit calibrate|sweep)" ${MPI_CXX_FOUND})
if(AGGFIT_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  message(STATUS "aggfit: MPI backend on (${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "aggfit: MPI backend off")
endif()

# The Python module (python/, README "Python"): on when pybind11 and Debian's python3 with
# NumPy are there. Its libraries are linked into a shared object, so everything is compiled
# position-independent; -fno-semantic-interposition keeps the calls within a library as
# direct (and inlinable) as without -fPIC.
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)  # not a pyenv or virtualenv interpreter on PATH
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
option(AGGFIT_BUILD_PYTHON "Build the Python module (import aggfit)" ${pybind11_FOUND})
if(AGGFIT_BUILD_PYTHON)
  find_package(pybind11 2.10 CONFIG REQUIRED)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
  message(STATUS "aggfit: Python module on (${Python_EXECUTABLE})")
else()
  message(STATUS "aggfit: Python module off")
endif()

include(GNUInstallDirs)
add_library(aggfit_warnings INTERFACE)
target_compile_options(aggfit_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                 $<$<BOOL:${AGGFIT_WERROR}>:-Werror>)
# GCC 12 reports a false -Wrestrict inside libstdc++'s std::string at -O3 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(aggfit_warnings INTERFACE -Wno-restrict)
endif()

add_subdirectory(engine)
add_subdirectory(calibrate)
add_subdirectory(app)
if(AGGFIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/install.cmake)
if(AGGFIT_BUILD_TESTS)
  find_package(GTest REQUIRED)  # only for the tests
  enable_testing()
  add_subdirectory(tests)
endif()
if(AGGFIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
