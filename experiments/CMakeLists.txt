# The studies (experiments/*.cpp) and, in cli/, the `hhv` command layer: a library so that tests can
# call them without a subprocess; cli/main.cpp alone makes the `hhv` executable, which is installed
# (cmake/hhv_package.cmake) while this library stays out of the package.
hhv_add_module(experiments APPLICATION SUBDIRS cli DEPENDS hhv_design hhv_transient hhv_controllers hhv_vibration hhv_dp hhv_core
               nlohmann_json::nlohmann_json CLI11::CLI11)
add_executable(hhv cli/main.cpp)
target_link_libraries(hhv PRIVATE hhv_experiments)
set_target_properties(hhv PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
