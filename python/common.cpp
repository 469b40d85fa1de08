// The shared pieces of python/bindings.hpp.
#include <algorithm>
#include <regex>
#include <variant>

#include "core/error.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "python/bindings.hpp"

namespace hhv::python {

py::dict to_dict(const Summary& summary) {
  py::dict d;
  for (const SummaryItem& item : summary.items()) {
    std::visit(
        [&](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, NamedValues>) {
            py::dict inner;
            for (const auto& [name, x] : v) inner[py::str(name)] = x;
            d[py::str(item.key)] = inner;
          } else {
            d[py::str(item.key)] = v;
          }
        },
        item.value);
  }
  return d;
}

py::dict units_of(const Summary& summary) {
  py::dict d;
  for (const SummaryItem& item : summary.items())
    if (!item.units.empty()) d[py::str(item.key)] = item.units;
  return d;
}

py::array_t<double> to_array(std::span<const double> values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

py::array_t<double> to_array(std::span<const double> values, std::size_t rows, std::size_t cols) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  std::copy(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rows * cols), a.mutable_data());
  return a;
}

VehicleConfig as_vehicle(const py::object& vehicle) {
  if (py::isinstance<py::str>(vehicle)) return load_vehicle(vehicle.cast<std::string>());
  try {
    return vehicle.cast<VehicleConfig>();
  } catch (const py::cast_error&) {
    throw InputError("vehicle = " + py::repr(vehicle).cast<std::string>() + " must be a Vehicle or a preset name");
  }
}

DriveCycle as_cycle(const py::object& cycle) {
  if (py::isinstance<py::str>(cycle)) return load_drive_cycle(cycle.cast<std::string>());
  try {
    return cycle.cast<DriveCycle>();
  } catch (const py::cast_error&) {
    throw InputError("cycle = " + py::repr(cycle).cast<std::string>() + " must be a Cycle or a cycle name");
  }
}

Options::Options(std::string function, py::kwargs kwargs)
    : function_(std::move(function)), kwargs_(std::move(kwargs)) {}

void Options::refuse(const char* name, const py::object& value, const std::string& expected) const {
  throw InputError(function_ + ": " + name + " = " + py::repr(value).cast<std::string>() + " must be " + expected);
}

void Options::finish() const {
  for (const auto& item : kwargs_) {
    const std::string name = item.first.cast<std::string>();
    if (std::find(used_.begin(), used_.end(), name) != used_.end()) continue;
    std::string known;
    for (const std::string& k : known_) known += (known.empty() ? "" : ", ") + k;
    throw InputError(function_ + ": unknown option '" + name + "'; the options are " + known);
  }
}

std::string Options::call(const std::vector<std::string>& positional) const {
  std::string s = function_ + "(";
  bool first = true;
  for (const std::string& p : positional) {
    s += (first ? "" : ", ") + p;
    first = false;
  }
  for (const auto& item : kwargs_) {
    s += (first ? "" : ", ") + item.first.cast<std::string>() + "=" + py::repr(item.second).cast<std::string>();
    first = false;
  }
  return s + ")";
}

std::string in_python_terms(const std::string& message) {
  static const std::regex flag("--([A-Za-z0-9][A-Za-z0-9-]*)");
  std::string out;
  std::string text = cli::in_flag_terms(message);
  auto it = std::sregex_iterator(text.begin(), text.end(), flag);
  std::size_t last = 0;
  for (; it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    std::string name = m[1].str();
    std::replace(name.begin(), name.end(), '-', '_');
    if (name == "set") name = "overrides";
    out += text.substr(last, static_cast<std::size_t>(m.position(0)) - last) + name;
    last = static_cast<std::size_t>(m.position(0) + m.length(0));
  }
  return out + text.substr(last);
}

}  // namespace hhv::python
