# One library target per module folder (DESIGN.md): hhv_add_module(core DEPENDS Eigen3::Eigen ...)
# builds hhv_core from every .cpp in the folder (and its sub-folders listed in SUBDIRS). Sources are
# globbed with CONFIGURE_DEPENDS so that adding a file never needs a CMakeLists edit; the dependency
# direction between modules is still written down here, in DEPENDS.
function(hhv_add_module name)
  cmake_parse_arguments(ARG "" "" "SUBDIRS;DEPENDS" ${ARGN})
  set(patterns ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  foreach(sub ${ARG_SUBDIRS})
    list(APPEND patterns ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/*.cpp)
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${patterns})
  list(FILTER sources EXCLUDE REGEX ".*/main\\.cpp$")
  if(sources)
    add_library(hhv_${name} STATIC ${sources})
    target_include_directories(hhv_${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(hhv_${name} PUBLIC ${ARG_DEPENDS})
  else()  # a module whose first source has not landed yet
    add_library(hhv_${name} INTERFACE)
    target_include_directories(hhv_${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(hhv_${name} INTERFACE ${ARG_DEPENDS})
  endif()
endfunction()

# hhv_add_tests(core LIBS hhv_core): one GoogleTest executable per module, from tests/<module>/**/*_test.cpp.
function(hhv_add_tests module)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(hhv_${module}_tests ${sources})
  target_link_libraries(hhv_${module}_tests PRIVATE ${ARG_LIBS} hhv_test_support GTest::gtest_main GTest::gmock)
  gtest_discover_tests(hhv_${module}_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "HHV_SHARED_DATA=${HHV_SHARED_DATA}")
endfunction()
