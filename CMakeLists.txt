cmake_minimum_required(VERSION 3.25)
project(hhv VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: DP speed is a feature, and benchmarks must not run on debug builds by accident.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HHV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HHV_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HHV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HHV_PYTHON "Build the Python package (python/) when Python and pybind11 are found" ON)
# Tuned for the build machine's CPU (binaries not portable): ~15 % faster DP on one thread here.
# No FMA contraction, so results stay bitwise those of a default build; no AVX-512, whose GCC 12
# intrinsics headers raise hundreds of false -Wmaybe-uninitialized warnings.
option(HHV_NATIVE "Tune for this machine (-march=native -mno-avx512f -ffp-contract=off)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(HHV_NATIVE)
  add_compile_options(-march=native -mno-avx512f -ffp-contract=off)
endif()
if(HHV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/hhv_python.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
# CVODE (time-domain simulation, the Riccati ODE) and SLICOT (the algebraic Riccati equation), for
# controllers/control and controllers/transient: found here so both see the imported targets.
find_package(SUNDIALS REQUIRED)
find_package(SLICOT REQUIRED)
include(cmake/hhv_module.cmake)

add_subdirectory(core)
add_subdirectory(core/plant)
add_subdirectory(dp)
add_subdirectory(controllers/control)
add_subdirectory(controllers)
add_subdirectory(controllers/transient)
add_subdirectory(vibration)
add_subdirectory(design)
add_subdirectory(experiments)
if(HHV_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/hhv_package.cmake)

if(HHV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HHV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
