// Options shared by the driveline-vibration commands (experiments/cli/cmd_vibration.cpp,
// cmd_excitation.cpp, cmd_quarter_car.cpp): which network in which state, and which excitation
// source at which operating point. All of chapter 4 and §7.5 registers through
// add_vibration_command() (cli.hpp), which calls the add_*_commands below.
#pragma once

#include <optional>
#include <string>

#include "vibration/excitation.hpp"
#include "vibration/network.hpp"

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
struct ExcitationFlags {
  std::string vehicle = "phhv";
  double load = 1.0;
  double pressure_MPa = 30.0;
  double low_pressure_MPa = 1.0;
  double displacement = 1.0;
  std::string operation = "motor";

  /// Adds the options of `source` ("engine", "hpm", or "" for both).
  void add_to(CLI::App& command, const std::string& source = {});
  /// The operating point in the library's terms (SI).
  vibration::ExcitationOptions operating_point() const;
};


void add_excitation_commands(CLI::App& app);   // experiments/cli/cmd_excitation.cpp
void add_quarter_car_commands(CLI::App& app);  // experiments/cli/cmd_quarter_car.cpp

}  // namespace hhv::cli
