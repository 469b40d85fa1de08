# A C++ project using the installed hhv package the way the README says: find_package(hhv), link the
# namespaced targets. Built and run by tests/package/consumer_test.cmake.
cmake_minimum_required(VERSION 3.25)
project(hhv_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(hhv REQUIRED)
# The modules the README names, and whatever others the package lists.
foreach(module core dp controllers vibration design ${hhv_MODULES})
  if(NOT TARGET hhv::${module})
    message(FATAL_ERROR "the hhv package has no target hhv::${module}")
  endif()
endforeach()
if(NOT TARGET hhv::hhv)
  message(FATAL_ERROR "the hhv package has no executable hhv::hhv")
endif()

add_executable(consumer main.cpp)
# hhv::design and hhv::vibration bring hhv::core, hhv::dp and hhv::controllers with them: linking
# them checks that every module's dependencies resolve outside the build tree.
target_link_libraries(consumer PRIVATE hhv::core hhv::design hhv::vibration)
