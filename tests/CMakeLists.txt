find_package(GTest REQUIRED)
include(GoogleTest)

# Reference data lives beside the project, never inside it; tests that need it skip when absent.
get_filename_component(HHV_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_library(hhv_test_support STATIC support/test_support.cpp)
target_include_directories(hhv_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hhv_test_support PUBLIC GTest::gtest GTest::gmock)
target_compile_definitions(hhv_test_support PUBLIC HHV_BINARY="$<TARGET_FILE:hhv>"
                           HHV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HHV_VERSION="${PROJECT_VERSION}")

hhv_add_tests(core LIBS hhv_core)
hhv_add_tests(dp LIBS hhv_dp)
hhv_add_tests(controllers LIBS hhv_controllers)
hhv_add_tests(vibration LIBS hhv_vibration)
hhv_add_tests(design LIBS hhv_design)
hhv_add_tests(experiments LIBS hhv_experiments)
# CLI tests run the real executable, so it must be built first.
if(TARGET hhv_experiments_tests)
  add_dependencies(hhv_experiments_tests hhv)
endif()
