// hhv.modal and hhv.quarter_car: `hhv modal` and `hhv quarter-car` (experiments/vibration_reports.hpp),
// the network chosen as the command's --model/--mode/--gear/--mass/--hpm-clutch-stiffness/--all-parts
// choose it (experiments/cli/vibration_options.hpp).
#include <complex>

#include "core/format.hpp"
#include "core/result_file.hpp"
#include "experiments/cli/vibration_options.hpp"
#include "experiments/vibration_reports.hpp"
#include "python/bindings.hpp"

namespace hhv::python {
namespace {

struct ModalRun {
  std::string call;
  experiments::ModalReport report;
  void to_hdf5(const std::string& path) const {
    check_output_path(path);
    ResultFile f(path, call, report.network_toml);
    experiments::write_modal_report(f, report);
    f.write_summary(report.summary);
    f.commit();
  }
};

struct QuarterCarRun {
  std::string call;
  experiments::QuarterCarReport report;
  void to_hdf5(const std::string& path) const {
    check_output_path(path);
    ResultFile f(path, call, experiments::quarter_car_toml(report.params));
    experiments::write_quarter_car_report(f, report);
    f.write_summary(report.summary);
    f.commit();
  }
};

py::array_t<double> matrix(const Eigen::MatrixXd& a) {
  py::array_t<double> out({static_cast<py::ssize_t>(a.rows()), static_cast<py::ssize_t>(a.cols())});
  auto v = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) v(i, j) = a(i, j);
  return out;
}

}  // namespace

void bind_vibration(py::module_& m) {
  py::class_<ModalRun>(m, "ModalResult", "hhv.modal's modes.")
      .def_property_readonly(
          "summary", [](const ModalRun& r) { return to_dict(r.report.summary); },
          "Model, mode, gear, DOFs, rigid-body modes, highest frequencies: `hhv modal --json`'s summary keys.")
      .def_property_readonly("dof_names", [](const ModalRun& r) { return r.report.dof_names; })
      .def_property_readonly(
          "frequencies_Hz",
          [](const ModalRun& r) {
            const Eigen::VectorXd& f = r.report.modes.frequencies_Hz;
            return to_array(std::span<const double>(f.data(), static_cast<std::size_t>(f.size())));
          },
          "Undamped natural frequencies, ascending; rigid-body modes exactly 0.")
      .def_property_readonly(
          "damped_natural_frequencies_Hz",
          [](const ModalRun& r) { return to_array(r.report.damped_natural_frequencies_Hz); },
          "|λ|/2π of the damped modes that are not overdamped.")
      .def_property_readonly("damping_ratios", [](const ModalRun& r) { return to_array(r.report.damping_ratios); })
      .def_property_readonly(
          "shapes", [](const ModalRun& r) { return matrix(r.report.modes.shapes); },
          "Mass-normalized mode shapes, dof x mode (1/sqrt(kg m^2)).")
      .def_property_readonly(
          "plot_shapes", [](const ModalRun& r) { return matrix(r.report.modes.plot_shapes); },
          "Mode shapes scaled to a largest component of +1, dof x mode.")
      .def("to_hdf5", &ModalRun::to_hdf5, py::arg("path"), "Writes `hhv modal -o`'s file (/modes).");

  py::class_<QuarterCarRun>(m, "QuarterCarResult", "hhv.quarter_car's frequencies and road FRFs.")
      .def_property_readonly(
          "summary", [](const QuarterCarRun& r) { return to_dict(r.report.summary); },
          "`hhv quarter-car --json`'s summary keys.")
      .def_property_readonly(
          "frequencies_Hz", [](const QuarterCarRun& r) { return to_array(r.report.modes.natural_frequencies_Hz); },
          "Damped natural frequencies |λ|/2π.")
      .def_property_readonly("damping_ratios",
                             [](const QuarterCarRun& r) { return to_array(r.report.modes.damping_ratios); })
      .def_property_readonly("undamped_frequencies_Hz",
                             [](const QuarterCarRun& r) { return to_array(r.report.undamped_frequencies_Hz); })
      .def_property_readonly("frf_frequencies_Hz",
                             [](const QuarterCarRun& r) { return to_array(r.report.frequencies_Hz); })
      .def_property_readonly(
          "frf",
          [](const QuarterCarRun& r) {
            py::dict d;
            const auto& names = vibration::quarter_car_outputs();
            const Eigen::MatrixXcd& H = r.report.frf;
            for (std::size_t o = 0; o < names.size(); ++o) {
              py::array_t<std::complex<double>> a(H.cols());
              for (Eigen::Index k = 0; k < H.cols(); ++k) a.mutable_at(k) = H(static_cast<Eigen::Index>(o), k);
              d[names[o]] = a;
            }
            return d;
          },
          "Per output (sprung and unsprung acceleration 1/s^2, suspension and tyre deflection 1), the complex "
          "response per m of road displacement.")
      .def("to_hdf5", &QuarterCarRun::to_hdf5, py::arg("path"), "Writes `hhv quarter-car -o`'s file.");

  m.def(
      "modal",
      [](const std::string& model, py::kwargs kwargs) {
        Options o("hhv.modal", kwargs);
        cli::ModelOptions mo;
        mo.model = model;
        o.take("mode", mo.mode);
        o.take("gear", mo.gear);
        o.take("mass", mo.mass_kg);
        o.take("hpm_clutch_stiffness", mo.hpm_clutch_stiffness);
        o.take("all_parts", mo.all_parts);
        o.finish();
        const vibration::Network n = mo.network();
        return ModalRun{o.call({"'" + model + "'"}), experiments::modal_report(n, mo.system(n))};
      },
      py::arg("model") = "phhv6",
      "Natural frequencies, damping ratios and mode shapes of a driveline (`hhv modal`, thesis ch. 4): model a "
      "preset (phhv6, original6, phhv14) or a TOML file. Options: mode (phhv*: hybrid, hpm, engine; original6: "
      "engine, disengaged), gear (1..6), mass (kg), hpm_clutch_stiffness (N m/rad), all_parts (False).");

  m.def(
      "quarter_car",
      [](const std::string& vehicle, py::kwargs kwargs) {
        Options o("hhv.quarter_car", kwargs);
        experiments::FrfRange range;
        o.take("f_min", range.f_min_Hz);
        o.take("f_max", range.f_max_Hz);
        o.take("points", range.points);
        o.finish();
        return QuarterCarRun{o.call({"'" + vehicle + "'"}),
                             experiments::quarter_car_report(vibration::load_quarter_car(vehicle), range)};
      },
      py::arg("vehicle") = "cev",
      ("Quarter-vehicle natural frequencies and road FRFs (`hhv quarter-car`, thesis §7.5, Fig. 7.12): vehicle "
       "cev, iev, ihv or a TOML file. Options: f_min (" +
       format_number(experiments::FrfRange{}.f_min_Hz) + " Hz), f_max (" +
       format_number(experiments::FrfRange{}.f_max_Hz) + " Hz), points (" +
       std::to_string(experiments::FrfRange{}.points) + ").")
          .c_str());
}

}  // namespace hhv::python
