// `hhv quarter-car --vehicle cev|iev|ihv|FILE`: the quarter-vehicle model of §7.5 (eq 7.14–7.18,
// Table 7.5): its two natural frequencies and the four road-excitation FRFs of Fig. 7.12 (sprung
// and unsprung acceleration, suspension and tyre deflection per unit road displacement).
// JSON: frequencies_Hz (damped natural |λ|/2π), undamped_frequencies_Hz, damping_ratios; with
// --frf the FRF amplitudes too. HDF5 /quarter_car and /frf.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/result_file.hpp"
#include "core/summary.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/cli/vibration_options.hpp"
#include "vibration/modal.hpp"
#include "vibration/quarter_car.hpp"

namespace hhv::cli {
namespace {

struct QuarterCarCommand {
  std::string vehicle = "cev";
  double f_min = 0.1;
  double f_max = 30.0;
  int points = 600;
  bool frf_json = false;
  std::string output;
  bool json = false;
};

std::string params_toml(const vibration::QuarterCarParams& q) {
  std::ostringstream o;
  o.precision(17);
  o << "name = \"" << q.name << "\"\nsprung_mass_kg = " << q.sprung_mass << "\nunsprung_mass_kg = " << q.unsprung_mass
    << "\nsuspension_stiffness_N_per_m = " << q.suspension_stiffness
    << "\nsuspension_damping_Ns_per_m = " << q.suspension_damping << "\ntyre_stiffness_N_per_m = " << q.tyre_stiffness
    << "\ntyre_damping_Ns_per_m = " << q.tyre_damping << "\n";
  return o.str();
}

void run_quarter_car(const QuarterCarCommand& c) {
  if (!c.output.empty()) check_output_path(c.output);
  const vibration::QuarterCarParams q = vibration::load_quarter_car(c.vehicle);
  const auto undamped = vibration::undamped_frequencies_Hz(q);
  const vibration::QuarterCarModes modes = vibration::damped_modes(q);
  const std::vector<double> w = vibration::frequency_grid_rad(c.f_min, c.f_max, c.points);
  const Eigen::MatrixXcd H = vibration::quarter_car_frf(q, w);
  const auto& names = vibration::quarter_car_outputs();
  const std::array<const char*, 4> units = {"1/s^2", "1/s^2", "1", "1"};

  Summary s("quarter-car");
  s.add("vehicle", q.name);
  s.add("sprung_mass_kg", q.sprung_mass, "kg").add("unsprung_mass_kg", q.unsprung_mass, "kg");
  NamedValues peak_f, peak_a;
  for (int o = 0; o < 4; ++o) {
    Eigen::Index at = 0;
    const double a = H.row(o).cwiseAbs().maxCoeff(&at);
    peak_f.emplace_back(names[static_cast<std::size_t>(o)], w[static_cast<std::size_t>(at)] / (2.0 * std::numbers::pi));
    peak_a.emplace_back(names[static_cast<std::size_t>(o)], a);
  }
  s.add("frf_peak_frequency_Hz", peak_f, "Hz");
  s.add("frf_peak_amplitude", peak_a, "per m of road");

  std::vector<double> f(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) f[k] = w[k] / (2.0 * std::numbers::pi);
  if (c.json) {
    nlohmann::ordered_json j = to_json(s);
    j["frequencies_Hz"] = modes.natural_frequencies_Hz;
    j["damping_ratios"] = modes.damping_ratios;
    j["undamped_frequencies_Hz"] = std::vector<double>(undamped.begin(), undamped.end());
    if (c.frf_json) {
      j["frf_frequencies_Hz"] = f;
      for (int o = 0; o < 4; ++o) {
        std::vector<double> a(w.size());
        for (std::size_t k = 0; k < w.size(); ++k) a[k] = std::abs(H(o, static_cast<Eigen::Index>(k)));
        j["frf_amplitude"][names[static_cast<std::size_t>(o)]] = a;
      }
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%-6s %16s %14s %8s\n", "mode", "damped_nat_Hz", "undamped_Hz", "zeta");
    for (std::size_t k = 0; k < modes.natural_frequencies_Hz.size(); ++k)
      std::printf("%-6zu %16.3f %14.3f %8.4f\n", k + 1, modes.natural_frequencies_Hz[k], k < 2 ? undamped[k] : NAN,
                  modes.damping_ratios[k]);
    print_summary(std::cout, s, false);
  }
  if (!c.output.empty()) {
    ResultFile file(c.output, command_line(), params_toml(q));
    file.write_dataset("/quarter_car/frequencies_Hz", modes.natural_frequencies_Hz,
                       {modes.natural_frequencies_Hz.size()}, "Hz");
    file.write_dataset("/quarter_car/damping_ratios", modes.damping_ratios, {modes.damping_ratios.size()}, "1");
    file.write_dataset("/quarter_car/undamped_frequencies_Hz", std::vector<double>(undamped.begin(), undamped.end()),
                       {2}, "Hz");
    file.write_dataset("/frf/frequencies_Hz", f, {f.size()}, "Hz");
    for (int o = 0; o < 4; ++o) {
      std::vector<double> a(w.size()), ph(w.size());
      for (std::size_t k = 0; k < w.size(); ++k) {
        a[k] = std::abs(H(o, static_cast<Eigen::Index>(k)));
        ph[k] = std::arg(H(o, static_cast<Eigen::Index>(k)));
      }
      const std::string n = names[static_cast<std::size_t>(o)];
      file.write_dataset("/frf/" + n, a, {a.size()}, units[static_cast<std::size_t>(o)]);
      file.write_dataset("/frf/" + n + "_phase", ph, {ph.size()}, "rad");
    }
    file.write_summary(s);
    file.commit();
  }
}

}  // namespace

void add_quarter_car_commands(CLI::App& app) {
  auto c = std::make_shared<QuarterCarCommand>();
  auto* sub =
      app.add_subcommand("quarter-car", "Quarter-vehicle natural frequencies and road FRFs (thesis 7.5, Fig. 7.12)");
  sub->add_option("--vehicle", c->vehicle, "cev, iev, ihv (Table 7.5) or a TOML file")->capture_default_str();
  sub->add_option("--f-min", c->f_min, "lowest FRF frequency [Hz]")->capture_default_str();
  sub->add_option("--f-max", c->f_max, "highest FRF frequency [Hz]")->capture_default_str();
  grid_points(sub->add_option("--points", c->points, "number of FRF frequencies"))->capture_default_str();
  sub->add_flag("--frf", c->frf_json, "include the FRF amplitudes in the JSON");
  add_output_option(*sub, c->output, "write results to this HDF5 file");
  sub->add_flag("--json", c->json, "print the summary as JSON");
  sub->callback([c] { run_quarter_car(*c); });
}

}  // namespace hhv::cli
