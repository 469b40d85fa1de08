#include "controllers/ems_case.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/units.hpp"
#include "dp/solver.hpp"

namespace hhv::ctl {

dp::VehicleProblemOptions problem_options(const EmsOptions& o) {
  dp::VehicleProblemOptions po;
  po.pressure_points = o.grid_pressure;
  po.displacement_points = o.grid_displacement;
  po.cap_demand = o.cap_demand;
  po.validate();
  return po;
}

EmsCase::EmsCase(const VehicleConfig& v, const DriveCycle& cycle, const EmsOptions& o,
                 std::shared_ptr<const dp::VehicleProblem::StepTable> table)
    : vehicle(v), problem(v, cycle, problem_options(o), std::move(table)), plant(problem) {
  if (problem.has_hydraulics()) {
    p0 = o.p0.value_or(v.hpa.pressure_initial);
    HHV_THROW_UNLESS(p0 >= plant.pressure_min() && p0 <= plant.pressure_max(),
                     "--p0-MPa = " + format_number(p0 / 1e6) + " lies outside [" +
                         format_number(plant.pressure_min() / 1e6) + ", " + format_number(plant.pressure_max() / 1e6) +
                         "] MPa");
  }
}

EvaluatedRun solve_dp(EmsCase& c, const EmsOptions& o, std::optional<double> lo, std::optional<double> hi) {
  dp::VehicleProblem& pb = c.problem;
  if (auto why = pb.capability_check())
    throw InfeasibleError("vehicle " + c.vehicle.name + " cannot follow the cycle: " + *why);
  dp::DpOptions opt;
  opt.threads = o.threads;
  if (pb.has_hydraulics()) {
    // the window holds at least one grid node (a coarse grid's spacing may exceed the tolerance)
    const auto& ax = pb.state_grid().axis(0);
    const double h = 1.01 * (ax.hi() - ax.lo()) / static_cast<double>(ax.size() - 1);
    double wlo = lo.value_or(c.p0);
    double whi = std::max(hi.value_or(wlo + o.final_tolerance), wlo + h);
    if (whi > ax.hi()) {
      whi = ax.hi();
      wlo = std::min(wlo, whi - h);
    }
    opt.boundary = dp::BoundaryMethod::kLine;
    opt.final_state.window_lo = {std::min(wlo, whi)};
    opt.final_state.window_hi = {whi};
  }
  const std::size_t total = 2 * pb.num_steps();
  pb.reset_progress();
  struct ProgressScope {  // the callback refers to `o`: never leave it behind, even on a throw
    dp::VehicleProblem& pb;
    ~ProgressScope() { pb.set_progress({}); }
  } scope{pb};
  if (o.dp_progress) pb.set_progress([&o, total](std::size_t k) { o.dp_progress(k, total); });
  dp::DpSolver<dp::VehicleProblem> solver(pb, opt);
  const std::vector<double> x0{pb.has_hydraulics() ? c.p0 : 0.0};
  const dp::DpResult& r = solver.solve(x0);
  if (o.dp_progress) o.dp_progress(total, total);
  if (!r.ok())
    throw InfeasibleError("vehicle " + c.vehicle.name + ": " +
                          pb.describe_step(std::min(r.infeasible_step, pb.num_steps() - 1)) + ": " + r.message);
  EvaluatedRun e;
  e.run = run_from_dp(c.plant, r.trajectory);
  e.metrics = evaluate_run(c.plant, e.run);
  e.solve_seconds = r.backward_seconds + r.forward_seconds;
  return e;
}

std::vector<GearSample> gear_samples(const Plant& plant, const Run& run) {
  std::vector<GearSample> s;
  for (std::size_t k = 0; k < run.points.size(); ++k) {
    const dp::OperatingPoint& o = run.points[k];
    if (!o.engine_coupled || o.engine_torque <= 0.0 || o.mode == dp::DriveMode::Standstill) continue;
    const StepDemand d = plant.demand(k);
    GearSample q{o.speed, plant.pedal(d, o.gear), d.dt, o.gear, {}};
    for (int g = 1; g <= static_cast<int>(plant.gears()); ++g) {
      const dp::OperatingPoint a = plant.point(k, run.pressure[k], o.hpm_displacement, g);
      q.fuel_by_gear.push_back(a.feasible ? a.cost : kInf);
    }
    s.push_back(std::move(q));
  }
  return s;
}

ShiftSchedule make_schedule(EmsCase& c, const EmsOptions& o, const EvaluatedRun* dp_run) {
  ScheduleOptions so;
  HHV_THROW_UNLESS(std::isfinite(o.hysteresis_kmh) && o.hysteresis_kmh >= 0,
                   "--hysteresis-kmh = " + format_number(o.hysteresis_kmh) + " must be >= 0");
  so.hysteresis = units::kmh_to_mps(o.hysteresis_kmh);
  if (o.schedule == "economic") return economic_schedule(c.plant, so);
  if (o.schedule == "dynamic") return dynamic_schedule(c.plant, so);
  if (o.schedule == "dp") {
    if (dp_run) return schedule_from_samples(c.plant, gear_samples(c.plant, dp_run->run), so);
    const EvaluatedRun r = solve_dp(c, o);
    return schedule_from_samples(c.plant, gear_samples(c.plant, r.run), so);
  }
  HHV_THROW_UNLESS(std::filesystem::exists(o.schedule),
                   "--schedule = " + o.schedule + ": not economic, dynamic, dp or an existing CSV file");
  return ShiftSchedule::read_csv(o.schedule);
}

EvaluatedRun simulate_rule(EmsCase& c, const EmsOptions& o, const ShiftSchedule& schedule) {
  HHV_THROW_UNLESS(std::isfinite(o.pressure_reserve) && o.pressure_reserve >= 0,
                   "--pressure-reserve-MPa must be >= 0");
  RuleBasedStrategy strategy(schedule, RegenBrakingRule{}, o.pressure_reserve);
  SimOptions so;
  if (c.problem.has_hydraulics()) so.initial_pressure = c.p0;
  EvaluatedRun e;
  const auto t0 = std::chrono::steady_clock::now();
  e.run = simulate(c.plant, strategy, so);
  e.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  e.metrics = evaluate_run(c.plant, e.run);
  return e;
}

}  // namespace hhv::ctl
