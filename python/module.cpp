// The compiled part of the Python package `hhv` (python/hhv/__init__.py re-exports it): one
// registration function per binding file (python/bindings.hpp).
#include "core/version.hpp"
#include "python/bindings.hpp"

PYBIND11_MODULE(_hhv, m) {
  namespace py = pybind11;
  m.doc() =
      "hhv's C++ engine: vehicles, cycles, DP and practical EMS runs, design sweeps, vibration, and the "
      "generic DP engine on Python models (docs/python.md).";
  m.attr("__version__") = hhv::kToolVersion;
  m.attr("git_commit") = hhv::git_commit();
  hhv::python::bind_errors(m);
  hhv::python::bind_vehicle(m);
  hhv::python::bind_cycle(m);
  hhv::python::bind_ems(m);
  hhv::python::bind_design(m);
  hhv::python::bind_vibration(m);
  hhv::python::bind_dp_solve(m);
}
