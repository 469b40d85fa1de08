// hhv.Cycle: a driving cycle (core/drive_cycle.hpp), built in, named on the data path, a CSV file
// or arrays; stats() is `hhv cycle info --json` (experiments/cycle_report.hpp).
#include "core/units.hpp"
#include "experiments/cycle_report.hpp"
#include "python/bindings.hpp"

namespace hhv::python {

void bind_cycle(py::module_& m) {
  py::class_<DriveCycle>(m, "Cycle", "A driving cycle: speed over time, linear between samples.")
      .def(py::init(
               [](const std::vector<double>& time_s, const std::vector<double>& speed_kmh, const std::string& name) {
                 std::vector<double> speed_mps(speed_kmh.size());
                 for (std::size_t k = 0; k < speed_kmh.size(); ++k) speed_mps[k] = units::kmh_to_mps(speed_kmh[k]);
                 return DriveCycle(name, time_s, std::move(speed_mps), CycleLimits{}, "hhv.Cycle(" + name + ")");
               }),
           py::arg("time_s"), py::arg("speed_kmh"), py::arg("name") = "custom",
           "A cycle from sample times (s, strictly increasing) and speeds (km/h, >= 0).")
      .def_static(
          "load", [](const std::string& name, const std::string& data_dir) { return load_drive_cycle(name, data_dir); },
          py::arg("name"), py::arg("data_dir") = "",
          "A built-in cycle (nedc, ece15, eudc), a name on the data path (udds, ...) or a CSV file "
          "(time_s,speed_kmh or time_s,speed_mps).")
      .def(
          "stats", [](const DriveCycle& c) { return to_dict(experiments::cycle_summary(c)); },
          "Duration, distance, speeds, idle share, stops, accelerations: the keys of `hhv cycle info --json`.")
      .def("resampled", &DriveCycle::resampled, py::arg("step_s"), "The cycle on a fixed step (linear interpolation).")
      .def_property_readonly("name", &DriveCycle::name)
      .def_property_readonly("time_s", [](const DriveCycle& c) { return to_array(c.time_s()); })
      .def_property_readonly("speed_kmh",
                             [](const DriveCycle& c) {
                               py::array_t<double> a = to_array(c.speed_mps());
                               for (double& v : std::span<double>(a.mutable_data(), c.samples()))
                                 v = units::mps_to_kmh(v);
                               return a;
                             })
      .def_property_readonly("speed_mps", [](const DriveCycle& c) { return to_array(c.speed_mps()); })
      .def("__len__", &DriveCycle::samples)
      .def("__repr__", [](const DriveCycle& c) {
        return "hhv.Cycle('" + c.name() + "', " + std::to_string(c.samples()) + " samples)";
      });
}

}  // namespace hhv::python
