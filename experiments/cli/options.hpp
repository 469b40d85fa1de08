// Command-line options shared by the commands that run a vehicle over a cycle: which vehicle
// (preset, file, --set overrides, --mass), which cycle, where data is found, and where results go.
// One definition so that every command spells and documents them the same way.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "controllers/ems_case.hpp"
#include "core/drive_cycle.hpp"
#include "core/units.hpp"
#include "core/vehicle_config.hpp"

namespace CLI {
class App;
class Option;
}

namespace hhv::cli {

struct VehicleOptions {
  std::string vehicle = "phhv";
  std::vector<std::string> overrides;  // --set section.key=value
  std::optional<double> mass_kg;
  std::string data_dir;

  /// Adds --vehicle, --set, --mass and --data-dir to a command.
  void add_to(CLI::App& command, const std::string& default_vehicle = "phhv");
  /// The resolved vehicle (--mass is applied as the override vehicle.mass_kg, last).
  VehicleConfig load() const;
};

struct CycleOptions {
  std::string cycle;
  double step_s = 1.0;

  /// Adds --cycle (required) and --step.
  void add_to(CLI::App& command);
  /// The cycle resampled to the step (a 1 Hz cycle at the default step is left as it is).
  DriveCycle load(const std::string& data_dir) const;
};

/// The cycle on a fixed step: resampled (DriveCycle::resampled) unless every sample is already
/// `step_s` apart (most cycles are 1 Hz). @throws InputError for a step that is not > 0.
DriveCycle on_step(const DriveCycle& cycle, double step_s);

/// The check of a size flag against hhv's limits (core/limits.hpp): a whole number in [lo, hi],
/// parsed as a number first, so "-5" or "1e30" is refused with the range, not wrapped or allocated.
CLI::Option* limit_size(CLI::Option* option, double lo, double hi);
/// A grid's point count in [lo, kMaxGridPoints].
CLI::Option* grid_points(CLI::Option* option, double lo = 2);
/// A thread count in [0, kMaxThreads] (0: all cores).
CLI::Option* thread_count(CLI::Option* option);
/// --braking ideal|ibeta|bd: the plant's braking constraint (core/regen_braking.hpp) into `target`.
CLI::Option* braking_option(CLI::App& command, BrakingConstraint& target);

/// Adds `-o,--output` (an HDF5 result file) bound to `target`; an empty value is refused (exit 2), as
/// `-o ''` would otherwise mean "no output" without a word.
CLI::Option* add_output_option(CLI::App& command, std::string& target, const std::string& description);

struct OutputOptions {
  std::string output;  // -o FILE.h5; empty for none
  bool json = false;

  void add_to(CLI::App& command, bool output_required = false);
};

/// The DP and rule-based EMS options of `simulate` and `compare` (controllers/ems_case.hpp).
struct EmsCliOptions {
  ctl::EmsOptions ems;
  std::optional<double> p0_MPa;
  double reserve_MPa = units::Pa_to_MPa(ctl::RuleParameters{}.pressure_reserve);
  double ecms_factor_g_per_kWh = 0.0;  // --ecms-factor-g-per-kWh (0: the strategy's default)
  double ecms_shift_penalty_g = 0.0;   // --ecms-shift-penalty-g
  double aecms_target_MPa = 0.0;       // --aecms-target-MPa (0: EcmsOptions::target_energy_share)
  double mpc_terminal_factor_g_per_kWh = 0.0;  // --mpc-terminal-factor-g-per-kWh (0: the ECMS's s0)

  /// Adds --braking, --schedule, --hysteresis-kmh, --pressure-reserve-MPa, --rule-params, --p0-MPa, --cap-demand,
  /// --grid-pressure, --grid-displacement, --threads, the ECMS options --ecms-factor-g-per-kWh,
  /// --aecms-gain, --ecms-shift-penalty-g, --aecms-target-MPa and the MPC's --mpc-horizon-s, --mpc-grid-pressure,
  /// --mpc-grid-displacement, --mpc-terminal-factor-g-per-kWh, --mpc-terminal-gain.
  void add_to(CLI::App& command);
  /// The options in SI units, with a DP progress bar on stderr.
  ctl::EmsOptions resolved() const;
};

/// The options of `hhv dp` (controllers/ems_case.hpp), in the flags' units.
struct DpCliOptions {
  ctl::EmsOptions ems;  // grids, threads, cap_demand (SI; the rest is set by resolved())
  std::optional<double> p0_MPa, pmin_MPa, pmax_MPa;
  double final_tolerance_MPa = units::Pa_to_MPa(dp::VehicleProblemOptions{}.final_tolerance);
  double shift_penalty_g = dp::VehicleProblemOptions{}.shift_penalty * 1e3;
  bool save_cost_to_go = false;
  std::string engine_stop;  // "", "start-stop" or "idle"; "" = the vehicle kind's default

  /// Adds --p0-MPa, --p-min-MPa, --p-max-MPa, --grid-pressure, --grid-displacement, --threads,
  /// --final-tolerance-MPa, --cap-demand, --engine-stop, --shift-penalty-g, --save-cost-to-go.
  void add_to(CLI::App& command);
  /// The options in SI units, with a DP progress bar on stderr.
  /// @throws InputError for an unknown engine stop.
  ctl::EmsOptions resolved() const;
};

}  // namespace hhv::cli
