#include "experiments/cli/options.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/limits.hpp"
#include "core/units.hpp"
#include "experiments/cli/progress_bar.hpp"

namespace hhv::cli {

void VehicleOptions::add_to(CLI::App& command, const std::string& default_vehicle) {
  vehicle = default_vehicle;
  command.add_option("--vehicle", vehicle, "vehicle preset (phhv, original) or a TOML file")->capture_default_str();
  command.add_option("--set", overrides, "override a vehicle key, e.g. --set hpa.gas_volume_L=80 (repeatable)")
      ->take_all();
  command.add_option("--mass", mass_kg, "vehicle mass [kg] (no load 3300, half load 7000, full load 10700)");
  command.add_option("--data-dir", data_dir, "directory searched first for named cycles, vehicles and maps");
}

VehicleConfig VehicleOptions::load() const {
  std::vector<std::string> all = overrides;
  if (mass_kg) {
    HHV_THROW_UNLESS(std::isfinite(*mass_kg), "--mass must be a finite number");
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "vehicle.mass_kg=%.17g", *mass_kg);
    all.push_back(buffer);
  }
  return load_vehicle(vehicle, all, data_dir);
}

void CycleOptions::add_to(CLI::App& command) {
  command
      .add_option("--cycle", cycle, "driving cycle: nedc, ece15, eudc, a name on the data path (udds, ...) or a CSV")
      ->required();
  command.add_option("--step", step_s, "time step [s] the cycle is resampled to")->capture_default_str();
}

DriveCycle on_step(const DriveCycle& c, double step_s) {
  HHV_THROW_UNLESS(std::isfinite(step_s) && step_s > 0.0, "--step must be > 0 s");
  const auto& t = c.time_s();
  bool uniform = true;
  for (std::size_t k = 1; k < t.size() && uniform; ++k) uniform = std::abs(t[k] - t[k - 1] - step_s) < 1e-9;
  return uniform ? c : c.resampled(step_s);
}

DriveCycle CycleOptions::load(const std::string& data_dir) const {
  HHV_THROW_UNLESS(std::isfinite(step_s) && step_s > 0.0, "--step must be > 0 s");
  return on_step(load_drive_cycle(cycle, data_dir), step_s);
}

CLI::Option* limit_size(CLI::Option* option, double lo, double hi) {
  return option->check(CLI::Validator(
      [lo, hi](std::string& v) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0' || !(x >= lo && x <= hi) || x != std::floor(x))
          return "= " + v + " must be a whole number in [" + format_number(lo, 12) + ", " + format_number(hi, 12) +
                 "]";
        return std::string();
      },
      "INT", "limit"));
}

CLI::Option* grid_points(CLI::Option* option, double lo) {
  return limit_size(option, lo, static_cast<double>(kMaxGridPoints));
}

CLI::Option* thread_count(CLI::Option* option) { return limit_size(option, 0, kMaxThreads); }

CLI::Option* braking_option(CLI::App& command, BrakingConstraint& target) {
  std::map<std::string, BrakingConstraint> names;
  for (BrakingConstraint c : {BrakingConstraint::kIdeal, BrakingConstraint::kIBeta, BrakingConstraint::kRearLock})
    names[to_string(c)] = c;
  return command
      .add_option("--braking", target,
                  "what the HPM may brake: ideal (its own limits), ibeta (the rule's I/beta share, eq 3.12-3.15) or "
                  "bd (up to the rear-lock line at phi = 0.2, Fig. 3.3); the rule-based EMS keeps its own split")
      ->transform(CLI::Validator(
          [names](std::string& value) -> std::string {
            const auto it = names.find(value);
            if (it == names.end()) return "= " + value + " must be one of ideal, ibeta, bd";
            value = std::to_string(static_cast<int>(it->second));
            return "";
          },
          ""))
      ->option_text("ideal|ibeta|bd (default ideal)")
      ->default_str("ideal");
}

CLI::Option* add_output_option(CLI::App& command, std::string& target, const std::string& description) {
  return command.add_option("-o,--output", target, description)
      ->check(CLI::Validator([](std::string& v) { return v.empty() ? std::string("must not be empty") : std::string(); },
                             "FILE", "non-empty"));
}

void OutputOptions::add_to(CLI::App& command, bool output_required) {
  auto* o = add_output_option(command, output, "write results to this HDF5 file");
  if (output_required) o->required();
  command.add_flag("--json", json, "print the summary as JSON");
}

void EmsCliOptions::add_to(CLI::App& command) {
  braking_option(command, ems.plant.braking);
  command
      .add_option("--schedule", ems.rule.schedule,
                  "shift schedule of the rule-based EMS: economic, dynamic, dp (extracted from a DP run of the same "
                  "vehicle and cycle) or a CSV file")
      ->capture_default_str();
  command.add_option("--hysteresis-kmh", ems.rule.hysteresis_kmh, "upshift - downshift speed offset [km/h]")
      ->capture_default_str();
  command
      .add_option("--pressure-reserve-MPa", reserve_MPa,
                  "HPA pressure above its minimum the rule keeps for steps the engine alone cannot follow [MPa]")
      ->capture_default_str();
  command
      .add_option("--rule-params", ems.rule.calibrated_file,
                  "the frozen thresholds of rule-opt: a name on the data path (data/ems/NAME.toml) or a TOML file "
                  "written by hhv calibrate-rule")
      ->capture_default_str();
  command.add_option("--p0-MPa", p0_MPa, "initial HPA pressure [MPa] (default hpa.pressure_initial_MPa, 30)");
  command.add_flag("--cap-demand", ems.plant.cap_demand,
                   "lower the acceleration of steps beyond the engine's capability (as hhv dp --cap-demand)");
  grid_points(command.add_option("--grid-pressure", ems.problem.pressure_points, "DP pressure grid"))->capture_default_str();
  grid_points(command.add_option("--grid-displacement", ems.problem.displacement_points, "DP displacement grid (odd)"), 3)
      ->capture_default_str();
  thread_count(command.add_option("--threads", ems.threads, "OpenMP threads of the DP (0 = OpenMP default)"))
      ->capture_default_str();
  command
      .add_option("--ecms-factor-g-per-kWh", ecms_factor_g_per_kWh,
                  "ECMS equivalence factor: fuel worth of 1 kWh of HPA energy [g/kWh] (0: 0.85 x the engine's best BSFC)")
      ->capture_default_str();
  command.add_option("--aecms-gain", ems.ecms.adaptation_gain, "A-ECMS feedback gain on the HPA energy error")
      ->capture_default_str();
  command.add_option("--ecms-shift-penalty-g", ecms_shift_penalty_g, "ECMS cost of a gear change [g]")
      ->capture_default_str();
  command
      .add_option("--aecms-target-MPa", aecms_target_MPa,
                  "A-ECMS reference pressure P_ref of its HPA energy target [MPa] (0: where the HPA holds 0.276 of its usable "
                  "energy, 22 MPa on the default HPA)")
      ->capture_default_str();
  command.add_option("--mpc-horizon-s", ems.mpc.horizon_s, "MPC preview of the cycle [s]")->capture_default_str();
  grid_points(command.add_option("--mpc-grid-pressure", ems.mpc.horizon_pressure_points, "MPC sub-DP pressure grid"))
      ->capture_default_str();
  grid_points(command.add_option("--mpc-grid-displacement", ems.mpc.horizon_displacement_points,
                                 "MPC sub-DP displacement grid (odd)"),
              3)
      ->capture_default_str();
  command
      .add_option("--mpc-terminal-factor-g-per-kWh", mpc_terminal_factor_g_per_kWh,
                  "MPC worth of HPA energy at the horizon's end [g/kWh] (0: as --ecms-factor-g-per-kWh's default)")
      ->capture_default_str();
  command
      .add_option("--mpc-terminal-gain", ems.mpc.terminal_gain,
                  "MPC terminal valuation's gain on the HPA energy error (0: linear; as --aecms-gain)")
      ->capture_default_str();
}

ctl::EmsOptions EmsCliOptions::resolved() const {
  ctl::EmsOptions o = ems;
  if (p0_MPa) o.p0 = units::MPa_to_Pa(*p0_MPa);
  o.rule.parameters.pressure_reserve = units::MPa_to_Pa(reserve_MPa);
  o.ecms.equivalence_factor = ecms_factor_g_per_kWh * units::kGramPerKWhToKgPerJ;
  o.ecms.shift_penalty = ecms_shift_penalty_g * 1e-3;
  o.ecms.target_pressure = units::MPa_to_Pa(aecms_target_MPa);
  o.mpc.terminal_factor = mpc_terminal_factor_g_per_kWh * units::kGramPerKWhToKgPerJ;
  // the strategies' options before any run (each strategy checks its own again when made)
  o.rule.validate();
  o.ecms.validate();
  o.mpc.validate();
  auto bar = std::make_shared<ProgressBar>("hhv dp");
  o.dp_progress = [bar](std::size_t done, std::size_t total) { bar->update(done, total); };
  return o;
}

void DpCliOptions::add_to(CLI::App& dp) {
  dp.add_option("--p0-MPa", p0_MPa, "initial HPA pressure [MPa] (default hpa.pressure_initial_MPa, 30)");
  dp.add_option("--p-min-MPa", pmin_MPa, "lower end of the pressure grid [MPa] (default hpa.pressure_min_MPa)");
  dp.add_option("--p-max-MPa", pmax_MPa, "upper end of the pressure grid [MPa] (default hpa.pressure_max_MPa)");
  grid_points(dp.add_option("--grid-pressure", ems.problem.pressure_points, "pressure grid points"))
      ->capture_default_str();
  grid_points(dp.add_option("--grid-displacement", ems.problem.displacement_points,
                            "HPM displacement grid points on [-1, 1] (odd: the grid holds x = 0)"),
              3)
      ->capture_default_str();
  thread_count(dp.add_option("--threads", ems.threads, "OpenMP threads (0 = OpenMP default)"))->capture_default_str();
  dp.add_option("--final-tolerance-MPa", final_tolerance_MPa, "final pressure window [p0, p0 + this] [MPa]")
      ->capture_default_str();
  braking_option(dp, ems.plant.braking);
  dp.add_flag("--cap-demand", ems.plant.cap_demand,
              "lower the acceleration of steps beyond the powertrain's capability instead of exit 3");
  dp.add_option("--engine-stop", engine_stop,
                "engine while declutched and at standstill: start-stop (off) or idle; default start-stop for "
                "the PHHV, idle for the original vehicle")
      ->check(CLI::IsMember({"start-stop", "idle"}));
  dp.add_option("--shift-penalty-g", shift_penalty_g,
                "fuel-equivalent cost of one change between coupled gears [g], on top of its rotating energy")
      ->capture_default_str();
  dp.add_flag("--save-cost-to-go", save_cost_to_go, "store the cost-to-go J_k(P) in the result file");
}

ctl::EmsOptions DpCliOptions::resolved() const {
  HHV_THROW_UNLESS(engine_stop.empty() || engine_stop == "start-stop" || engine_stop == "idle",
                   "--engine-stop = '" + engine_stop + "' must be start-stop or idle");
  ctl::EmsOptions o = ems;
  if (p0_MPa) o.p0 = units::MPa_to_Pa(*p0_MPa);
  if (pmin_MPa) o.plant.pressure_min = units::MPa_to_Pa(*pmin_MPa);
  if (pmax_MPa) o.plant.pressure_max = units::MPa_to_Pa(*pmax_MPa);
  if (!engine_stop.empty())
    o.plant.engine_stop = engine_stop == "idle" ? plant::EngineStopPolicy::Idle : plant::EngineStopPolicy::StartStop;
  o.problem.final_tolerance = units::MPa_to_Pa(final_tolerance_MPa);
  o.problem.shift_penalty = shift_penalty_g * 1e-3;
  o.keep_cost_to_go = save_cost_to_go;
  auto bar = std::make_shared<ProgressBar>("hhv dp");
  o.dp_progress = [bar](std::size_t done, std::size_t total) { bar->update(done, total); };
  return o;
}

}  // namespace hhv::cli
