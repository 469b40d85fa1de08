hhv_add_module(core DEPENDS Eigen3::Eigen tomlplusplus::tomlplusplus hdf5::hdf5)
# Build facts each known to one file only, so that no installed header or exported target carries
# them (the package is relocatable): the version, and the source tree's data/ folder.
set_property(SOURCE version.cpp APPEND PROPERTY COMPILE_DEFINITIONS HHV_VERSION="${PROJECT_VERSION}")
set_property(SOURCE data_path.cpp APPEND PROPERTY COMPILE_DEFINITIONS HHV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The commit hash is regenerated on every build (see cmake/write_git_commit.cmake).
set(git_commit_cpp ${PROJECT_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(hhv_git_commit
  BYPRODUCTS ${git_commit_cpp}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${git_commit_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_git_commit.cmake
  COMMENT "" VERBATIM)
target_sources(hhv_core PRIVATE ${git_commit_cpp})
add_dependencies(hhv_core hhv_git_commit)
