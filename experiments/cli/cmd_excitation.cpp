// `hhv excitation engine|hpm --speed-rpm N`: one period of the engine torque (eq 4.17–4.18) or the
// HPM torque (eq 4.19–4.21) at a steady speed, and its order spectrum by FFT (thesis Fig. 4.2,
// 4.4, 4.5). Prints the orders, the mean torque and the largest harmonic relative to it; JSON keys
// mean_torque_Nm, orders, amplitudes_Nm, max_harmonic_ratio; HDF5 /excitation and /spectrum.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/result_file.hpp"
#include "core/summary.hpp"
#include "core/vehicle_config.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/cli/vibration_options.hpp"
#include "vibration/excitation.hpp"
#include "vibration/spectrum.hpp"

namespace hhv::cli {
namespace {

struct ExcitationCommand {
  std::string source;
  double speed_rpm = 0.0;
  std::optional<double> max_order;
  ExcitationFlags excitation;
  std::string output;
  bool json = false;
};

void run_excitation(const ExcitationCommand& c) {
  if (!c.output.empty()) check_output_path(c.output);
  const VehicleConfig v = load_vehicle(c.excitation.vehicle);
  const vibration::ExcitationSource source = vibration::parse_excitation_source(c.source);
  const vibration::ExcitationSignal s =
      vibration::compute_excitation(source, c.speed_rpm, v, c.excitation.operating_point());
  const auto& sp = s.spectrum;
  const double max_order = c.max_order.value_or(vibration::default_max_order(source));
  HHV_THROW_UNLESS(std::isfinite(max_order) && max_order > 0.0, "--max-order must be > 0");
  std::vector<double> orders, amps, phases;
  for (std::size_t k = 0; k < sp.orders.size() && sp.orders[k] <= max_order + 1e-9; ++k) {
    orders.push_back(sp.orders[k]);
    amps.push_back(sp.amplitudes[k]);
    phases.push_back(sp.phases_rad[k]);
  }
  const std::size_t top = sp.largest();
  const double low = vibration::lowest_order(sp);

  Summary sum("excitation " + c.source);
  sum.add("speed_rpm", c.speed_rpm, "rpm");
  sum.add("mean_torque_Nm", sp.mean, "N*m");
  sum.add("max_harmonic_ratio", sp.max_harmonic_ratio(), "1");
  sum.add("largest_order", sp.orders[top], "1");
  sum.add("largest_amplitude_Nm", sp.amplitudes[top], "N*m");
  sum.add("largest_frequency_Hz", sp.orders[top] * c.speed_rpm / 60.0, "Hz");
  sum.add("lowest_order", low, "1");
  sum.add("lowest_frequency_Hz", low * c.speed_rpm / 60.0, "Hz");
  if (c.source == "engine") {
    sum.add("load", c.excitation.load, "1");
    sum.add("brake_torque_Nm", s.brake_torque, "N*m");
    sum.add("friction_torque_Nm", s.friction_torque, "N*m");
    sum.add("heat_per_cylinder_cycle_J", s.heat_per_cycle, "J");
    sum.add("peak_pressure_MPa", s.peak_pressure / 1e6, "MPa");
  } else {
    sum.add("operation", c.excitation.operation);
    sum.add("pressure_MPa", c.excitation.pressure_MPa, "MPa");
    sum.add("low_pressure_MPa", c.excitation.low_pressure_MPa, "MPa");
    sum.add("displacement_fraction", c.excitation.displacement, "1");
    sum.add("ideal_torque_Nm", s.ideal_torque, "N*m");
  }

  if (c.json) {
    nlohmann::ordered_json j = to_json(sum);
    j["orders"] = orders;
    j["amplitudes_Nm"] = amps;
    j["phases_rad"] = phases;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%8s %14s %10s %12s\n", "order", "amplitude_Nm", "ratio_%", "freq_Hz");
    for (std::size_t k = 0; k < orders.size(); ++k) {
      if (amps[k] < 1e-6 * sp.amplitudes[top]) continue;  // orders that cancel between cylinders/pistons
      std::printf("%8.2f %14.4f %10.4f %12.2f\n", orders[k], amps[k], 100.0 * amps[k] / std::abs(sp.mean),
                  orders[k] * c.speed_rpm / 60.0);
    }
    print_summary(std::cout, sum, false);
  }
  if (!c.output.empty()) {
    ResultFile f(c.output, command_line(), to_toml(v));
    const std::size_t n = s.torque.size();
    std::vector<double> deg(n), mpa(n);
    for (std::size_t k = 0; k < n; ++k) {
      deg[k] = s.angle_rad[k] * 180.0 / std::numbers::pi;
      mpa[k] = s.pressure[k] / 1e6;
    }
    f.write_dataset("/excitation/angle_deg", deg, {n}, "deg");
    f.write_dataset("/excitation/torque_Nm", s.torque, {n}, "N*m");
    f.write_dataset("/excitation/pressure_MPa", mpa, {n}, "MPa");
    if (c.source == "engine") {
      f.write_dataset("/excitation/gas_torque_Nm", s.gas_torque, {n}, "N*m");
      f.write_dataset("/excitation/inertia_torque_Nm", s.inertia_torque, {n}, "N*m");
    } else {
      f.write_dataset("/excitation/discharge_area_a", s.discharge_area_a, {n}, "1");
      f.write_dataset("/excitation/discharge_area_b", s.discharge_area_b, {n}, "1");
    }
    f.write_attribute("/excitation", "source", c.source);
    f.write_dataset("/spectrum/orders", sp.orders, {sp.orders.size()}, "1");
    f.write_dataset("/spectrum/amplitudes_Nm", sp.amplitudes, {sp.amplitudes.size()}, "N*m");
    f.write_dataset("/spectrum/phases_rad", sp.phases_rad, {sp.phases_rad.size()}, "rad");
    f.write_summary(sum);
    f.commit();
  }
}

}  // namespace

void add_excitation_commands(CLI::App& app) {
  auto* ex =
      app.add_subcommand("excitation", "Engine or HPM torque over one period and its order spectrum (eq 4.17-4.21)");
  ex->require_subcommand(1);
  for (const char* source : {"engine", "hpm"}) {
    auto c = std::make_shared<ExcitationCommand>();
    c->source = source;
    auto* sub = ex->add_subcommand(source, std::string(source) == "engine"
                                               ? "Four-cylinder engine torque: Wiebe combustion, eq (4.17)-(4.18)"
                                               : "Nine-piston HPM torque: per-piston pressure ODE, eq (4.19)-(4.21)");
    sub->add_option("--speed-rpm", c->speed_rpm, "shaft speed [rpm] (HPM speed = engine speed * i_h / i_g, eq 4.27)")
        ->required();
    sub->add_option("--max-order", c->max_order, "highest order listed (default 12 engine, 72 HPM)");
    c->excitation.add_to(*sub, source);
    add_output_option(*sub, c->output, "write results to this HDF5 file");
    sub->add_flag("--json", c->json, "print the summary as JSON");
    sub->callback([c] { run_excitation(*c); });
  }
}

}  // namespace hhv::cli
