#include "controllers/ems_case.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/units.hpp"
#include "controllers/rule_parameters_file.hpp"
#include "dp/solver.hpp"

namespace hhv::ctl {

void RuleOptions::validate() const {
  HHV_THROW_UNLESS(std::isfinite(hysteresis_kmh) && hysteresis_kmh >= 0,
                   "hysteresis_kmh = " + format_number(hysteresis_kmh) + " must be >= 0");
  parameters.validate();
  if (calibrated) calibrated->validate();
}

EmsOptions with_calibrated_rule(const EmsOptions& o) {
  EmsOptions r = o;
  if (!r.rule.calibrated) r.rule.calibrated = read_rule_parameters(find_rule_parameters(o.rule.calibrated_file)).parameters;
  return r;
}

EmsCase::EmsCase(const VehicleConfig& v, const DriveCycle& cycle, const EmsOptions& o,
                 std::shared_ptr<const plant::VehiclePlant::StepTable> table)
    : vehicle(v), plant(v, cycle, o.plant, std::move(table)), problem(plant, o.problem) {
  if (plant.has_hydraulics()) {
    p0 = o.p0.value_or(v.hpa.pressure_initial);
    HHV_THROW_UNLESS(p0 >= plant.pressure_min() && p0 <= plant.pressure_max(),
                     "p0 = " + format_number(p0 / 1e6) + " MPa lies outside [" +
                         format_number(plant.pressure_min() / 1e6) + ", " + format_number(plant.pressure_max() / 1e6) +
                         "] MPa");
  }
}

EvaluatedRun solve_dp(EmsCase& c, const EmsOptions& o, std::optional<double> window_lo) {
  const dp::VehicleProblem& pb = c.problem;
  EvaluatedRun e;
  e.run.source = "dp";
  const auto infeasible = [&](std::size_t step, const std::string& why) {
    e.run.status = RunStatus::kInfeasible;
    e.run.infeasible_step = step;
    e.run.message = "vehicle " + c.vehicle.name + " cannot follow the cycle: " + why;
    return e;
  };
  if (auto why = c.plant.capability_check()) return infeasible(0, *why);
  dp::DpOptions opt;
  opt.threads = o.threads;
  opt.progress = o.dp_progress;
  if (c.plant.has_hydraulics()) {
    e.dp.window = pb.final_window(window_lo.value_or(c.p0));
    opt.boundary = dp::BoundaryMethod::kLine;
    opt.final_state.window_lo = {e.dp.window.lo};
    opt.final_state.window_hi = {e.dp.window.hi};
  }
  dp::DpSolver<dp::VehicleProblem> solver(pb, opt);
  const std::vector<double> x0{pb.initial_state(c.p0)};
  const dp::DpResult& r = solver.solve(x0, pb.initial_mode());
  if (o.dp_progress) o.dp_progress(2 * pb.num_steps(), 2 * pb.num_steps());
  if (!r.ok()) {
    const std::size_t k = std::min(r.infeasible_step, pb.num_steps() - 1);
    return infeasible(k, c.plant.describe_step(k) + ": " + r.message +
                             (c.plant.has_hydraulics() ? " (the HPA cannot supply the energy the engine lacks)" : ""));
  }
  const dp::DpTrajectory& tr = r.trajectory;
  std::vector<double> stage_fuel(tr.steps);
  for (std::size_t k = 0; k < tr.steps; ++k)
    stage_fuel[k] = pb.fuel_of_stage(tr.stage_cost[k], tr.mode[k], tr.mode[k + 1]);
  e.run = run_from_dp(c.plant, tr, stage_fuel);
  e.metrics = evaluate_run(c.plant, e.run);
  e.solve_seconds = r.backward_seconds + r.forward_seconds;
  e.dp.evaluations = r.evaluations;
  e.dp.threads = r.threads;
  e.dp.memory_bytes = r.memory_bytes;
  if (o.keep_cost_to_go) {
    const std::size_t nodes = pb.state_grid().size(), n = pb.num_steps();
    e.dp.cost_to_go.resize((n + 1) * nodes);
    for (std::size_t k = 0; k <= n; ++k)
      for (std::size_t i = 0; i < nodes; ++i) {  // the best over the modes one could be in
        double j = kInf;
        for (std::size_t m = 0; m < solver.num_modes(); ++m) j = std::min(j, solver.cost_to_go(k, i, m));
        e.dp.cost_to_go[k * nodes + i] = j;
      }
  }
  return e;
}

std::vector<GearSample> gear_samples(const VehiclePlant& plant, const Run& run) {
  std::vector<GearSample> s;
  StepPhysics d;
  for (std::size_t k = 0; k < run.points.size(); ++k) {
    const OperatingPoint& o = run.points[k];
    if (!o.engine_coupled || o.engine_torque <= 0.0 || o.mode == DriveMode::Standstill) continue;
    plant.step(k, d, false);
    GearSample q{o.speed, plant.pedal(d, o.gear), d.dt, o.gear, {}};
    const std::optional<Mode> previous = k > 0 ? std::optional(VehiclePlant::mode_of(run.points[k - 1])) : Mode{};
    for (int g = 1; g <= static_cast<int>(plant.gears()); ++g) {
      const OperatingPoint a = plant.operating_point(d, run.pressure[k], o.hpm_displacement, g, previous);
      q.fuel_by_gear.push_back(a.feasible ? a.cost : kInf);
    }
    s.push_back(std::move(q));
  }
  return s;
}

ShiftSchedule make_schedule(EmsCase& c, const EmsOptions& o, const EvaluatedRun* dp_run) {
  o.rule.validate();
  ScheduleOptions so;
  so.hysteresis = units::kmh_to_mps(o.rule.hysteresis_kmh);
  const std::string& name = o.rule.schedule;
  if (name == "economic") return economic_schedule(c.plant, so);
  if (name == "dynamic") return dynamic_schedule(c.plant, so);
  if (name == "dp") {
    if (!dp_run || !dp_run->ok()) throw std::logic_error("make_schedule: the \"dp\" schedule needs a completed DP run");
    return schedule_from_samples(c.plant, gear_samples(c.plant, dp_run->run), so);
  }
  HHV_THROW_UNLESS(std::filesystem::exists(name),
                   "schedule = " + name + ": not economic, dynamic, dp or an existing CSV file");
  return ShiftSchedule::read_csv(name);
}

namespace {
EvaluatedRun simulate_evaluated(EmsCase& c, Strategy& strategy) {
  SimOptions so;
  if (c.plant.has_hydraulics()) so.initial_pressure = c.p0;
  EvaluatedRun e;
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto last = t0;
  so.progress = [&](std::size_t, std::size_t) {  // after every step
    const auto now = clock::now();
    e.step_seconds_max = std::max(e.step_seconds_max, std::chrono::duration<double>(now - last).count());
    last = now;
  };
  e.run = simulate(c.plant, strategy, so);
  e.solve_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  if (e.run.ok()) e.metrics = evaluate_run(c.plant, e.run);
  return e;
}
}  // namespace

EvaluatedRun simulate_rule(EmsCase& c, const ShiftSchedule& schedule, const RuleParameters& parameters,
                           const std::string& name) {
  RuleBasedStrategy strategy(schedule, parameters, RegenBrakingRule{}, name);
  return simulate_evaluated(c, strategy);
}

EvaluatedRun simulate_rule(EmsCase& c, const EmsOptions& o, const ShiftSchedule& schedule) {
  o.rule.validate();
  return simulate_rule(c, schedule, o.rule.parameters, "rule");
}

void require_strategy_name(const std::string& strategy) {
  const std::vector<std::string>& names = strategy_names();
  if (std::find(names.begin(), names.end(), strategy) != names.end()) return;
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError("strategy = " + strategy + " must be one of " + list);
}

EvaluatedRun simulate_strategy(EmsCase& c, const EmsOptions& o, const std::string& strategy,
                               const ShiftSchedule* schedule) {
  require_strategy_name(strategy);
  if (uses_schedule(strategy)) {
    HHV_THROW_UNLESS(schedule != nullptr, "strategy " + strategy + " needs a shift schedule");
    if (strategy == "rule") return simulate_rule(c, o, *schedule);
    const EmsOptions oc = with_calibrated_rule(o);
    return simulate_rule(c, *schedule, *oc.rule.calibrated, strategy);
  }
  if (strategy == "mpc") {
    MpcStrategy s(o.mpc, o.problem, o.threads);
    return simulate_evaluated(c, s);
  }
  EcmsOptions eo = o.ecms;
  eo.adaptive = strategy == "aecms";
  EcmsStrategy s(eo);
  return simulate_evaluated(c, s);
}

}  // namespace hhv::ctl
