hhv_add_module(core DEPENDS Eigen3::Eigen tomlplusplus::tomlplusplus hdf5::hdf5)
target_compile_definitions(hhv_core PUBLIC HHV_VERSION="${PROJECT_VERSION}" HHV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The commit hash is regenerated on every build (see cmake/write_git_commit.cmake).
set(git_commit_cpp ${PROJECT_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(hhv_git_commit
  BYPRODUCTS ${git_commit_cpp}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${git_commit_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_git_commit.cmake
  COMMENT "" VERBATIM)
target_sources(hhv_core PRIVATE ${git_commit_cpp})
add_dependencies(hhv_core hhv_git_commit)
