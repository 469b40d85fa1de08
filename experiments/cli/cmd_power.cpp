// `hhv power --vehicle phhv --cycle NAME|FILE [--mass 7000] [-o FILE.h5] [--json]`: the power
// analysis of thesis §2.3.1 (Fig. 2.6), design/power_analysis.hpp.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "core/hpm.hpp"
#include "core/result_file.hpp"
#include "core/units.hpp"
#include "design/power_analysis.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"

namespace hhv::cli {
namespace {

struct PowerCommand {
  VehicleOptions vehicle;
  CycleOptions cycle;
  OutputOptions output;
  double threshold_kW = 100.0;
};

void write_power_result(const std::string& path, const std::string& config_toml, const PowerAnalysis& r,
                        const Summary& summary) {
  ResultFile file(path, command_line(), config_toml);
  std::vector<double> speed_kmh(r.speed_mps.size()), hpm_rpm(r.hpm_speed_rad_per_s.size()),
      power_kW(r.wheel_power_W.size());
  for (std::size_t k = 0; k < speed_kmh.size(); ++k) {
    speed_kmh[k] = units::mps_to_kmh(r.speed_mps[k]);
    hpm_rpm[k] = units::rad_per_s_to_rpm(r.hpm_speed_rad_per_s[k]);
    power_kW[k] = r.wheel_power_W[k] / units::kKW;
  }
  file.write_series("time_s", r.time_s, "s");
  file.write_series("speed_kmh", speed_kmh, "km/h");
  file.write_series("accel_mps2", r.accel_mps2, "m/s^2");
  file.write_series("wheel_force_N", r.wheel_force_N, "N");
  file.write_series("wheel_torque_Nm", r.wheel_torque_Nm, "N*m");
  file.write_series("wheel_power_kW", power_kW, "kW");
  file.write_series("driveshaft_torque_Nm", r.driveshaft_torque_Nm, "N*m");
  file.write_series("hpm_torque_Nm", r.hpm_torque_Nm, "N*m");
  file.write_series("hpm_speed_rpm", hpm_rpm, "rpm");
  file.write_summary(summary);
  file.commit();
}

}  // namespace

void add_power_command(CLI::App& app) {
  auto* power = app.add_subcommand("power", "Power analysis of a vehicle over a cycle (thesis §2.3.1, Fig. 2.6)");
  auto command = std::make_shared<PowerCommand>();
  command->vehicle.add_to(*power);
  command->cycle.add_to(*power);
  command->output.add_to(*power);
  power->add_option("--threshold-kW", command->threshold_kW, "report the share of driving time above this power")
      ->capture_default_str();
  power->callback([command] {
    if (!command->output.output.empty()) check_output_path(command->output.output);
    const VehicleConfig vehicle = command->vehicle.load();
    const DriveCycle cycle = command->cycle.load(command->vehicle.data_dir);
    PowerAnalysisOptions options;
    options.power_threshold_W = command->threshold_kW * units::kKW;
    // What the HPM can give at the HPA's minimum pressure, the case §2.3.2 sizes it for.
    if (vehicle.has_hydraulics())
      options.hpm_max_torque_Nm =
          Hpm(vehicle.hpm).torque_ideal(1.0, vehicle.hpa.pressure_min - vehicle.lpa.pressure_precharge);
    const PowerAnalysis result = analyse_power(vehicle, cycle, options);
    Summary summary = result.summary(options);
    summary.add("vehicle", vehicle.name).add("cycle", cycle.name()).add("mass_kg", vehicle.vehicle.mass, "kg");
    if (!command->output.output.empty()) write_power_result(command->output.output, to_toml(vehicle), result, summary);
    print_summary(std::cout, summary, command->output.json);
  });
}

}  // namespace hhv::cli
