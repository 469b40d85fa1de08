# Whether the Python package (python/) is built: HHV_BUILD_PYTHON is ON when HHV_PYTHON is on, the
# build is not the sanitizer build, and Debian's interpreter with its headers and pybind11 are found.
#
# The interpreter is pinned (HHV_PYTHON_EXECUTABLE, default /usr/bin/python3): a python3 earlier on
# PATH (pyenv) sees neither Debian's python3-numpy nor python3-h5py, and the module only imports in
# the interpreter it was built for. ASan inside the interpreter is not workable (the interpreter
# is not instrumented, its allocator and ASan's disagree), so HHV_SANITIZE turns the package off.
#
# The module is a shared library linking the static module libraries, so with the package those
# are compiled position-independent (cmake/hhv_module.cmake).
set(HHV_BUILD_PYTHON OFF)
if(HHV_PYTHON AND HHV_SANITIZE)
  message(STATUS "hhv: Python package off in the sanitizer build (HHV_SANITIZE)")
elseif(HHV_PYTHON)
  set(HHV_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the Python package is built and tested for")
  set(Python_EXECUTABLE ${HHV_PYTHON_EXECUTABLE})
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.10 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(HHV_BUILD_PYTHON ON)
    message(STATUS "hhv: Python package for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")
  else()
    message(STATUS "hhv: Python package off: needs ${HHV_PYTHON_EXECUTABLE} with its headers (python3-dev) and "
                   "pybind11 (pybind11-dev); scripts/install-deps.sh installs them")
  endif()
endif()
