# The installed CMake package: `find_package(hhv REQUIRED)` gives the targets hhv::<module> of every
# module hhv_add_module() made (cmake/hhv_module.cmake) and the hhv::hhv executable. Included last
# from the top-level CMakeLists.txt, once every module exists.
#
# hhvConfig.cmake finds the external libraries the modules link before it loads hhvTargets.cmake.
# Which ones is read from the modules' link interfaces, so a module needs no line here; a
# dependency with no rule below stops the configuration instead of installing a package that
# cannot be found.
include(CMakePackageConfigHelpers)

set(HHV_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hhv)

# How hhvConfig.cmake finds the package that defines each imported target.
function(hhv_find_rule target out)
  if(target STREQUAL "Eigen3::Eigen")
    set(rule "find_dependency(Eigen3 3.4 NO_MODULE)")
  elseif(target STREQUAL "tomlplusplus::tomlplusplus")
    set(rule "find_dependency(tomlplusplus)")
  elseif(target STREQUAL "hdf5::hdf5")
    set(rule "find_dependency(HDF5 COMPONENTS C)")
  elseif(target STREQUAL "OpenMP::OpenMP_CXX")
    set(rule "find_dependency(OpenMP COMPONENTS CXX)")
  elseif(target STREQUAL "NLopt::nlopt")
    set(rule "find_dependency(NLopt)")
  elseif(target STREQUAL "FFTW3::fftw3")
    set(rule "find_dependency(FFTW3)")
  elseif(target STREQUAL "SLICOT::slicot")
    set(rule "find_dependency(SLICOT)")
  elseif(target MATCHES "^SUNDIALS::")
    set(rule "find_dependency(SUNDIALS)")
  elseif(target STREQUAL "Threads::Threads")
    set(rule "find_dependency(Threads)")
  elseif(target STREQUAL "MPI::MPI_C")
    set(rule "find_dependency(MPI COMPONENTS C)")
  elseif(target STREQUAL "PkgConfig::IPOPT")
    string(CONCAT rule "find_dependency(PkgConfig)\n"
                       "if(NOT TARGET PkgConfig::IPOPT)\n"
                       "  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)\n"
                       "endif()")
  else()
    message(FATAL_ERROR "hhv package: no rule in cmake/hhv_package.cmake to find '${target}' for hhvConfig.cmake")
  endif()
  set(${out} "${rule}" PARENT_SCOPE)
endfunction()

get_property(hhv_package_modules GLOBAL PROPERTY HHV_PACKAGE_MODULES)
set(hhv_package_targets "")
foreach(module ${hhv_package_modules})
  list(APPEND hhv_package_targets hhv_${module})
endforeach()
set(HHV_FIND_DEPENDENCIES "")
set(seen "")
foreach(target ${hhv_package_targets})
  get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
  foreach(link ${links})
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
    if(NOT link OR link IN_LIST seen OR link IN_LIST hhv_package_targets)
      continue()
    endif()
    list(APPEND seen ${link})
    hhv_find_rule(${link} rule)
    string(APPEND HHV_FIND_DEPENDENCIES "${rule}\n")
  endforeach()
endforeach()
string(REPLACE ";" " " HHV_PACKAGE_MODULES "${hhv_package_modules}")

install(TARGETS hhv EXPORT hhvTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT hhvTargets NAMESPACE hhv:: DESTINATION ${HHV_CMAKE_INSTALL_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hhvConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/package/hhvConfig.cmake
                              INSTALL_DESTINATION ${HHV_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/hhvConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/hhvConfig.cmake ${PROJECT_BINARY_DIR}/package/hhvConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindFFTW3.cmake ${PROJECT_SOURCE_DIR}/cmake/FindSLICOT.cmake
        DESTINATION ${HHV_CMAKE_INSTALL_DIR})
# The presets and maps, for an installed hhv: HHV_DATA_PATH=<prefix>/share/hhv/data.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hhv/data)
