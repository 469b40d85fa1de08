// hhv.sweep: `hhv sweep` (design/sweep.hpp, design/sweep_table.hpp) on a study file or on a dict of
// the same keys, without the GIL; Ctrl-C stops it after the points running (SweepOptions::cancel).
// No checkpoint: a sweep from Python is resumed by the caller, not by a file.
#include <toml++/toml.h>

#include <atomic>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "design/mpi_context.hpp"
#include "design/study.hpp"
#include "design/sweep.hpp"
#include "design/sweep_table.hpp"
#include "experiments/cli/progress_bar.hpp"
#include "experiments/cli/sweep_files.hpp"
#include "python/bindings.hpp"

namespace hhv::python {
namespace {

toml::array to_toml_array(const py::sequence& s, const std::string& where);

// A Python value as a TOML node (study dicts: tables, arrays of tables, numbers, str, bool).
void insert(toml::table& t, const std::string& key, const py::handle& v, const std::string& where);

toml::table to_toml_table(const py::dict& d, const std::string& where) {
  toml::table t;
  for (const auto& [k, v] : d) {
    const std::string key = py::str(k).cast<std::string>();
    insert(t, key, v, where.empty() ? key : where + "." + key);
  }
  return t;
}

template <class Sink>
void add_value(Sink&& sink, const py::handle& v, const std::string& where) {
  if (py::isinstance<py::bool_>(v))
    sink(toml::value<bool>(v.cast<bool>()));
  else if (py::isinstance<py::int_>(v))
    sink(toml::value<int64_t>(v.cast<int64_t>()));
  else if (py::isinstance<py::float_>(v))
    sink(toml::value<double>(v.cast<double>()));
  else if (py::isinstance<py::str>(v))
    sink(toml::value<std::string>(v.cast<std::string>()));
  else if (py::isinstance<py::dict>(v))
    sink(to_toml_table(v.cast<py::dict>(), where));
  else if (py::isinstance<py::sequence>(v))
    sink(to_toml_array(v.cast<py::sequence>(), where));
  else
    throw InputError("study dict: " + where + " = " + py::repr(v).cast<std::string>() +
                     " must be a number, a bool, a str, a list or a dict");
}

void insert(toml::table& t, const std::string& key, const py::handle& v, const std::string& where) {
  add_value([&](auto&& node) { t.insert_or_assign(key, std::forward<decltype(node)>(node)); }, v, where);
}

toml::array to_toml_array(const py::sequence& s, const std::string& where) {
  toml::array a;
  for (const py::handle item : s)
    add_value([&](auto&& node) { a.push_back(std::forward<decltype(node)>(node)); }, item, where);
  return a;
}

// A study file's path, or a dict of its keys written as TOML.
design::Study study_of(const py::object& study) {
  if (py::isinstance<py::dict>(study)) {
    std::ostringstream text;
    text << toml::toml_formatter(to_toml_table(study.cast<py::dict>(), ""));
    return design::parse_study(text.str(), "study dict", "sweep");
  }
  return design::load_study(py::str(study).cast<std::string>(), "sweep");
}

struct SweepRun {
  std::string call;
  std::unique_ptr<design::Evaluator> evaluator;
  design::SweepResult result;
  Summary summary;

  void to_hdf5(const std::string& path) const {
    check_output_path(path);
    cli::write_sweep_result(path, call, *evaluator, result, summary);
  }
};

py::dict columns_of(const design::PointTable& t) {
  py::dict d;
  for (std::size_t c = 0; c < t.columns.size(); ++c) d[py::str(t.columns[c])] = to_array(t.values[c]);
  return d;
}

py::dict column_units_of(const design::PointTable& t) {
  py::dict d;
  for (std::size_t c = 0; c < t.columns.size(); ++c) d[py::str(t.columns[c])] = t.units[c];
  return d;
}

}  // namespace

void bind_design(py::module_& m) {
  py::class_<SweepRun>(m, "SweepResult", "hhv.sweep's points.")
      .def_property_readonly(
          "summary", [](const SweepRun& r) { return to_dict(r.summary); },
          "Points (feasible, meeting the constraints), the best points, times: `hhv sweep --json`.")
      .def_property_readonly(
          "points", [](const SweepRun& r) { return columns_of(design::points_table(*r.evaluator, r.result)); },
          "The /points table: one NumPy array per column (point index, the axis values, every metric), point "
          "order (last axis fastest).")
      .def_property_readonly(
          "units", [](const SweepRun& r) { return column_units_of(design::points_table(*r.evaluator, r.result)); },
          "The unit of each points column.")
      .def_property_readonly(
          "timing", [](const SweepRun& r) { return columns_of(design::timing_table(*r.evaluator, r.result)); },
          "Seconds per point and case (plant set-up, DP, rule).")
      .def_property_readonly(
          "study_toml", [](const SweepRun& r) { return design::to_toml(r.evaluator->study()); },
          "The resolved study, every key.")
      .def("to_hdf5", &SweepRun::to_hdf5, py::arg("path"), "Writes `hhv sweep -o`'s file: /points, /timing, /study.");

  m.def(
      "sweep",
      [](const py::object& study, int threads, bool quiet) {
        SweepRun r;
        r.call = "hhv.sweep(" + py::repr(study).cast<std::string>() + ")";
        r.evaluator = std::make_unique<design::Evaluator>(study_of(study));
        const design::MpiContext mpi;
        design::SweepOptions options;
        options.cores = threads;
        std::atomic<bool> cancel{false};
        options.cancel = &cancel;
        cli::SweepProgressLines lines("hhv.sweep");
        std::unique_ptr<py::error_already_set> interrupt;
        options.progress = [&](const design::SweepProgress& p) {
          if (!quiet) lines(p);
          py::gil_scoped_acquire gil;
          if (!interrupt && PyErr_CheckSignals() != 0) {
            interrupt = std::make_unique<py::error_already_set>();
            cancel = true;
          }
        };
        {
          py::gil_scoped_release release;
          r.result = design::evaluate_sweep(*r.evaluator, {}, options, mpi);
        }
        if (interrupt) throw *interrupt;
        r.summary = design::sweep_summary(*r.evaluator, r.result);
        return r;
      },
      py::arg("study"), py::arg("threads") = 0, py::arg("quiet") = false,
      "A design sweep (`hhv sweep`, thesis §2.3, Fig. 2.8): `study` a study TOML file (data/studies/*.toml) or "
      "a dict of its sections ({'study': {...}, 'case': [{...}], 'axis': [{...}], ...}). threads: the cores "
      "shared by points and DP threads (0: the study's or all). Progress lines on stderr unless quiet.");
}

}  // namespace hhv::python
