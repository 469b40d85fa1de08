// The `hhv` command line. Each command lives in its own file (experiments/cli/cmd_<name>.cpp) and
// registers itself through one add_*_command function listed in cli.cpp; run() maps errors to the
// exit codes of core/error.hpp and prints them as one line on stderr.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace hhv::cli {

/// The command line as typed, quoted for a shell; stored in every result file.
const std::string& command_line();

// One registration function per command file (experiments/cli/cmd_*.cpp), called by run().
void add_cycle_command(CLI::App& app);             // experiments/cli/cmd_cycle.cpp
void add_vehicle_command(CLI::App& app);           // experiments/cli/cmd_vehicle.cpp
void add_power_command(CLI::App& app);             // experiments/cli/cmd_power.cpp
void add_dp_command(CLI::App& app);                // experiments/cli/cmd_dp.cpp
void add_maps_command(CLI::App& app);              // experiments/cli/cmd_maps.cpp
void add_vibration_command(CLI::App& app);         // experiments/cli/cmd_vibration.cpp
void add_dp_example_command(CLI::App& app);        // experiments/cli/cmd_dp_example.cpp
void add_simulate_command(CLI::App& app);          // experiments/cli/cmd_simulate.cpp
void add_compare_command(CLI::App& app);           // experiments/cli/cmd_compare.cpp
void add_calibrate_rule_command(CLI::App& app);    // experiments/cli/cmd_calibrate_rule.cpp
void add_sweep_command(CLI::App& app);             // experiments/cli/cmd_sweep.cpp
void add_optimize_command(CLI::App& app);          // experiments/cli/cmd_optimize.cpp
void add_experiments_command(CLI::App& app);       // experiments/cli/cmd_experiments.cpp
void add_transient_commands(CLI::App& app);        // experiments/cli/cmd_transient.cpp
void add_gearshift_command(CLI::App& app);         // experiments/cli/cmd_gearshift.cpp
void add_shift_capability_command(CLI::App& app);  // experiments/cli/cmd_shift_capability.cpp
void add_ihv_study_command(CLI::App& app);         // experiments/cli/cmd_ihv_study.cpp
void add_reproduce_command(CLI::App& app);         // experiments/cli/cmd_reproduce.cpp

/// The message with every library option named as its flag ("pressure_points = 1 must be >= 2" →
/// "--grid-pressure = 1 must be >= 2"). A name counts at the start or after a space, followed by " ".
std::string in_flag_terms(std::string message);

/// Parses argv, runs the chosen command and returns the process exit code.
int run(int argc, char** argv);

}  // namespace hhv::cli
