#include "experiments/cli/cli.hpp"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/interruption.hpp"
#include "core/version.hpp"
#include "experiments/cli/progress_bar.hpp"

namespace hhv::cli {
namespace {

std::string g_command_line;

std::string shell_quote(const std::string& arg) {
  if (!arg.empty() && arg.find_first_of(" \t\n'\"\\$`*?[]{}()<>|&;#~") == std::string::npos) return arg;
  std::string quoted = "'";
  for (char c : arg) quoted += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// Library options (their validate() messages begin "<option> = …") and the flag that sets each:
// the one place where library terms become command-line terms.
constexpr std::pair<const char*, const char*> kFlagOfOption[] = {
    {"pressure_points", "--grid-pressure"},
    {"displacement_points", "--grid-displacement"},
    {"final_tolerance", "--final-tolerance-MPa"},
    {"shift_penalty", "--shift-penalty-g"},
    {"pressure_min", "--p-min-MPa"},
    {"pressure_max", "--p-max-MPa"},
    {"p0", "--p0-MPa"},
    {"initial_pressure", "--p0-MPa"},
    {"hysteresis_kmh", "--hysteresis-kmh"},
    {"pressure_reserve", "--pressure-reserve-MPa"},
    // controllers/mpc.hpp
    {"horizon_s", "--mpc-horizon-s"},
    {"horizon_pressure_points", "--mpc-grid-pressure"},
    {"horizon_displacement_points", "--mpc-grid-displacement"},
    {"terminal_factor", "--mpc-terminal-factor-g-per-kWh"},
    {"terminal_gain", "--mpc-terminal-gain"},
    // controllers/ecms.hpp
    {"equivalence_factor", "--ecms-factor-g-per-kWh"},
    {"adaptation_gain", "--aecms-gain"},
    {"target_pressure", "--aecms-target-MPa"},
    {"schedule", "--schedule"},
    {"pressures", "--pressures-MPa"},
    {"override", "--set"},  // core/config: a key=value override of a vehicle
    {"data_dir", "--data-dir"},  // core/data_path
    // vibration/excitation.hpp, speed_response.hpp
    {"source", "--excitation"},
    {"speed_rpm", "--speed-rpm"},
    {"speed_min_rpm", "--speed-min-rpm"},
    {"speed_max_rpm", "--speed-max-rpm"},
    {"points", "--points"},
    {"max_order", "--max-order"},
    // dp/problems/ev_problem.hpp, controllers/ev_run.hpp
    {"soc_points", "--grid-soc"},
    {"oil_volume_points", "--oil-volume-points"},
    {"split_points", "--split-points"},
    {"pressure_final_tolerance_MPa", "--pressure-tolerance-MPa"},
};

// An output file that is one of the run's inputs (the same file, by device and inode: a symlink or a
// hard link too) would be overwritten by the result: refuse it, for every command, before it runs.
void refuse_output_among_inputs(const CLI::App& command) {
  const CLI::Option* out = command.get_option_no_throw("--output");
  if (out == nullptr || out->count() == 0) return;
  const std::string output = out->as<std::string>();
  std::error_code ec;
  if (!std::filesystem::exists(output, ec)) return;
  for (const CLI::Option* o : command.get_options()) {
    if (o == out) continue;
    for (const std::string& value : o->results()) {
      if (value.empty() || !std::filesystem::is_regular_file(value, ec)) continue;
      if (std::filesystem::equivalent(value, output, ec))
        throw InputError(output + ": the output is the run's input " + o->get_name() + ": refusing to overwrite it");
    }
  }
}

// --quiet on every command that runs (the leaves of the command tree), unless it has its own.
void add_quiet_flags(CLI::App& app) {
  const auto subs = app.get_subcommands([](CLI::App*) { return true; });
  if (subs.empty() && app.get_option_no_throw("--quiet") == nullptr)
    app.add_flag_callback("--quiet", [] { set_quiet(true); }, "no progress on stderr");
  for (CLI::App* sub : subs) add_quiet_flags(*sub);
}

void install_output_checks(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    sub->parse_complete_callback([sub] { refuse_output_among_inputs(*sub); });
    install_output_checks(*sub);
  }
}

}  // namespace

const std::string& command_line() { return g_command_line; }

std::string in_flag_terms(std::string message) {
  for (const auto& [option, flag] : kFlagOfOption) {
    const std::string key = std::string(option) + " ";
    for (std::size_t at = message.find(key); at != std::string::npos; at = message.find(key, at + 1)) {
      if (at > 0 && message[at - 1] != ' ') continue;
      message.replace(at, key.size() - 1, flag);
      at += std::string(flag).size() - 1;
    }
  }
  return message;
}

int run(int argc, char** argv) {
  install_interruption_handlers();  // before any thread starts: they inherit the blocked signals
  g_command_line.clear();
  for (int i = 0; i < argc; ++i) g_command_line += (i ? " " : "") + shell_quote(argv[i]);

  CLI::App app{"hhv: design and optimal energy management of hydraulic hybrid vehicles"};
  app.set_version_flag("--version", std::string("hhv ") + kToolVersion + " (" + git_commit() + ")");
  app.require_subcommand(1);
  // commands: one line per experiments/cli/cmd_*.cpp
  add_cycle_command(app);
  add_vehicle_command(app);
  add_power_command(app);
  add_dp_command(app);
  add_maps_command(app);
  add_vibration_command(app);
  add_dp_example_command(app);
  add_simulate_command(app);
  add_compare_command(app);
  add_calibrate_rule_command(app);
  add_sweep_command(app);
  add_optimize_command(app);
  add_experiments_command(app);
  add_transient_commands(app);
  add_gearshift_command(app);
  add_shift_capability_command(app);
  add_ihv_study_command(app);
  add_reproduce_command(app);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) add_quiet_flags(*sub);
  install_output_checks(app);
  set_quiet(false);

  try {
    app.parse(argc, argv);
    // what the command printed must have reached standard output: a full disk or a closed stream
    // loses the summary, which is an error, not success
    errno = 0;
    std::cout.flush();
    if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::cerr << "hhv: error: cannot write to standard output" << (errno ? std::string(": ") + std::strerror(errno) : "")
                << "\n";
      return kExitOutput;
    }
    return kExitOk;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "hhv: error: " << e.what() << " (see hhv --help)\n";
    return kExitInput;
  } catch (const InputError& e) {
    std::cerr << "hhv: error: " << in_flag_terms(e.what()) << "\n";
    return kExitInput;
  } catch (const InfeasibleError& e) {
    std::cerr << "hhv: infeasible: " << e.what() << "\n";
    return kExitInfeasible;
  } catch (const OutputError& e) {
    std::cerr << "hhv: error: " << e.what() << "\n";
    return kExitOutput;
  } catch (const std::bad_alloc&) {
    std::cerr << "hhv: error: out of memory: the run needs more than this machine has (smaller grids, fewer "
                 "points or threads need less)\n";
    return kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "hhv: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace hhv::cli
