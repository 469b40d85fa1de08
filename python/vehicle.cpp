// hhv.Vehicle: a resolved vehicle configuration (core/vehicle_config.hpp), loaded as `hhv vehicle
// show` and every --vehicle/--set/--mass command loads it (experiments/cli/options.hpp).
#include <pybind11/operators.h>

#include <cstdio>

#include "core/error.hpp"
#include "experiments/cli/options.hpp"
#include "python/bindings.hpp"

namespace hhv::python {
namespace {

// A TOML value as an override's right-hand side (core/config.cpp parses it as TOML).
std::string toml_value(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.17g", v.cast<double>());
    return buffer;
  }
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::sequence>(v)) {
    std::string s = "[";
    for (const py::handle item : v.cast<py::sequence>()) s += (s.size() > 1 ? ", " : "") + toml_value(item);
    return s + "]";
  }
  throw InputError("override value " + py::repr(v).cast<std::string>() + " must be a number, a bool, a str or a list");
}

// {key: value} or ["key=value", ...] as the command layer's --set list.
std::vector<std::string> override_list(const py::object& overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [key, value] : overrides.cast<py::dict>())
      out.push_back(key.cast<std::string>() + "=" + toml_value(value));
    return out;
  }
  if (py::isinstance<py::sequence>(overrides) && !py::isinstance<py::str>(overrides)) {
    for (const py::handle item : overrides.cast<py::sequence>()) {
      HHV_THROW_UNLESS(py::isinstance<py::str>(item),
                       "overrides: " + py::repr(item).cast<std::string>() + " must be a 'section.key=value' str");
      out.push_back(item.cast<std::string>());
    }
    return out;
  }
  throw InputError("overrides must be a dict {'section.key': value} or a list of 'section.key=value'");
}

}  // namespace

void bind_vehicle(py::module_& m) {
  py::class_<VehicleConfig>(m, "Vehicle",
                            "A vehicle's resolved configuration: every model parameter (data/vehicles/*.toml).")
      .def_static(
          "load",
          [](const std::string& name_or_path, const py::object& overrides, std::optional<double> mass,
             const std::string& data_dir) {
            cli::VehicleOptions o;
            o.vehicle = name_or_path;
            o.overrides = override_list(overrides);
            o.mass_kg = mass;
            o.data_dir = data_dir;
            return o.load();
          },
          py::arg("name_or_path"), py::arg("overrides") = py::none(), py::arg("mass") = py::none(),
          py::arg("data_dir") = "",
          "A preset (phhv, original) or a TOML file, with overrides {'section.key': value} (as --set) and the "
          "mass in kg (as --mass, applied last).")
      .def_static(
          "from_toml", [](const std::string& text, const std::string& source) { return parse_vehicle(text, source); },
          py::arg("text"), py::arg("source") = "toml", "A vehicle from TOML text; `source` names it in messages.")
      .def(
          "to_toml", [](const VehicleConfig& v) { return to_toml(v); },
          "Every key in its external unit, as `hhv vehicle show` prints it.")
      .def(
          "numeric_keys", [](const VehicleConfig& v) { return numeric_keys(v); },
          "The numeric keys an override or a study axis can set.")
      .def_property_readonly("name", [](const VehicleConfig& v) { return v.name; })
      .def_property_readonly("kind", [](const VehicleConfig& v) { return v.has_hydraulics() ? "phhv" : "original"; })
      .def_property_readonly("mass_kg", [](const VehicleConfig& v) { return v.vehicle.mass; })
      .def(py::self == py::self)
      .def("__repr__", [](const VehicleConfig& v) {
        char buffer[160];
        std::snprintf(buffer, sizeof buffer, "hhv.Vehicle('%s', kind='%s', mass_kg=%.6g)", v.name.c_str(),
                      v.has_hydraulics() ? "phhv" : "original", v.vehicle.mass);
        return std::string(buffer);
      });
}

}  // namespace hhv::python
