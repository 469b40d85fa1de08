# The fuzz harnesses of fuzz/*_fuzzer.cpp, built with clang's libFuzzer under ASan + UBSan: a project
# of its own (`make fuzz`: cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++), which compiles
# only the parsers' sources (all of core/, the driveline and quarter-car readers of vibration/, the
# study and checkpoint readers of design/ with the shift schedules, the plant and the NLopt algorithm
# names the study's reader needs) with coverage instrumentation, not the whole project.
cmake_minimum_required(VERSION 3.25)
project(hhv_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

get_filename_component(HHV_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(${sanitizers} -fsanitize=fuzzer-no-link -Wno-unknown-pragmas)
add_link_options(${sanitizers})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)

# core/, as the main project builds it (core/CMakeLists.txt), instrumented.
file(GLOB core_sources ${HHV_ROOT}/core/*.cpp)
set(git_commit_cpp ${PROJECT_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(hhv_fuzz_git_commit BYPRODUCTS ${git_commit_cpp}
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${HHV_ROOT} -DOUTPUT=${git_commit_cpp}
                          -P ${HHV_ROOT}/cmake/write_git_commit.cmake VERBATIM)
add_library(hhv_fuzz_core STATIC ${core_sources} ${git_commit_cpp})
add_dependencies(hhv_fuzz_core hhv_fuzz_git_commit)
target_include_directories(hhv_fuzz_core PUBLIC ${HHV_ROOT})
target_link_libraries(hhv_fuzz_core PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus hdf5::hdf5)
set_property(SOURCE ${HHV_ROOT}/core/version.cpp APPEND PROPERTY COMPILE_DEFINITIONS HHV_VERSION="fuzz")
set_property(SOURCE ${HHV_ROOT}/core/data_path.cpp APPEND PROPERTY COMPILE_DEFINITIONS HHV_SOURCE_DIR="${HHV_ROOT}")

# hhv_fuzz(NAME [SOURCES more.cpp ...]): fuzz/NAME_fuzzer.cpp and the sources it needs beyond core.
function(hhv_fuzz name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp ${ARG_SOURCES})
  target_link_libraries(${name}_fuzzer PRIVATE hhv_fuzz_core)
  target_compile_definitions(${name}_fuzzer PRIVATE HHV_SOURCE_DIR="${HHV_ROOT}")
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
endfunction()

hhv_fuzz(cycle_csv)
hhv_fuzz(map_csv)
hhv_fuzz(vehicle_toml)
hhv_fuzz(set_override)
file(GLOB plant_sources ${HHV_ROOT}/core/plant/*.cpp)  # the shift schedules' force envelopes
# the study's reader names the NLopt algorithms it accepts (design/nlopt_minimize)
find_package(NLopt REQUIRED)
hhv_fuzz(study_toml SOURCES ${HHV_ROOT}/design/study.cpp ${HHV_ROOT}/design/nlopt_minimize.cpp
         ${HHV_ROOT}/controllers/shift_schedule.cpp ${plant_sources})
target_link_libraries(study_toml_fuzzer PRIVATE NLopt::nlopt)
hhv_fuzz(checkpoint SOURCES ${HHV_ROOT}/design/checkpoint.cpp)
hhv_fuzz(rule_params_toml SOURCES ${HHV_ROOT}/controllers/rule_parameters_file.cpp ${HHV_ROOT}/controllers/rule_based.cpp
         ${HHV_ROOT}/controllers/shift_schedule.cpp ${plant_sources})
hhv_fuzz(driveline_toml SOURCES ${HHV_ROOT}/vibration/network.cpp)
hhv_fuzz(quarter_car_toml SOURCES ${HHV_ROOT}/vibration/quarter_car.cpp)
