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

#include "controllers/ems_case.hpp"
#include "core/result_file.hpp"
#include "core/units.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/progress_bar.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/run_output.hpp"

namespace hhv::cli {
namespace {

struct DpCommand {
  VehicleOptions vehicle;
  CycleOptions cycle;
  OutputOptions output;
  std::optional<double> p0_MPa, pmin_MPa, pmax_MPa;
  ctl::EmsOptions ems;  // grids, threads, cap_demand, shift penalty and tolerance (SI)
  double final_tolerance_MPa = units::Pa_to_MPa(dp::VehicleProblemOptions{}.final_tolerance);
  double shift_penalty_g = dp::VehicleProblemOptions{}.shift_penalty * 1e3;
  bool save_cost_to_go = false;
  std::string engine_stop;  // "", "start-stop" or "idle"; "" = the vehicle kind's default
  std::string compare_with;
};

struct Solved {
  std::unique_ptr<ctl::EmsCase> ems_case;
  ctl::EvaluatedRun run;
  Summary summary;
  double fuel_g = 0, l_per_100km = 0;
};

ctl::EmsOptions resolved(const DpCommand& cmd) {
  ctl::EmsOptions o = cmd.ems;
  if (cmd.p0_MPa) o.p0 = units::MPa_to_Pa(*cmd.p0_MPa);
  if (cmd.pmin_MPa) o.plant.pressure_min = units::MPa_to_Pa(*cmd.pmin_MPa);
  if (cmd.pmax_MPa) o.plant.pressure_max = units::MPa_to_Pa(*cmd.pmax_MPa);
  if (!cmd.engine_stop.empty())
    o.plant.engine_stop =
        cmd.engine_stop == "idle" ? plant::EngineStopPolicy::Idle : plant::EngineStopPolicy::StartStop;
  o.problem.final_tolerance = units::MPa_to_Pa(cmd.final_tolerance_MPa);
  o.problem.shift_penalty = cmd.shift_penalty_g * 1e-3;
  o.keep_cost_to_go = cmd.save_cost_to_go;
  return o;
}

Solved solve(const DpCommand& cmd, const VehicleConfig& vehicle, const DriveCycle& cycle) {
  ctl::EmsOptions o = resolved(cmd);
  auto bar = std::make_shared<ProgressBar>("hhv dp");
  o.dp_progress = [bar](std::size_t done, std::size_t total) { bar->update(done, total); };
  Solved s;
  s.ems_case = std::make_unique<ctl::EmsCase>(vehicle, cycle, o);
  const ctl::EmsCase& c = *s.ems_case;
  s.run = require_completed(ctl::solve_dp(*s.ems_case, o));
  const ctl::RunMetrics& m = s.run.metrics;
  const bool hyd = c.plant.has_hydraulics();
  s.fuel_g = m.fuel * 1e3;
  s.l_per_100km = units::fuel_L_per_100km(m.fuel_corrected, m.distance);
  Summary& sm = s.summary;
  sm.add("vehicle", vehicle.name).add("cycle", cycle.name()).add("mass_kg", vehicle.vehicle.mass, "kg");
  ctl::add_run_summary(sm, m, hyd);
  if (o.plant.cap_demand) {
    double shortfall = 0.0;  // km/h the capped steps lose against the trace, summed
    for (std::size_t k : c.plant.capped_steps())
      shortfall += units::mps_to_kmh((c.plant.steps()[k].accel_mps2 - c.plant.accel(k)) * c.plant.steps()[k].dt_s);
    sm.add("capped_speed_shortfall_kmh", shortfall, "km/h");
  }
  if (hyd) {
    const auto& w = s.run.dp.window;
    sm.add("final_window_MPa", NamedValues{{"lo", w.lo / 1e6}, {"hi", w.hi / 1e6}}, "MPa");
    sm.add("final_state_method", "boundary line, hard window");
  }
  if (cmd.shift_penalty_g > 0) sm.add("shift_penalty_g", cmd.shift_penalty_g, "g");
  sm.add("solve_seconds", s.run.solve_seconds, "s");
  sm.add("evaluations", static_cast<long long>(s.run.dp.evaluations));
  sm.add("threads", s.run.dp.threads);
  sm.add("memory_MB", static_cast<double>(s.run.dp.memory_bytes) / 1e6, "MB");
  const dp::ControlGrid& cg = c.problem.control_grid();
  sm.add("grid",
         NamedValues{{"pressure", static_cast<double>(c.problem.state_grid().size())},
                     {"displacement", static_cast<double>(c.problem.options().displacement_points)},
                     {"engine_gear", static_cast<double>(cg.count(1))},
                     {"modes", static_cast<double>(c.problem.num_modes())},
                     {"steps", static_cast<double>(c.problem.num_steps())}},
         "1");
  return s;
}

void write_solved(ResultFile& f, const Solved& s, const DriveCycle& cycle, const std::string& prefix) {
  const ctl::EmsCase& c = *s.ems_case;
  experiments::write_run(f, c.plant, s.run.run, cycle, prefix);
  const dp::VehicleProblem& pb = c.problem;
  if (c.plant.has_hydraulics()) {
    std::vector<double> grid;
    for (double p : pb.state_grid().axis(0).points()) grid.push_back(p / 1e6);
    f.write_dataset(prefix + "/grids/pressure_MPa", grid, {grid.size()}, "MPa");
  }
  if (c.plant.has_hydraulics()) {  // the clutch-closed grid (the HPM control's last entry is x = 0 open)
    const auto& hpm = pb.control_grid().values(0);
    const std::vector<double> disp(hpm.begin(), hpm.end() - 1);
    f.write_dataset(prefix + "/grids/hpm_displacement", disp, {disp.size()}, "1");
  }
  const auto& engine = pb.control_grid().values(1);
  f.write_dataset(prefix + "/grids/engine_gear", engine, {engine.size()}, "1");
  const auto& J = s.run.dp.cost_to_go;
  if (!J.empty()) {
    const std::size_t nodes = pb.state_grid().size();
    f.write_dataset(prefix + "/cost_to_go_kg", J, {J.size() / nodes, nodes}, "kg");
  }
}

}  // namespace

void add_dp_command(CLI::App& app) {
  auto* dp = app.add_subcommand("dp", "Global-optimal fuel by dynamic programming (thesis §3.2, eq 3.1-3.5)");
  auto cmd = std::make_shared<DpCommand>();
  cmd->vehicle.add_to(*dp);
  cmd->cycle.add_to(*dp);
  cmd->output.add_to(*dp);
  dp->add_option("--p0-MPa", cmd->p0_MPa, "initial HPA pressure [MPa] (default hpa.pressure_initial_MPa, 30)");
  dp->add_option("--p-min-MPa", cmd->pmin_MPa, "lower end of the pressure grid [MPa] (default hpa.pressure_min_MPa)");
  dp->add_option("--p-max-MPa", cmd->pmax_MPa, "upper end of the pressure grid [MPa] (default hpa.pressure_max_MPa)");
  grid_points(dp->add_option("--grid-pressure", cmd->ems.problem.pressure_points, "pressure grid points"))
      ->capture_default_str();
  grid_points(dp->add_option("--grid-displacement", cmd->ems.problem.displacement_points,
                             "HPM displacement grid points on [-1, 1] (odd: the grid holds x = 0)"),
              3)
      ->capture_default_str();
  thread_count(dp->add_option("--threads", cmd->ems.threads, "OpenMP threads (0 = OpenMP default)"))->capture_default_str();
  dp->add_option("--final-tolerance-MPa", cmd->final_tolerance_MPa, "final pressure window [p0, p0 + this] [MPa]")
      ->capture_default_str();
  braking_option(*dp, cmd->ems.plant.braking);
  dp->add_flag("--cap-demand", cmd->ems.plant.cap_demand,
               "lower the acceleration of steps beyond the powertrain's capability instead of exit 3");
  dp->add_option("--engine-stop", cmd->engine_stop,
                 "engine while declutched and at standstill: start-stop (off) or idle; default start-stop for "
                 "the PHHV, idle for the original vehicle")
      ->check(CLI::IsMember({"start-stop", "idle"}));
  dp->add_option("--shift-penalty-g", cmd->shift_penalty_g,
                 "fuel-equivalent cost of one change between coupled gears [g], on top of its rotating energy")
      ->capture_default_str();
  dp->add_flag("--save-cost-to-go", cmd->save_cost_to_go, "store the cost-to-go J_k(P) in the result file");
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
      write_solved(f, run, cycle, "");
      if (run2) {
        write_solved(f, *run2, cycle, "/compare");
        f.write_attribute("/compare", "config_toml", to_toml(*other));
      }
      f.write_summary(run.summary);
      f.commit();
    }
    if (run2 && cmd->output.json) {  // one JSON document: both runs and the reduction
      nlohmann::ordered_json j;
      j["vehicle"] = to_json(run.summary);
      j["compare_with"] = to_json(run2->summary);
      j["reduction"] = 1.0 - run.fuel_g / run2->fuel_g;  // fraction of the compared vehicle's fuel
      std::cout << j.dump(2) << "\n";
      return;
    }
    print_summary(std::cout, run.summary, cmd->output.json);
    if (run2) {
      print_summary(std::cout, run2->summary, cmd->output.json);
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
