# vibration uses core, Eigen (via core), OpenMP (FRF over frequencies, response over speed), toml++
# (networks), NLopt (14-DOF calibration) and FFTW3 (order spectra; cmake/FindFFTW3.cmake).
find_package(NLopt REQUIRED)
find_package(FFTW3 REQUIRED)
hhv_add_module(vibration DEPENDS hhv_core tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX NLopt::nlopt FFTW3::fftw3)
