// `hhv simulate --strategy rule --vehicle phhv|original|FILE --cycle X [--mass KG]
// [--schedule economic|dynamic|dp|FILE] [--schedule-out F.csv] [-o FILE.h5] [--json]`: a practical
// strategy over a cycle in the forward simulator on the DP's plant (thesis §3.3–3.5,
// experiments/ems_study.hpp). `--schedule dp` (default) extracts the two-parameter schedule of
// Fig. 3.9 from a DP run of the same vehicle on the same cycle, as the thesis does.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "core/error.hpp"
#include "core/units.hpp"
#include "experiments/cli.hpp"
#include "experiments/ems_study.hpp"
#include "experiments/options.hpp"
#include "experiments/report.hpp"

namespace hhv::cli {
namespace {

struct SimulateCommand {
  VehicleOptions vehicle;
  CycleOptions cycle;
  OutputOptions output;
  EmsOptions ems;
  std::string strategy = "rule";
  std::optional<double> p0_MPa;
  double reserve_MPa = 1.0;
  std::string schedule_out;
};

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto* sc = app.add_subcommand("simulate", "A practical EMS in the forward simulator on the DP's plant (thesis §3.3-3.5)");
  auto cmd = std::make_shared<SimulateCommand>();
  cmd->vehicle.add_to(*sc);
  cmd->cycle.add_to(*sc);
  cmd->output.add_to(*sc);
  sc->add_option("--strategy", cmd->strategy, "strategy")->check(CLI::IsMember({"rule"}))->capture_default_str();
  sc->add_option("--schedule", cmd->ems.schedule,
                 "shift schedule: economic, dynamic, dp (extracted from a DP run of this vehicle and cycle) or a CSV file")
      ->capture_default_str();
  sc->add_option("--schedule-out", cmd->schedule_out, "write the shift schedule used to this CSV file");
  sc->add_option("--hysteresis-kmh", cmd->ems.hysteresis_kmh, "upshift - downshift speed offset [km/h]")
      ->capture_default_str();
  sc->add_option("--pressure-reserve-MPa", cmd->reserve_MPa,
                 "HPA pressure above its minimum the rule keeps for steps the engine alone cannot follow [MPa]")
      ->capture_default_str();
  sc->add_option("--p0-MPa", cmd->p0_MPa, "initial HPA pressure [MPa] (default hpa.pressure_initial_MPa, 30)");
  sc->add_flag("--cap-demand", cmd->ems.cap_demand,
               "lower the acceleration of steps beyond the engine's capability (as hhv dp --cap-demand)");
  sc->add_option("--grid-pressure", cmd->ems.grid_pressure, "DP pressure grid (for --schedule dp)")->capture_default_str();
  sc->add_option("--grid-displacement", cmd->ems.grid_displacement, "DP displacement grid (for --schedule dp)")
      ->capture_default_str();
  sc->add_option("--threads", cmd->ems.threads, "OpenMP threads of the DP (0 = OpenMP default)")->capture_default_str();
  sc->callback([cmd] {
    if (!cmd->output.output.empty()) check_output_path(cmd->output.output);
    if (cmd->p0_MPa) cmd->ems.p0 = units::MPa_to_Pa(*cmd->p0_MPa);
    cmd->ems.pressure_reserve = units::MPa_to_Pa(cmd->reserve_MPa);
    cmd->ems.progress = true;
    const VehicleConfig vehicle = cmd->vehicle.load();
    const DriveCycle cycle = cmd->cycle.load(cmd->vehicle.data_dir);
    EmsCase c(vehicle, cycle, cmd->ems);
    const ctl::ShiftSchedule schedule = make_schedule(c, cmd->ems, nullptr);
    const EvaluatedRun r = simulate_rule(c, cmd->ems, schedule);
    Summary s("simulate");
    s.add("vehicle", vehicle.name).add("cycle", cycle.name()).add("mass_kg", vehicle.vehicle.mass, "kg");
    s.add("strategy", cmd->strategy).add("schedule", schedule.name());
    add_run_summary(s, c, r, cycle);
    if (!cmd->schedule_out.empty()) schedule.write_csv(cmd->schedule_out);
    if (!cmd->output.output.empty()) {
      ResultFile f(cmd->output.output, command_line(), to_toml(vehicle));
      write_run(f, c, r.run, cycle, "");
      write_schedule(f, schedule, "/schedule");
      write_braking_curves(f, c, "/braking_rule");
      f.write_summary(s);
      f.commit();
    }
    print_summary(std::cout, s, cmd->output.json);
  });
}

}  // namespace hhv::cli
