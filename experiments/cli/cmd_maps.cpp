// `hhv maps --vehicle phhv -o maps.h5 [--json]`: exports the component maps a vehicle's models
// use, so they can be inspected and plotted (tools/plot_maps.py): the engine's max-torque and
// drag curves and fuel-rate/BSFC table (speed × torque), and the HPM's overall, mechanical and
// volumetric efficiency as 3-D tables (displacement fraction × Δp × speed, the data behind
// thesis Fig. 2.7).
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <memory>

#include "core/engine.hpp"
#include "core/hpm.hpp"
#include "core/result_file.hpp"
#include "core/units.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"

namespace hhv::cli {
namespace {

struct MapsCommand {
  VehicleOptions vehicle;
  OutputOptions output;
};

std::vector<double> scaled(const std::vector<double>& v, double factor) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] * factor;
  return out;
}

void write_engine(ResultFile& file, const EngineModel& engine) {
  const auto& fuel = engine.fuel_table();
  const auto& speeds = fuel.axis(0).points();
  const auto& torques = fuel.axis(1).points();
  file.write_dataset("/engine/speed_rpm", scaled(speeds, 1.0 / units::kRpmToRadPerS), {speeds.size()}, "rpm");
  file.write_dataset("/engine/torque_Nm", torques, {torques.size()}, "N*m");
  file.write_dataset("/engine/fuel_g_per_s", scaled(fuel.values(), 1e3), {speeds.size(), torques.size()}, "g/s");
  std::vector<double> bsfc(fuel.values().size()), max_torque(speeds.size()), drag(speeds.size());
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    max_torque[i] = engine.max_torque(speeds[i]);
    drag[i] = engine.drag_torque(speeds[i]);
    for (std::size_t j = 0; j < torques.size(); ++j) {
      // BSFC only inside the full-load envelope and for positive power; NaN marks "not an operating point".
      const bool inside = torques[j] > 0.0 && torques[j] <= max_torque[i] + 1e-9;
      bsfc[i * torques.size() + j] = inside ? engine.bsfc_g_per_kWh(speeds[i], torques[j]) : std::nan("");
    }
  }
  file.write_dataset("/engine/bsfc_g_per_kWh", bsfc, {speeds.size(), torques.size()}, "g/kWh");
  file.write_dataset("/engine/max_torque_Nm", max_torque, {speeds.size()}, "N*m");
  file.write_dataset("/engine/drag_torque_Nm", drag, {speeds.size()}, "N*m");
}

void write_hpm(ResultFile& file, const Hpm& hpm) {
  const char* names[] = {"overall", "mechanical", "volumetric"};
  const HpmEfficiency kinds[] = {HpmEfficiency::Overall, HpmEfficiency::Mechanical, HpmEfficiency::Volumetric};
  for (int i = 0; i < 3; ++i) {
    const Table3 t = hpm.efficiency_table(kinds[i]);
    if (i == 0) {
      const auto& x = t.axis(0).points();
      const auto& dp = t.axis(1).points();
      const auto& w = t.axis(2).points();
      file.write_dataset("/hpm/displacement_fraction", x, {x.size()}, "1");
      file.write_dataset("/hpm/pressure_difference_MPa", scaled(dp, 1.0 / units::kMPa), {dp.size()}, "MPa");
      file.write_dataset("/hpm/speed_rpm", scaled(w, 1.0 / units::kRpmToRadPerS), {w.size()}, "rpm");
    }
    file.write_dataset(std::string("/hpm/efficiency_") + names[i], t.values(),
                       {t.axis(0).size(), t.axis(1).size(), t.axis(2).size()}, "1");
  }
}

}  // namespace

void add_maps_command(CLI::App& app) {
  auto* maps = app.add_subcommand("maps", "Export a vehicle's engine map and HPM efficiency tables (Fig. 2.4, 2.7)");
  auto command = std::make_shared<MapsCommand>();
  command->vehicle.add_to(*maps);
  command->output.add_to(*maps, /*output_required=*/true);
  maps->callback([command] {
    check_output_path(command->output.output);
    const VehicleConfig vehicle = command->vehicle.load();
    const EngineModel engine(vehicle.engine);
    ResultFile file(command->output.output, command_line(), to_toml(vehicle));
    write_engine(file, engine);
    Summary summary("maps");
    summary.add("vehicle", vehicle.name)
        .add("engine_peak_torque_Nm", engine.peak_torque(), "N*m")
        .add("engine_rated_power_kW", engine.rated_power() / units::kKW, "kW");
    if (vehicle.has_hydraulics()) {
      const Hpm hpm(vehicle.hpm);
      write_hpm(file, hpm);
      summary.add("hpm_nominal_torque_Nm", vehicle.hpm.torque_nominal(), "N*m");
    }
    file.write_summary(summary);
    file.commit();
    print_summary(std::cout, summary, command->output.json);
  });
}

}  // namespace hhv::cli
