// `hhv dp --vehicle phhv|original|FILE --cycle NAME|FILE [--mass KG] [--p0-MPa 30]
// [--grid-pressure N] [--grid-displacement N] [--threads N] [--save-cost-to-go]
// [--compare-with VEHICLE] [-o FILE.h5] [--json]`: the global-optimal fuel of thesis §3.2
// (eq 3.1–3.5, Fig. 3.1–3.2): ctl::solve_dp (controllers/ems_case.hpp) over the vehicle plant,
// reported through the one run evaluation (controllers/run_evaluation.hpp) plus the DP engine's own
// figures (evaluations, threads, memory, grid, final window).
//
// Final state (PHHV): a hard window [p0, p0 + final tolerance] on the final HPA pressure with the
// engine's boundary-line method (no penalty γ to tune; the window's lower edge keeps the cycle from
// running on stored energy; dp::VehicleProblem::final_window).
// With --compare-with the same cycle is solved for a second vehicle (same --mass and data dir, no
// --set), both runs go to the one result file (the second under /compare/series) and a table of
// fuel, L/100 km and reduction is printed.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "core/result_file.hpp"
#include "core/units.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/ems_reports.hpp"

namespace hhv::cli {
namespace {

struct DpCommand {
  VehicleOptions vehicle;
  CycleOptions cycle;
  OutputOptions output;
  DpCliOptions dp;
  std::string compare_with;
};

struct Solved {
  experiments::DpReport report;
  double fuel_g = 0, l_per_100km = 0;
};

Solved solve(const DpCommand& cmd, const VehicleConfig& vehicle, const DriveCycle& cycle) {
  Solved s{experiments::dp_report(vehicle, cycle, cmd.dp.resolved())};
  const ctl::RunMetrics& m = s.report.run.metrics;
  s.fuel_g = m.fuel * 1e3;
  s.l_per_100km = units::fuel_L_per_100km(m.fuel_corrected, m.distance);
  return s;
}

}  // namespace

void add_dp_command(CLI::App& app) {
  auto* dp = app.add_subcommand("dp", "Global-optimal fuel by dynamic programming (thesis §3.2, eq 3.1-3.5)");
  auto cmd = std::make_shared<DpCommand>();
  cmd->vehicle.add_to(*dp);
  cmd->cycle.add_to(*dp);
  cmd->output.add_to(*dp);
  cmd->dp.add_to(*dp);
  dp->add_option("--compare-with", cmd->compare_with,
                 "also solve this vehicle (preset or file, same --mass) and print a fuel table");
  dp->callback([cmd] {
    if (!cmd->output.output.empty()) check_output_path(cmd->output.output);
    const VehicleConfig vehicle = cmd->vehicle.load();
    const DriveCycle cycle = cmd->cycle.load(cmd->vehicle.data_dir);
    std::optional<VehicleConfig> other;
    if (!cmd->compare_with.empty()) {
      VehicleOptions o;
      o.vehicle = cmd->compare_with;
      o.mass_kg = cmd->vehicle.mass_kg ? cmd->vehicle.mass_kg : std::optional<double>(vehicle.vehicle.mass);
      o.data_dir = cmd->vehicle.data_dir;
      other = o.load();
    }
    const Solved run = solve(*cmd, vehicle, cycle);
    std::optional<Solved> run2;
    if (other) run2 = solve(*cmd, *other, cycle);
    if (!cmd->output.output.empty()) {
      ResultFile f(cmd->output.output, command_line(), to_toml(vehicle));
      experiments::write_dp_report(f, run.report, cycle, "");
      if (run2) {
        experiments::write_dp_report(f, run2->report, cycle, "/compare");
        f.write_attribute("/compare", "config_toml", to_toml(*other));
      }
      f.write_summary(run.report.summary);
      f.commit();
    }
    if (run2 && cmd->output.json) {  // one JSON document: both runs and the reduction
      nlohmann::ordered_json j;
      j["vehicle"] = to_json(run.report.summary);
      j["compare_with"] = to_json(run2->report.summary);
      j["reduction"] = 1.0 - run.fuel_g / run2->fuel_g;  // fraction of the compared vehicle's fuel
      std::cout << j.dump(2) << "\n";
      return;
    }
    print_summary(std::cout, run.report.summary, cmd->output.json);
    if (run2) {
      print_summary(std::cout, run2->report.summary, cmd->output.json);
      {
        std::cout.flush();
        std::printf("\n%-12s %10s %12s %12s\n", "vehicle", "fuel_g", "L/100km", "reduction_%");
        std::printf("%-12s %10.1f %12.2f %12s\n", other->name.c_str(), run2->fuel_g, run2->l_per_100km, "-");
        std::printf("%-12s %10.1f %12.2f %12.1f\n", vehicle.name.c_str(), run.fuel_g, run.l_per_100km,
                    100.0 * (1.0 - run.fuel_g / run2->fuel_g));
        std::fflush(stdout);
      }
    }
  });
}

}  // namespace hhv::cli
