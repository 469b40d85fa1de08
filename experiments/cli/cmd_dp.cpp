// `hhv dp --vehicle phhv|original|FILE --cycle NAME|FILE [--mass KG] [--p0-MPa 30]
// [--grid-pressure N] [--grid-displacement N] [--threads N] [--save-cost-to-go]
// [--compare-with VEHICLE] [-o FILE.h5] [--json]`: the global-optimal fuel of thesis §3.2
// (eq 3.1–3.5, Fig. 3.1–3.2) by the DP engine over dp/problems/vehicle_problem.hpp.
//
// Final state (PHHV): a hard window [p0, p0 + 0.2 MPa] on the final HPA pressure with the
// engine's boundary-line method (no penalty γ to tune; the window's lower edge keeps the cycle from
// running on stored energy). Fuel volume with a diesel density of 0.835 kg/L (EN 590: 0.820–0.845).
// With --compare-with the same cycle is solved for a second vehicle (same --mass and data dir, no
// --set), both runs go to the one result file (the second under /compare/series) and a table of
// fuel, L/100 km and reduction is printed.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/result_file.hpp"
#include "core/units.hpp"
#include "dp/problems/vehicle_problem.hpp"
#include "dp/solver.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/progress_bar.hpp"
#include "experiments/cli/report.hpp"

namespace hhv::cli {
namespace {


struct DpCommand {
  VehicleOptions vehicle;
  CycleOptions cycle;
  OutputOptions output;
  std::optional<double> p0_MPa, pmin_MPa, pmax_MPa;
  std::size_t grid_pressure = 231, grid_displacement = 101;
  int threads = 0;
  double final_tolerance_MPa = 0.2;
  bool save_cost_to_go = false;
  bool cap_demand = false;
  std::string engine_stop;  // "", "start-stop" or "idle"; "" = the vehicle kind's default
  bool gear_state = false;
  double shift_penalty_g = 0.5;
  std::string compare_with;
};

struct Run {
  std::string vehicle;
  Summary summary;
  std::vector<std::string> names, units;
  std::vector<double> signals, pressure_MPa, cost_to_go, pressure_grid;
  std::size_t steps = 0, nodes = 0;
  double fuel_g = 0, l_per_100km = 0;
};

Run solve(const DpCommand& cmd, const VehicleConfig& vehicle, const DriveCycle& cycle) {
  dp::VehicleProblemOptions po;
  po.pressure_points = cmd.grid_pressure;
  po.displacement_points = cmd.grid_displacement;
  if (cmd.pmin_MPa) po.pressure_min = units::MPa_to_Pa(*cmd.pmin_MPa);
  if (cmd.pmax_MPa) po.pressure_max = units::MPa_to_Pa(*cmd.pmax_MPa);
  po.cap_demand = cmd.cap_demand;
  po.gear_state = cmd.gear_state;
  po.shift_penalty = cmd.shift_penalty_g * 1e-3;
  if (!cmd.engine_stop.empty()) {
    po.engine_stop = cmd.engine_stop == "idle" ? dp::EngineStopPolicy::Idle : dp::EngineStopPolicy::StartStop;
  }
  po.validate();
  dp::VehicleProblem problem(vehicle, cycle, po);
  const bool hyd = problem.has_hydraulics();
  // x_0: the initial pressure; the gear state starts in 1st (a launch); the dummy state at 0.
  const double p0 = hyd ? (cmd.p0_MPa ? units::MPa_to_Pa(*cmd.p0_MPa) : vehicle.hpa.pressure_initial)
                        : (problem.gear_state() ? 1.0 : 0.0);
  if (hyd) {
    const auto& ax = problem.state_grid().axis(0);
    HHV_THROW_UNLESS(p0 >= ax.lo() && p0 <= ax.hi(), "--p0-MPa = " + std::to_string(p0 / 1e6) +
                                                         " lies outside the pressure grid [" +
                                                         std::to_string(ax.lo() / 1e6) + ", " +
                                                         std::to_string(ax.hi() / 1e6) + "] MPa");
    HHV_THROW_UNLESS(cmd.final_tolerance_MPa > 0, "--final-tolerance-MPa must be > 0");
  }
  if (auto why = problem.capability_check()) throw InfeasibleError("vehicle " + vehicle.name + " cannot follow " +
                                                                   cycle.name() + ": " + *why);
  dp::DpOptions opt;
  opt.threads = cmd.threads;
  if (hyd) {
    opt.boundary = dp::BoundaryMethod::kLine;
    opt.final_state.window_lo = {p0};
    opt.final_state.window_hi = {std::min(p0 + units::MPa_to_Pa(cmd.final_tolerance_MPa), problem.state_grid().axis(0).hi())};
    // The boundary line starts from the nodes inside the window: a window between two nodes would
    // be reported infeasible, so say what to change instead.
    const auto& ax = problem.state_grid().axis(0);
    const double lo = opt.final_state.window_lo[0], hi = opt.final_state.window_hi[0], tol = 1e-9 * ax.step();
    const bool node_inside = std::any_of(ax.points().begin(), ax.points().end(),
                                         [&](double x) { return x >= lo - tol && x <= hi + tol; });
    HHV_THROW_UNLESS(node_inside, "--final-tolerance-MPa = " + format_number(cmd.final_tolerance_MPa) +
                                      ": the final window [" + format_number(lo / 1e6) + ", " + format_number(hi / 1e6) +
                                      "] MPa holds no node of the pressure grid (spacing " +
                                      format_number(ax.step() / 1e6) +
                                      " MPa): refine --grid-pressure or widen --final-tolerance-MPa");
  }
  ProgressBar bar("hhv dp");
  const std::size_t total = 2 * problem.num_steps();
  problem.reset_progress();
  problem.set_progress([&bar, total](std::size_t c) { bar.update(c, total); });
  dp::DpSolver<dp::VehicleProblem> solver(problem, opt);
  const std::vector<double> x0{p0};
  const dp::DpResult& r = solver.solve(x0);
  bar.update(total, total);
  if (!r.ok())
    throw InfeasibleError("vehicle " + vehicle.name + " cannot follow " + cycle.name() + ": " +
                          problem.describe_step(std::min(r.infeasible_step, problem.num_steps() - 1)) + ": " +
                          r.message +
                          (hyd ? " (the HPA cannot supply the energy the engine lacks)" : ""));
  const dp::DpTrajectory& tr = r.trajectory;
  Run run;
  run.vehicle = vehicle.name;
  run.names = problem.signal_names();
  run.units = problem.signal_units();
  run.signals = tr.signals;
  run.steps = tr.steps;
  const std::size_t ns = run.names.size();
  auto col = [&](const char* name) {
    for (std::size_t i = 0; i < ns; ++i)
      if (run.names[i] == name) return i;
    return ns;
  };
  const std::size_t i_mode = col("mode"), i_gear = col("gear"), i_te = col("engine_torque_Nm"),
                    i_we = col("engine_speed_rpm"), i_brake = col("brake_torque_Nm"),
                    i_th = col("hpm_torque_Nm"), i_wh = col("hpm_speed_rpm"), i_speed = col("speed_kmh");
  const auto& steps = problem.steps();
  long long shifts = 0;  // gear changes between moving steps (standstill keeps the last gear)
  int last_gear = 0;
  double fuel_kg = 0, t_total = 0, t_moving = 0, e_engine = 0, e_brake = 0, e_hpm_out = 0, e_hpm_in = 0;
  std::vector<double> mode_t(dp::kDriveModeCount, 0.0), gear_t(vehicle.driveline.gear_count(), 0.0);
  for (std::size_t k = 0; k < tr.steps; ++k) {
    const double* s = tr.signals.data() + k * ns;
    const double dt = steps[k].dt_s;
    // The stage cost less the shift penalty it includes (--gear-state: the state is the gear).
    fuel_kg += tr.stage_cost[k] - (problem.gear_state() && tr.x(k + 1) != tr.x(k) ? po.shift_penalty : 0.0);
    t_total += dt;
    mode_t[static_cast<std::size_t>(s[i_mode])] += dt;
    if (static_cast<int>(s[i_mode]) != static_cast<int>(dp::DriveMode::Standstill)) {
      gear_t[static_cast<std::size_t>(s[i_gear]) - 1] += dt;
      t_moving += dt;
      const int g = static_cast<int>(s[i_gear]);
      shifts += last_gear != 0 && g != last_gear;
      last_gear = g;
    }
    const double w_e = units::rpm_to_rad_per_s(s[i_we]), w_h = units::rpm_to_rad_per_s(s[i_wh]);
    if (s[i_te] > 0) e_engine += s[i_te] * w_e * dt;
    const double w_wheel = units::kmh_to_mps(s[i_speed]) / vehicle.vehicle.wheel_radius;
    e_brake += s[i_brake] * w_wheel * dt;
    const double ph = s[i_th] * w_h;
    (ph > 0 ? e_hpm_out : e_hpm_in) += std::abs(ph) * dt;
  }
  const CycleStats stats = cycle.statistics();
  const double km = stats.distance_m / 1e3;
  run.fuel_g = fuel_kg * 1e3;
  run.l_per_100km = units::fuel_L_per_100km(fuel_kg, stats.distance_m);
  Summary& sm = run.summary;
  sm.add("vehicle", vehicle.name).add("cycle", cycle.name()).add("mass_kg", vehicle.vehicle.mass, "kg");
  sm.add("fuel_g", run.fuel_g, "g").add("distance_km", km, "km").add("fuel_L_per_100km", run.l_per_100km, "L/100km");
  sm.add("diesel_density_kg_per_L", units::kDieselDensity, "kg/L");
  if (cmd.cap_demand) {
    double shortfall = 0.0;  // km/h the capped steps lose against the trace, summed
    for (std::size_t k : problem.capped_steps())
      shortfall += units::mps_to_kmh((steps[k].accel_mps2 - problem.accel(k)) * steps[k].dt_s);
    sm.add("capped_steps", static_cast<long long>(problem.capped_steps().size()));
    sm.add("capped_speed_shortfall_kmh", shortfall, "km/h");
  }
  if (hyd) {
    sm.add("p_initial_MPa", tr.x(0) / 1e6, "MPa").add("p_final_MPa", tr.x(tr.steps) / 1e6, "MPa");
    sm.add("final_window_MPa", NamedValues{{"lo", opt.final_state.window_lo[0] / 1e6}, {"hi", opt.final_state.window_hi[0] / 1e6}}, "MPa");
    sm.add("final_state_method", "boundary line, hard window");
  }
  NamedValues modes, gears;
  for (int m = 0; m < dp::kDriveModeCount; ++m)
    modes.emplace_back(dp::to_string(static_cast<dp::DriveMode>(m)), t_total > 0 ? mode_t[m] / t_total : 0.0);
  for (std::size_t g = 0; g < gear_t.size(); ++g)
    gears.emplace_back(std::to_string(g + 1), t_moving > 0 ? gear_t[g] / t_moving : 0.0);
  sm.add("mode_share", modes, "1").add("gear_share", gears, "1").add("shift_count", shifts);
  if (problem.gear_state()) sm.add("shift_penalty_g", cmd.shift_penalty_g, "g");
  sm.add("engine_energy_kWh", units::J_to_kWh(e_engine), "kWh");
  sm.add("engine_mean_bsfc_g_per_kWh", e_engine > 0 ? run.fuel_g / units::J_to_kWh(e_engine) : 0.0, "g/kWh");
  sm.add("hpm_shaft_energy_out_kWh", units::J_to_kWh(e_hpm_out), "kWh");
  sm.add("hpm_shaft_energy_in_kWh", units::J_to_kWh(e_hpm_in), "kWh");
  sm.add("mechanical_brake_energy_kWh", units::J_to_kWh(e_brake), "kWh");
  sm.add("solve_seconds", r.backward_seconds + r.forward_seconds, "s");
  sm.add("evaluations", static_cast<long long>(r.evaluations));
  sm.add("threads", r.threads);
  sm.add("memory_MB", static_cast<double>(r.memory_bytes) / 1e6, "MB");
  NamedValues grid{{"pressure", static_cast<double>(problem.state_grid().size())},
                   {"displacement", static_cast<double>(problem.control_grid().count(0))},
                   {"gear", static_cast<double>(problem.control_grid().count(1))},
                   {"steps", static_cast<double>(problem.num_steps())}};
  sm.add("grid", grid, "1");
  run.pressure_MPa.resize(tr.steps + 1);
  for (std::size_t k = 0; k <= tr.steps; ++k) run.pressure_MPa[k] = tr.x(k) / 1e6;
  run.nodes = problem.state_grid().size();
  const auto& pts = problem.state_grid().axis(0).points();
  for (double p : pts) run.pressure_grid.push_back(hyd ? p / 1e6 : p);
  if (cmd.save_cost_to_go) {
    run.cost_to_go.resize((tr.steps + 1) * run.nodes);
    for (std::size_t k = 0; k <= tr.steps; ++k)
      for (std::size_t i = 0; i < run.nodes; ++i) run.cost_to_go[k * run.nodes + i] = solver.cost_to_go(k, i);
  }
  return run;
}

void write_run(ResultFile& f, const Run& run, const DriveCycle& cycle, const std::string& prefix, bool hyd,
               const std::vector<double>& displacement, std::size_t gears) {
  const std::size_t ns = run.names.size();
  std::vector<double> col(run.steps);
  const auto series = [&](const std::string& name, std::span<const double> v, const std::string& u) {
    if (prefix.empty())
      f.write_series(name, v, u);
    else
      f.write_dataset(prefix + "/series/" + name, v, {v.size()}, u);
  };
  std::vector<double> t(run.steps);
  for (std::size_t k = 0; k < run.steps; ++k) t[k] = cycle.time_s()[k];
  series("time_s", t, "s");
  for (std::size_t i = 0; i < ns; ++i) {
    for (std::size_t k = 0; k < run.steps; ++k) col[k] = run.signals[k * ns + i];
    series(run.names[i], col, run.units[i]);
  }
  const std::string root = prefix.empty() ? "" : prefix;
  if (hyd) {
    f.write_dataset(root + "/trajectory/pressure_MPa", run.pressure_MPa, {run.pressure_MPa.size()}, "MPa");
    f.write_dataset(root + "/grids/pressure_MPa", run.pressure_grid, {run.pressure_grid.size()}, "MPa");
  }
  f.write_dataset(root + "/grids/hpm_displacement", displacement, {displacement.size()}, "1");
  std::vector<double> g(gears);
  for (std::size_t i = 0; i < gears; ++i) g[i] = static_cast<double>(i + 1);
  f.write_dataset(root + "/grids/gear", g, {gears}, "1");
  if (!run.cost_to_go.empty())
    f.write_dataset(root + "/cost_to_go_kg", run.cost_to_go, {run.steps + 1, run.nodes}, "kg");
  std::string modes;
  for (int m = 0; m < dp::kDriveModeCount; ++m)
    modes += std::to_string(m) + "=" + dp::to_string(static_cast<dp::DriveMode>(m)) + (m + 1 < dp::kDriveModeCount ? "," : "");
  f.write_attribute(root.empty() ? "/series" : root + "/series", "mode_codes", modes);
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
  dp->add_option("--grid-pressure", cmd->grid_pressure, "pressure grid points")->capture_default_str();
  dp->add_option("--grid-displacement", cmd->grid_displacement, "HPM displacement grid points on [-1, 1] (odd: the grid holds x = 0)")
      ->capture_default_str();
  dp->add_option("--threads", cmd->threads, "OpenMP threads (0 = OpenMP default)")->capture_default_str();
  dp->add_option("--final-tolerance-MPa", cmd->final_tolerance_MPa,
                 "final pressure window [p0, p0 + this] [MPa]")->capture_default_str();
  dp->add_flag("--cap-demand", cmd->cap_demand,
              "lower the acceleration of steps beyond the powertrain's capability instead of exit 3");
  dp->add_option("--engine-stop", cmd->engine_stop,
                 "engine while declutched and at standstill: start-stop (off) or idle; default start-stop for "
                 "the PHHV, idle for the original vehicle")
      ->check(CLI::IsMember({"start-stop", "idle"}));
  dp->add_flag("--gear-state", cmd->gear_state,
               "original vehicle: the engaged gear is a DP state and each gear change costs --shift-penalty-g");
  dp->add_option("--shift-penalty-g", cmd->shift_penalty_g, "fuel-equivalent cost of one gear change [g] (--gear-state)")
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
    const Run run = solve(*cmd, vehicle, cycle);
    std::optional<Run> run2;
    if (other) run2 = solve(*cmd, *other, cycle);
    if (!cmd->output.output.empty()) {
      ResultFile f(cmd->output.output, command_line(), to_toml(vehicle));
      const auto disp = [&](const VehicleConfig& v) {
        return v.has_hydraulics() ? dp::Axis::uniform(-1.0, 1.0, cmd->grid_displacement).points() : std::vector<double>{0.0};
      };
      write_run(f, run, cycle, "", vehicle.has_hydraulics(), disp(vehicle), vehicle.driveline.gear_count());
      if (run2) {
        write_run(f, *run2, cycle, "/compare", other->has_hydraulics(), disp(*other), other->driveline.gear_count());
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
        std::printf("%-12s %10.1f %12.2f %12s\n", run2->vehicle.c_str(), run2->fuel_g, run2->l_per_100km, "-");
        std::printf("%-12s %10.1f %12.2f %12.1f\n", run.vehicle.c_str(), run.fuel_g, run.l_per_100km,
                    100.0 * (1.0 - run.fuel_g / run2->fuel_g));
        std::fflush(stdout);
      }
    }
  });
}

}  // namespace hhv::cli
