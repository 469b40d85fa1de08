find_package(GTest REQUIRED)
include(GoogleTest)

# Reference data lives beside the project, never inside it; tests that need it skip when absent.
get_filename_component(HHV_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_library(hhv_test_support STATIC support/test_support.cpp)
target_include_directories(hhv_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hhv_test_support PUBLIC GTest::gtest GTest::gmock)
target_compile_definitions(hhv_test_support PUBLIC HHV_BINARY="$<TARGET_FILE:hhv>"
                           HHV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HHV_VERSION="${PROJECT_VERSION}")

hhv_add_tests(core LIBS hhv_plant hhv_core)
hhv_add_tests(dp LIBS hhv_dp)
hhv_add_tests(controllers LIBS hhv_controllers EXCLUDE control transient)
hhv_add_tests(control DIR controllers/control LIBS hhv_control)
hhv_add_tests(transient DIR controllers/transient LIBS hhv_transient)
hhv_add_tests(vibration LIBS hhv_vibration)
hhv_add_tests(design LIBS hhv_design)
hhv_add_tests(experiments LIBS hhv_experiments)
# The installed package, used by a C++ project of its own (needs everything built: it installs).
set(hhv_consumer_linker_flags "")
if(HHV_SANITIZE)
  set(hhv_consumer_linker_flags "-fsanitize=address,undefined")
endif()
add_test(NAME package.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_consumer -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DLINKER_FLAGS=${hhv_consumer_linker_flags}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.cmake)
set_tests_properties(package.consumer PROPERTIES TIMEOUT 120 LABELS package)

# CLI tests run the real executable, so it must be built first.
if(TARGET hhv_experiments_tests)
  add_dependencies(hhv_experiments_tests hhv)
endif()

# README's sh examples, run as written (tools/readme_examples.py); not in the sanitizer build,
# where the same commands would take ten times as long and test nothing new.
if(NOT HHV_SANITIZE)
  add_test(NAME ReadmeExamples.Run COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/readme_examples.py
           --hhv $<TARGET_FILE:hhv> --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(ReadmeExamples.Run PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  # docs/cli.md lists every key of every command's --json (tools/cli_reference.py; ~2 s)
  add_test(NAME CliReference.Check COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/cli_reference.py
           --hhv $<TARGET_FILE:hhv> --source ${PROJECT_SOURCE_DIR} --check ${PROJECT_SOURCE_DIR}/docs/cli.md)
  set_tests_properties(CliReference.Check PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  add_test(NAME PlotCompare.WritesEveryFigure COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/plot_compare_test.py
           --hhv $<TARGET_FILE:hhv>)
  set_tests_properties(PlotCompare.WritesEveryFigure PROPERTIES TIMEOUT 120)
endif()

# `hhv reproduce --quick` rendered by headless Chromium (tests/experiments/reproduce_page_test.py): every
# figure present and not blank, no console error; skipped without Chromium. Not in the sanitizer
# build, for the reason above.
if(NOT HHV_SANITIZE)
  add_test(NAME Reproduce.QuickPageInChromium
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/reproduce_page_test.py --hhv $<TARGET_FILE:hhv>)
  set_tests_properties(Reproduce.QuickPageInChromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                       ENVIRONMENT "HHV_SHARED_DATA=${HHV_SHARED_DATA}")
endif()

# The fuzz harnesses of fuzz/ replay their committed corpus (the shipped files, the hostile cases
# of issue 19 and every input a fuzzing run found), here and in the sanitizer build; `make fuzz`
# fuzzes them with libFuzzer (fuzz/CMakeLists.txt).
get_filename_component(HHV_SHARED_DRIVE_CYCLES ${PROJECT_SOURCE_DIR}/../shared/data/drive_cycles ABSOLUTE)
foreach(harness cycle_csv:hhv_core map_csv:hhv_core vehicle_toml:hhv_core set_override:hhv_core
                study_toml:hhv_design checkpoint:hhv_design driveline_toml:hhv_vibration
                quarter_car_toml:hhv_vibration rule_params_toml:hhv_controllers)
  string(REPLACE ":" ";" parts ${harness})
  list(GET parts 0 name)
  list(GET parts 1 library)
  add_executable(hhv_fuzz_replay_${name} ${PROJECT_SOURCE_DIR}/fuzz/${name}_fuzzer.cpp
                                         ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cpp)
  target_link_libraries(hhv_fuzz_replay_${name} PRIVATE ${library})
  target_compile_definitions(hhv_fuzz_replay_${name} PRIVATE HHV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(seeds ${PROJECT_SOURCE_DIR}/fuzz/corpus/${name})
  if(name STREQUAL "cycle_csv" AND EXISTS ${HHV_SHARED_DRIVE_CYCLES})  # the reference cycles, read in place
    list(APPEND seeds ${HHV_SHARED_DRIVE_CYCLES})
  endif()
  add_test(NAME Fuzz.${name}.CorpusReplaysWithoutACrash COMMAND hhv_fuzz_replay_${name} ${seeds})
endforeach()

# The module layering of docs/architecture.md: no include against its direction.
add_test(NAME IncludeGraph.NoUpwardEdge COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/include_graph.py)

# The Python package's pytest suites (tests/python/, docs/python.md): one ctest per file, run by the
# interpreter the module was built for, importing it from build/python (no __pycache__ in the source tree).
if(HHV_BUILD_PYTHON)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${python_tests})
    get_filename_component(stem ${test_file} NAME_WE)
    add_test(NAME python.${stem} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${stem} PROPERTIES TIMEOUT 300 LABELS python
                         ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;HHV_BINARY=$<TARGET_FILE:hhv>;HHV_SHARED_DATA=${HHV_SHARED_DATA}")
  endforeach()
endif()
