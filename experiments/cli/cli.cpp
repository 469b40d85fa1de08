#include "experiments/cli/cli.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "core/error.hpp"
#include "core/version.hpp"

namespace hhv::cli {
namespace {

std::string g_command_line;

std::string shell_quote(const std::string& arg) {
  if (!arg.empty() && arg.find_first_of(" \t\n'\"\\$`*?[]{}()<>|&;#~") == std::string::npos) return arg;
  std::string quoted = "'";
  for (char c : arg) quoted += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

const std::string& command_line() { return g_command_line; }

int run(int argc, char** argv) {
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
  add_sweep_command(app);
  add_optimize_command(app);

  try {
    app.parse(argc, argv);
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
    std::cerr << "hhv: error: " << e.what() << "\n";
    return kExitInput;
  } catch (const InfeasibleError& e) {
    std::cerr << "hhv: infeasible: " << e.what() << "\n";
    return kExitInfeasible;
  } catch (const std::exception& e) {
    std::cerr << "hhv: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace hhv::cli
