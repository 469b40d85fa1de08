// Options shared by the driveline-vibration commands (experiments/cli/cmd_vibration.cpp,
// cmd_excitation.cpp, cmd_quarter_car.cpp): which network in which state, and which excitation
// source at which operating point. All of chapter 4 and §7.5 registers through
// add_vibration_command() (cli.hpp), which calls the add_*_commands below.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/vehicle_config.hpp"
#include "vibration/network.hpp"
#include "vibration/spectrum.hpp"

namespace CLI {
class App;
}

namespace hhv::cli {

/// --model, --mode, --gear, --mass, --hpm-clutch-stiffness, --all-parts.
struct ModelOptions {
  std::string model = "phhv6";
  std::string mode;
  std::optional<int> gear;
  std::optional<double> mass_kg;
  std::optional<double> hpm_clutch_stiffness;
  bool all_parts = false;

  void add_to(CLI::App& command);
  vibration::Network network() const;
  /// The part connected to the vehicle node unless --all-parts.
  vibration::System system(const vibration::Network& network) const;
};

/// Which source excites, and its operating point: --vehicle (engine and HPM parameters), --load,
/// --pressure-MPa, --low-pressure-MPa, --displacement, --operation.
struct ExcitationOptions {
  std::string vehicle = "phhv";
  double load = 1.0;
  double pressure_MPa = 30.0;
  double low_pressure_MPa = 1.0;
  double displacement = 1.0;
  std::string operation = "motor";

  /// Adds the options of `source` ("engine", "hpm", or "" for both).
  void add_to(CLI::App& command, const std::string& source = {});
};

/// One period of a source's torque and its order spectrum at a shaft speed.
struct ExcitationSignal {
  std::string source;                       // "engine" | "hpm"
  double speed_rpm = 0.0;                   // of the source's own shaft
  double revolutions_per_period = 1.0;      // 2 for the four-stroke engine
  std::vector<double> angle_rad;            // crank angle ζ (engine) or shaft angle θ (HPM)
  std::vector<double> torque;               // N·m
  std::vector<double> pressure;             // Pa: cylinder 1 / piston 0
  vibration::OrderSpectrum spectrum;
  // engine only
  std::vector<double> gas_torque, inertia_torque;
  double brake_torque = 0.0, friction_torque = 0.0, heat_per_cycle = 0.0, peak_pressure = 0.0;
  // HPM only
  std::vector<double> discharge_area_a, discharge_area_b;
  double ideal_torque = 0.0;
};

/// Computes the excitation of `source` ("engine" or "hpm") at `speed_rpm`; `fine` uses the
/// default integration steps (the `excitation` command), otherwise coarser ones for speed sweeps
/// (HPM 0.05° instead of 0.01°). @throws InputError.
ExcitationSignal compute_excitation(const std::string& source, double speed_rpm, const ExcitationOptions& options,
                                    const VehicleConfig& vehicle, bool fine = true);

/// The lowest order whose amplitude is at least 1e-3 of the largest (orders below cancel between
/// cylinders or pistons), or 0 if there is none.
double lowest_order(const vibration::OrderSpectrum& spectrum);

void add_excitation_commands(CLI::App& app);   // experiments/cli/cmd_excitation.cpp
void add_quarter_car_commands(CLI::App& app);  // experiments/cli/cmd_quarter_car.cpp

}  // namespace hhv::cli
