# design: sizing sweeps and optimizations with the DP inside (thesis §2.3). NLopt and Ipopt for the
# outer loops; MPI (optional: used when CMake finds it, HHV_USE_MPI=OFF to build without) to spread
# sweep points over ranks.
find_package(NLopt REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
option(HHV_USE_MPI "Build hhv sweep with MPI when it is found" ON)
if(HHV_USE_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()
hhv_add_module(design DEPENDS hhv_core hhv_plant hhv_dp hhv_controllers NLopt::nlopt PkgConfig::IPOPT Threads::Threads)
if(HHV_USE_MPI AND MPI_C_FOUND)
  target_link_libraries(hhv_design PUBLIC MPI::MPI_C)
  # mpi.h in C++ pulls in the deprecated C++ bindings unless told not to (OpenMPI, MPICH).
  target_compile_definitions(hhv_design PRIVATE HHV_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  message(STATUS "hhv: sweeps with MPI (${MPI_C_LIBRARIES})")
else()
  message(STATUS "hhv: sweeps without MPI")
endif()
