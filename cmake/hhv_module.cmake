# One library target per module folder (DESIGN.md): hhv_add_module(core DEPENDS Eigen3::Eigen ...)
# builds hhv_core from every .cpp in the folder (and its sub-folders listed in SUBDIRS). Sources and
# headers are globbed with CONFIGURE_DEPENDS so that adding a file never needs a CMakeLists edit;
# the dependency direction between modules is still written down here, in DEPENDS.
#
# Every module is also part of the installed package (cmake/hhv_package.cmake): the library as
# hhv::<name> (an alias of the same name works in the build tree), its headers under include/ with
# the repository's layout (core/accumulator.hpp), headers in an internal/ folder excepted. APPLICATION
# keeps a module out of the package (the command layer: its headers are no API).
include(GNUInstallDirs)

function(hhv_add_module name)
  cmake_parse_arguments(ARG "APPLICATION" "" "SUBDIRS;DEPENDS" ${ARGN})
  set(dirs ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(sub ${ARG_SUBDIRS})
    list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/${sub})
  endforeach()
  set(source_patterns "")
  set(header_patterns "")
  foreach(dir ${dirs})
    list(APPEND source_patterns ${dir}/*.cpp)
    list(APPEND header_patterns ${dir}/*.hpp)
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${source_patterns})
  list(FILTER sources EXCLUDE REGEX ".*/main\\.cpp$")
  file(GLOB headers CONFIGURE_DEPENDS ${header_patterns})
  list(FILTER headers EXCLUDE REGEX ".*/internal/.*")

  set(target hhv_${name})
  if(sources)
    add_library(${target} STATIC ${sources})
    set(scope PUBLIC)
  else()  # a module whose first source has not landed yet
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  if(sources AND HHV_BUILD_PYTHON)
    # linked into the Python module (python/), a shared library: -fPIC, and -fno-semantic-interposition
    # keeps the inlining of the -fPIE code the compiler makes by default, so the DP's speed stays
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  add_library(hhv::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  # The repository root is the include root, in the build tree and (as include/) once installed.
  target_sources(${target} ${scope} FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES ${headers})
  target_link_libraries(${target} ${scope} ${ARG_DEPENDS})

  if(NOT ARG_APPLICATION)
    install(TARGETS ${target} EXPORT hhvTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    set_property(GLOBAL APPEND PROPERTY HHV_PACKAGE_MODULES ${name})
  endif()
endfunction()

# hhv_add_tests(core LIBS hhv_core): one GoogleTest executable per module, from tests/<DIR>/**/*_test.cpp
# (DIR defaults to the module's name; EXCLUDE lists sub-folders of DIR that are modules of their own).
function(hhv_add_tests module)
  cmake_parse_arguments(ARG "" "DIR" "LIBS;EXCLUDE" ${ARGN})
  if(NOT ARG_DIR)
    set(ARG_DIR ${module})
  endif()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DIR}/*_test.cpp)
  foreach(sub ${ARG_EXCLUDE})
    list(FILTER sources EXCLUDE REGEX "^${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DIR}/${sub}/")
  endforeach()
  if(NOT sources)
    return()
  endif()
  add_executable(hhv_${module}_tests ${sources})
  target_link_libraries(hhv_${module}_tests PRIVATE ${ARG_LIBS} hhv_test_support GTest::gtest_main GTest::gmock)
  gtest_discover_tests(hhv_${module}_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "HHV_SHARED_DATA=${HHV_SHARED_DATA}")
endfunction()
