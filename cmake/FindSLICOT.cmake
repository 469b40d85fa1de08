# Finds SLICOT (Debian libslicot-dev: a Fortran library without a C header; callers declare the
# Fortran prototypes they use) and defines the imported target SLICOT::slicot, which also links
# LAPACK and BLAS, as SLICOT needs. Installed with the hhv package, whose hhvConfig.cmake finds it the
# same way.
find_package(LAPACK REQUIRED)
find_library(SLICOT_LIBRARY NAMES slicot)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SLICOT REQUIRED_VARS SLICOT_LIBRARY)

if(SLICOT_FOUND AND NOT TARGET SLICOT::slicot)
  add_library(SLICOT::slicot UNKNOWN IMPORTED)
  set_target_properties(SLICOT::slicot PROPERTIES IMPORTED_LOCATION "${SLICOT_LIBRARY}"
                                                  INTERFACE_LINK_LIBRARIES "${LAPACK_LIBRARIES}")
endif()
mark_as_advanced(SLICOT_LIBRARY)
