#include "experiments/vibration_reports.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>

namespace hhv::experiments {

void add_model_summary(Summary& s, const vibration::Network& n, const vibration::System& sys) {
  s.add("model", n.name);
  s.add("mode", n.mode.empty() ? std::string("as-file") : n.mode);
  if (!n.gear_ratios.empty()) {
    s.add("gear", n.gear);
    s.add("gear_ratio", n.gear_ratios[static_cast<std::size_t>(n.gear - 1)], "1");
  }
  if (const auto* v = n.find_inertia(n.vehicle_node); v != nullptr && v->mass) s.add("vehicle_mass_kg", *v->mass, "kg");
  s.add("dofs", sys.size());
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& x : names) s += (s.empty() ? "" : ",") + x;
  return s;
}

ModalReport modal_report(const vibration::Network& n, const vibration::System& sys) {
  ModalReport r;
  r.dof_names = sys.dof_names;
  r.modes = vibration::modal_analysis(sys);
  for (const auto& d : vibration::damped_modes(sys)) {
    if (d.overdamped) continue;
    r.damped_natural_frequencies_Hz.push_back(d.natural_frequency_Hz);
    r.damping_ratios.push_back(d.damping_ratio);
  }
  r.network_toml = vibration::to_toml(n);
  Summary& s = r.summary;
  add_model_summary(s, n, sys);
  s.add("rigid_body_modes", r.modes.rigid_modes);
  const Eigen::VectorXd& f = r.modes.frequencies_Hz;
  s.add("highest_frequency_Hz", f.size() ? f.maxCoeff() : 0.0, "Hz");
  const auto& damped = r.damped_natural_frequencies_Hz;
  s.add("highest_damped_natural_frequency_Hz", damped.empty() ? 0.0 : damped.back(), "Hz");
  return r;
}

void write_modal_report(ResultFile& f, const ModalReport& r) {
  const vibration::ModalResult& m = r.modes;
  const std::size_t nd = r.dof_names.size();
  f.write_dataset("/modes/frequencies_Hz", std::span<const double>(m.frequencies_Hz.data(), nd), {nd}, "Hz");
  f.write_dataset("/modes/damped_natural_frequencies_Hz", r.damped_natural_frequencies_Hz,
                  {r.damped_natural_frequencies_Hz.size()}, "Hz");
  f.write_dataset("/modes/damping_ratios", r.damping_ratios, {r.damping_ratios.size()}, "1");
  // Row-major (dof, mode).
  std::vector<double> shapes, plot;
  for (Eigen::Index d = 0; d < m.shapes.rows(); ++d)
    for (Eigen::Index k = 0; k < m.shapes.cols(); ++k) {
      shapes.push_back(m.shapes(d, k));
      plot.push_back(m.plot_shapes(d, k));
    }
  f.write_dataset("/modes/shapes_mass_normalized", shapes, {nd, nd}, "1/sqrt(kg*m^2)");
  f.write_dataset("/modes/shapes_plot", plot, {nd, nd}, "1");
  f.write_attribute("/modes", "dof_names", join_names(r.dof_names));
}

QuarterCarReport quarter_car_report(const vibration::QuarterCarParams& q, const FrfRange& range) {
  QuarterCarReport r;
  r.params = q;
  r.undamped_frequencies_Hz = vibration::undamped_frequencies_Hz(q);
  r.modes = vibration::damped_modes(q);
  const std::vector<double> w = vibration::frequency_grid_rad(range.f_min_Hz, range.f_max_Hz, range.points);
  r.frf = vibration::quarter_car_frf(q, w);
  r.frequencies_Hz.resize(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) r.frequencies_Hz[k] = w[k] / (2.0 * std::numbers::pi);
  const auto& names = vibration::quarter_car_outputs();
  Summary& s = r.summary;
  s.add("vehicle", q.name);
  s.add("sprung_mass_kg", q.sprung_mass, "kg").add("unsprung_mass_kg", q.unsprung_mass, "kg");
  NamedValues peak_f, peak_a;
  for (Eigen::Index o = 0; o < r.frf.rows(); ++o) {
    Eigen::Index at = 0;
    const double a = r.frf.row(o).cwiseAbs().maxCoeff(&at);
    peak_f.emplace_back(names[static_cast<std::size_t>(o)], w[static_cast<std::size_t>(at)] / (2.0 * std::numbers::pi));
    peak_a.emplace_back(names[static_cast<std::size_t>(o)], a);
  }
  s.add("frf_peak_frequency_Hz", peak_f, "Hz");
  s.add("frf_peak_amplitude", peak_a, "per m of road");
  return r;
}

std::string quarter_car_toml(const vibration::QuarterCarParams& q) {
  std::ostringstream o;
  o.precision(17);
  o << "name = \"" << q.name << "\"\nsprung_mass_kg = " << q.sprung_mass << "\nunsprung_mass_kg = " << q.unsprung_mass
    << "\nsuspension_stiffness_N_per_m = " << q.suspension_stiffness
    << "\nsuspension_damping_Ns_per_m = " << q.suspension_damping << "\ntyre_stiffness_N_per_m = " << q.tyre_stiffness
    << "\ntyre_damping_Ns_per_m = " << q.tyre_damping << "\n";
  return o.str();
}

void write_quarter_car_report(ResultFile& file, const QuarterCarReport& r) {
  const auto& modes = r.modes;
  file.write_dataset("/quarter_car/frequencies_Hz", modes.natural_frequencies_Hz, {modes.natural_frequencies_Hz.size()},
                     "Hz");
  file.write_dataset("/quarter_car/damping_ratios", modes.damping_ratios, {modes.damping_ratios.size()}, "1");
  file.write_dataset("/quarter_car/undamped_frequencies_Hz", r.undamped_frequencies_Hz, {2}, "Hz");
  file.write_dataset("/frf/frequencies_Hz", r.frequencies_Hz, {r.frequencies_Hz.size()}, "Hz");
  const auto& names = vibration::quarter_car_outputs();
  const std::array<const char*, 4> units = {"1/s^2", "1/s^2", "1", "1"};
  const std::size_t n = r.frequencies_Hz.size();
  for (std::size_t o = 0; o < names.size(); ++o) {
    std::vector<double> a(n), ph(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::complex<double> h = r.frf(static_cast<Eigen::Index>(o), static_cast<Eigen::Index>(k));
      a[k] = std::abs(h);
      ph[k] = std::arg(h);
    }
    file.write_dataset(std::string("/frf/") + names[o], a, {n}, units[o]);
    file.write_dataset(std::string("/frf/") + names[o] + "_phase", ph, {n}, "rad");
  }
}

}  // namespace hhv::experiments
