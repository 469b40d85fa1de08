// `hhv simulate --strategy rule|rule-opt|ecms|aecms|mpc --vehicle phhv|original|FILE --cycle X [--mass KG]
// [--schedule economic|dynamic|dp|FILE] [--schedule-out F.csv] [-o FILE.h5] [--json]`: a practical
// strategy over a cycle in the forward simulator on the DP's plant (thesis §3.3–3.5,
// controllers/ems_case.hpp). `--schedule dp` (default) extracts the two-parameter schedule of
// Fig. 3.9 from a DP run of the same vehicle on the same cycle, as the thesis does.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "core/error.hpp"
#include "core/units.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/ems_reports.hpp"

namespace hhv::cli {
namespace {

struct SimulateCommand {
  VehicleOptions vehicle;
  CycleOptions cycle;
  OutputOptions output;
  EmsCliOptions ems;
  std::string strategy = "rule";
  std::string schedule_out;
};

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto* sc =
      app.add_subcommand("simulate", "A practical EMS in the forward simulator on the DP's plant (thesis §3.3-3.5)");
  auto cmd = std::make_shared<SimulateCommand>();
  cmd->vehicle.add_to(*sc);
  cmd->cycle.add_to(*sc);
  cmd->output.add_to(*sc);
  sc->add_option("--strategy", cmd->strategy,
                 "strategy: rule (thesis 3.3), rule-opt (its calibrated thresholds, --rule-params), ecms, aecms "
                 "(controllers/ecms.hpp), mpc (controllers/mpc.hpp)")
      ->check(CLI::IsMember(ctl::strategy_names()))
      ->capture_default_str();
  cmd->ems.add_to(*sc);
  sc->add_option("--schedule-out", cmd->schedule_out, "write the shift schedule used to this CSV file");
  sc->callback([cmd] {
    if (!cmd->output.output.empty()) check_output_path(cmd->output.output);
    if (!cmd->schedule_out.empty()) check_output_path(cmd->schedule_out);
    const VehicleConfig vehicle = cmd->vehicle.load();
    const DriveCycle cycle = cmd->cycle.load(cmd->vehicle.data_dir);
    HHV_THROW_UNLESS(cmd->schedule_out.empty() || cmd->strategy == "rule", "--schedule-out needs --strategy rule");
    const experiments::SimulateReport r =
        experiments::simulate_report(vehicle, cycle, cmd->ems.resolved(), cmd->strategy);
    if (!cmd->schedule_out.empty()) r.schedule->write_csv(cmd->schedule_out);
    if (!cmd->output.output.empty()) {
      ResultFile f(cmd->output.output, command_line(), to_toml(vehicle));
      experiments::write_simulate_report(f, r, cycle);
      f.write_summary(r.summary);
      f.commit();
    }
    print_summary(std::cout, r.summary, cmd->output.json);
  });
}

}  // namespace hhv::cli
