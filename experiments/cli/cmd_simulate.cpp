// `hhv simulate --strategy rule|ecms|aecms|mpc --vehicle phhv|original|FILE --cycle X [--mass KG]
// [--schedule economic|dynamic|dp|FILE] [--schedule-out F.csv] [-o FILE.h5] [--json]`: a practical
// strategy over a cycle in the forward simulator on the DP's plant (thesis §3.3–3.5,
// controllers/ems_case.hpp). `--schedule dp` (default) extracts the two-parameter schedule of
// Fig. 3.9 from a DP run of the same vehicle on the same cycle, as the thesis does.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <optional>

#include "core/error.hpp"
#include "core/units.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/run_output.hpp"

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
  sc->add_option("--strategy", cmd->strategy, "strategy: rule (thesis 3.3), ecms, aecms (controllers/ecms.hpp), mpc (controllers/mpc.hpp)")
      ->check(CLI::IsMember(ctl::strategy_names()))
      ->capture_default_str();
  cmd->ems.add_to(*sc);
  sc->add_option("--schedule-out", cmd->schedule_out, "write the shift schedule used to this CSV file");
  sc->callback([cmd] {
    if (!cmd->output.output.empty()) check_output_path(cmd->output.output);
    if (!cmd->schedule_out.empty()) check_output_path(cmd->schedule_out);
    const ctl::EmsOptions ems = cmd->ems.resolved();
    const VehicleConfig vehicle = cmd->vehicle.load();
    const DriveCycle cycle = cmd->cycle.load(cmd->vehicle.data_dir);
    ctl::EmsCase c(vehicle, cycle, ems);
    std::optional<ctl::ShiftSchedule> schedule;  // the rule's; the ECMS choose their gears themselves
    if (cmd->strategy == "rule") {
      std::optional<ctl::EvaluatedRun> dp_run;
      if (ctl::schedule_needs_dp(ems)) dp_run = require_completed(ctl::solve_dp(c, ems));
      schedule = ctl::make_schedule(c, ems, dp_run ? &*dp_run : nullptr);
    }
    HHV_THROW_UNLESS(cmd->schedule_out.empty() || schedule, "--schedule-out needs --strategy rule");
    const ctl::EvaluatedRun r =
        require_completed(ctl::simulate_strategy(c, ems, cmd->strategy, schedule ? &*schedule : nullptr));
    Summary s("simulate");
    s.add("vehicle", vehicle.name).add("cycle", cycle.name()).add("mass_kg", vehicle.vehicle.mass, "kg");
    s.add("strategy", cmd->strategy);
    if (schedule) s.add("schedule", schedule->name());
    ctl::add_run_summary(s, r.metrics, c.plant.has_hydraulics());
    s.add("seconds", r.solve_seconds, "s");
    // wall time: the cycle's seconds per second of simulation, and the steps' mean and worst
    s.add("real_time_factor", cycle.statistics().duration_s / r.solve_seconds, "1");
    s.add("step_seconds_mean", r.solve_seconds / static_cast<double>(c.plant.num_steps()), "s");
    s.add("step_seconds_max", r.step_seconds_max, "s");
    if (!cmd->schedule_out.empty()) schedule->write_csv(cmd->schedule_out);
    if (!cmd->output.output.empty()) {
      ResultFile f(cmd->output.output, command_line(), to_toml(vehicle));
      experiments::write_run(f, c.plant, r.run, cycle, "");
      if (schedule) experiments::write_schedule(f, *schedule, "/schedule");
      experiments::write_braking_curves(f, c.plant, "/braking_rule");
      f.write_summary(s);
      f.commit();
    }
    print_summary(std::cout, s, cmd->output.json);
  });
}

}  // namespace hhv::cli
