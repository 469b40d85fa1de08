// The pieces every binding file of the Python package shares (docs/python.md): the registration
// function of each area, a Summary as the dict `--json` prints, arrays out, and the keyword options
// of a call. The package is a command layer beside experiments/cli: its keyword options are the
// command's flags in snake case (--grid-pressure → grid_pressure), bound to the same option structs,
// and its results carry the same Summary (experiments/*_report.hpp), so keys and numbers agree.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "core/drive_cycle.hpp"
#include "core/summary.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::python {

namespace py = pybind11;

// One registration function per binding file, called by module.cpp.
void bind_errors(py::module_& m);     // python/errors.cpp: InputError, InfeasibleError
void bind_vehicle(py::module_& m);    // python/vehicle.cpp: Vehicle
void bind_cycle(py::module_& m);      // python/cycle.cpp: Cycle
void bind_ems(py::module_& m);        // python/ems.cpp: dp, simulate, compare
void bind_design(py::module_& m);     // python/design.cpp: sweep
void bind_vibration(py::module_& m);  // python/vibration.cpp: modal, quarter_car
void bind_dp_solve(py::module_& m);   // python/dp_solve.cpp: dp_solve

/// The summary as `hhv ... --json` prints it (experiments/cli/report.hpp to_json): one entry per
/// item, NamedValues as nested dicts.
py::dict to_dict(const Summary& summary);
/// The unit of every item that has one ({"fuel_g": "g", ...}).
py::dict units_of(const Summary& summary);

/// A copy of `values` as a 1-D float64 array, or of rows × cols values (row-major) as a 2-D one.
py::array_t<double> to_array(std::span<const double> values);
py::array_t<double> to_array(std::span<const double> values, std::size_t rows, std::size_t cols);

/// A vehicle given as a Vehicle or a preset name / TOML file (loaded without overrides).
VehicleConfig as_vehicle(const py::object& vehicle);
/// A cycle given as a Cycle or a name / CSV file.
DriveCycle as_cycle(const py::object& cycle);

/// What a keyword option of type T takes, for messages ("a whole number >= 0").
template <class T>
struct Expected {
  static std::string text() {
    if constexpr (std::is_same_v<T, bool>)
      return "True or False";
    else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>)
      return "a whole number >= 0";
    else if constexpr (std::is_integral_v<T>)
      return "a whole number";
    else if constexpr (std::is_floating_point_v<T>)
      return "a number";
    else if constexpr (std::is_same_v<T, std::string>)
      return "a str";
    else
      return "a list of str";
  }
};
template <class T>
struct Expected<std::optional<T>> {
  static std::string text() { return Expected<T>::text() + " or None"; }
};

/// The keyword options of one call, taken by name into the option structs; anything left over is
/// refused by finish(), naming the options the call knows.
class Options {
 public:
  /// `function` names the call in messages ("hhv.dp").
  Options(std::string function, py::kwargs kwargs);
  /// field = kwargs[name] when given. @throws InputError naming the option when its value does not convert.
  template <class T>
  void take(const char* name, T& field) {
    known_.push_back(name);
    if (!kwargs_.contains(name)) return;
    const py::object value = kwargs_[name];
    try {
      field = value.cast<T>();
    } catch (const py::cast_error&) {
      refuse(name, value, Expected<T>::text());
    }
    used_.push_back(name);
  }
  /// @throws InputError naming an option the call does not know.
  void finish() const;
  /// The call as text, e.g. "hhv.dp('phhv', 'nedc', grid_pressure=41)": the command_line of its result files.
  std::string call(const std::vector<std::string>& positional) const;

 private:
  [[noreturn]] void refuse(const char* name, const py::object& value, const std::string& expected) const;
  std::string function_;
  py::kwargs kwargs_;
  std::vector<std::string> known_, used_;
};

/// A library or command message in the package's terms: the option names of the library and the
/// flags of the command layer become the keyword options (--grid-pressure → grid_pressure).
std::string in_python_terms(const std::string& message);

}  // namespace hhv::python
