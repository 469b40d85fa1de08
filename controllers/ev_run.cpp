// run_ev_dp(): the DP of a ch. 7 vehicle, its replay and its energy audit (controllers/ev_run.hpp).
#include "controllers/ev_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/format.hpp"
#include "dp/solver.hpp"

namespace hhv::ctl {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The terms every step adds to the audit, and the step's record, from the plant's point.
struct Replay {
  const plant::EvPlant& plant;
  EvRun& run;
  BatteryStep battery(std::size_t k, double soc, double power, EvStepRecord& rec) {
    const BatteryStep b = plant.battery().evaluate(soc, power);
    const double dt = plant.step(k).dt;
    rec.battery_power = power;
    rec.battery_current = b.current_A;
    run.audit.battery_losses += b.loss * dt;
    run.audit.energy_cycled += std::abs(b.chemical_power) * dt;
    run.audit.auxiliaries += plant.config().auxiliary_power * dt;
    return b;
  }
  void traction(std::size_t k, const plant::TractionPoint& t, EvStepRecord& rec) {
    const double dt = plant.step(k).dt;
    rec.rear_share = t.rear_share;
    rec.front_speed = t.front.machine_speed;
    rec.front_torque = t.front.machine_torque;
    rec.rear_speed = t.rear.machine_speed;
    rec.rear_torque = t.rear.machine_torque;
    rec.front_power = t.front.electric_power;
    rec.rear_power = t.rear.electric_power;
    rec.brake_power = t.brake_power;
    run.audit.brakes += t.brake_power * dt;
    run.audit.machine_losses += (t.front.machine_loss + t.rear.machine_loss) * dt;
    run.audit.transmission_losses += (t.front.reducer_loss + t.rear.reducer_loss) * dt;
  }
  void hydraulics(std::size_t k, double p, const plant::IhvPoint& h, EvStepRecord& rec) {
    const double dt = plant.step(k).dt;
    const double n = static_cast<double>(plant.config().ihm_per_axle);
    rec.rear_share = h.split;
    rec.front_speed = h.ihm_front.speed;
    rec.front_torque = h.ihm_front.torque;
    rec.rear_speed = h.ihm_rear.speed;
    rec.rear_torque = h.ihm_rear.torque;
    rec.front_power = n * h.pressure_difference * h.ihm_front.flow;
    rec.rear_power = n * h.pressure_difference * h.ihm_rear.flow;
    rec.cem_speed = h.cem_speed;
    rec.cem_torque = h.cem_torque;
    rec.chm_speed = h.chm.speed;
    rec.chm_torque = h.chm.torque;
    rec.chm_displacement = h.chm.displacement;
    rec.chm_flow = h.chm.flow;
    rec.oil_volume_in = h.oil_volume_in;
    rec.gas_volume = plant.hpa().gas_volume(p);
    rec.brake_power = h.brake_power;
    run.audit.brakes += h.brake_power * dt;
    run.audit.machine_losses += h.cem_loss * dt;
    run.audit.transmission_losses += h.ihm_gear_loss * dt;
    run.audit.hydraulic_losses += (n * (h.ihm_front.loss + h.ihm_rear.loss) + h.chm.loss) * dt;
    run.audit.energy_cycled += std::abs(plant.hydraulic_energy(h.pressure_next) - plant.hydraulic_energy(p));
  }
};

template <class Problem>
void solve_and_replay(const Problem& problem, const plant::EvPlant& plant, const EvRunOptions& o,
                      const std::vector<double>& x0, dp::DpOptions dpo, EvRun& run) {
  dpo.threads = o.threads;
  dpo.progress = o.progress;
  const auto t0 = std::chrono::steady_clock::now();
  dp::DpSolver<Problem> solver(problem, dpo);
  const dp::DpResult& r = solver.solve(x0);
  run.solve_seconds = seconds_since(t0);
  run.evaluations = r.evaluations;
  run.threads = r.threads;
  run.state_nodes = problem.state_grid().size();
  run.controls = problem.control_grid().size();
  if (!r.ok()) {
    run.status = RunStatus::kInfeasible;
    run.infeasible_step = r.infeasible_step;
    run.message = plant.config().name + ": infeasible at step " + std::to_string(r.infeasible_step) + " (t = " +
                  format_number(plant.step(std::min(r.infeasible_step, plant.num_steps() - 1)).dt *
                                static_cast<double>(r.infeasible_step)) +
                  " s): " + r.message;
    return;
  }
  const dp::DpTrajectory& tr = r.trajectory;
  Replay replay{plant, run};
  double t = 0.0;
  for (std::size_t k = 0; k < plant.num_steps(); ++k) {
    EvStepRecord rec;
    rec.time = t;
    rec.speed = plant.cycle_speed(k);
    rec.soc = tr.x(k, 0);
    const std::size_t c = tr.control[k];
    double power = 0.0;
    [[maybe_unused]] double p_next = 0.0;
    if constexpr (std::is_same_v<Problem, dp::IhvProblem>) {
      rec.pressure = tr.x(k, 1);
      const plant::IhvPoint h = problem.step(k, rec.pressure, c);
      power = h.battery_power;
      p_next = h.pressure_next;
      replay.hydraulics(k, rec.pressure, h, rec);
    } else {
      const plant::TractionPoint tp = problem.traction(k, c);
      power = tp.battery_power;
      replay.traction(k, tp, rec);
    }
    const BatteryStep b = replay.battery(k, rec.soc, power, rec);
    // the DP keeps a next state beyond a bound on it at a prohibitive cost (dp/problems/ev_problem.hpp):
    // an optimal run that needs it cannot be driven within the bounds
    const BatteryPackParams& bp = plant.battery().params();
    const double soc_next = rec.soc + b.soc_rate * plant.step(k).dt;
    std::string violated;
    if (soc_next < bp.soc_min - 1e-12) violated = "the battery's SoC would fall below battery.soc_min";
    if (soc_next > bp.soc_max + 1e-12) violated = "the battery's SoC would rise above battery.soc_max";
    if constexpr (std::is_same_v<Problem, dp::IhvProblem>) {
      const AccumulatorParams& hp = plant.config().hpa;
      if (!(p_next >= hp.pressure_min * (1.0 - 1e-12) && p_next <= hp.pressure_max * (1.0 + 1e-12)))
        violated = "the HPA pressure would leave [hpa.pressure_min_MPa, hpa.pressure_max_MPa]";
    }
    if (!violated.empty()) {
      run.status = RunStatus::kInfeasible;
      run.infeasible_step = k;
      run.message = plant.config().name + ": infeasible at step " + std::to_string(k) + " (t = " +
                    format_number(t) + " s): " + violated;
      return;
    }
    run.steps.push_back(rec);
    t += plant.step(k).dt;
  }
  run.soc_initial = tr.x(0, 0);
  run.soc_final = tr.x(plant.num_steps(), 0);
  if constexpr (std::is_same_v<Problem, dp::IhvProblem>) {
    run.pressure_initial = tr.x(0, 1);
    run.pressure_final = tr.x(plant.num_steps(), 1);
  }
}

}  // namespace

void EvRunOptions::validate() const {
  ev.validate();
  ihv.validate();
  HHV_THROW_UNLESS(soc_initial == -1.0 || (soc_initial >= 0.0 && soc_initial <= 1.0),
                   "soc_initial = " + format_number(soc_initial) + " must be in [0, 1]");
  HHV_THROW_UNLESS(pressure_final_tolerance > 0.0, "pressure_final_tolerance_MPa = " +
                                                       format_number(pressure_final_tolerance / 1e6) + " must be > 0");
}

double EvRun::energy_kWh_per_100km() const { return distance > 0.0 ? energy / 3.6e6 / (distance / 1e5) : 0.0; }

EvRun run_ev_dp(const plant::EvPlant& plant, const EvRunOptions& o) {
  o.validate();
  EvRun run;
  run.vehicle = plant.config().name;
  run.kind = plant.kind();
  const BatteryPackParams& bp = plant.battery().params();
  const double soc0 = o.soc_initial >= 0.0 ? o.soc_initial : bp.soc_initial;
  HHV_THROW_UNLESS(soc0 >= bp.soc_min && soc0 <= bp.soc_max,
                   "soc_initial = " + format_number(soc0) + " must be in [battery.soc_min, battery.soc_max] = [" +
                       format_number(bp.soc_min) + ", " + format_number(bp.soc_max) + "]");
  for (std::size_t k = 0; k < plant.num_steps(); ++k) run.distance += plant.step(k).speed_mean * plant.step(k).dt;
  const auto t0 = std::chrono::steady_clock::now();
  dp::DpOptions dpo;
  if (plant.kind() == EvKind::Ihv) {
    const AccumulatorParams& hp = plant.config().hpa;
    const double p0 = o.pressure_initial > 0.0 ? o.pressure_initial : hp.pressure_initial;
    HHV_THROW_UNLESS(p0 >= hp.pressure_min && p0 <= hp.pressure_max,
                     "pressure_initial_MPa = " + format_number(p0 / 1e6) + " must be in [hpa.pressure_min_MPa, " +
                         "hpa.pressure_max_MPa] = [" + format_number(hp.pressure_min / 1e6) + ", " +
                         format_number(hp.pressure_max / 1e6) + "]");
    dp::IhvProblemOptions io = o.ihv;
    io.threads = o.threads;
    const dp::IhvProblem problem(plant, io);
    run.setup_seconds = seconds_since(t0);
    // The window must hold a grid cell on each side of p0, or J_N's interpolation leaves only
    // the exact node p0 feasible: the tolerance grows to one pressure spacing where it is smaller.
    const double spacing = (hp.pressure_max - hp.pressure_min) / static_cast<double>(io.pressure_points - 1);
    run.pressure_window = std::max(o.pressure_final_tolerance, spacing * (1.0 + 1e-9));
    dpo.final_state.window_lo = {bp.soc_min, std::max(hp.pressure_min, p0 - run.pressure_window)};
    dpo.final_state.window_hi = {bp.soc_max, std::min(hp.pressure_max, p0 + run.pressure_window)};
    solve_and_replay(problem, plant, o, {soc0, p0}, dpo, run);
  } else {
    const dp::EvProblem problem(plant, o.ev);
    run.setup_seconds = seconds_since(t0);
    solve_and_replay(problem, plant, o, {soc0}, dpo, run);
  }
  if (!run.completed()) return run;
  EvEnergyAudit& a = run.audit;
  const std::size_t n = plant.num_steps();
  a.battery = plant.battery().stored_energy_between(run.soc_final, run.soc_initial);
  const double v0 = plant.cycle_speed(0), v1 = plant.cycle_speed(n);
  a.kinetic = 0.5 * plant.effective_mass() * (v1 * v1 - v0 * v0);
  for (std::size_t k = 0; k < n; ++k) a.road_load += plant.step(k).road_load_work;
  if (plant.kind() == EvKind::Ihv)
    a.hydraulic_storage = plant.hydraulic_energy(run.pressure_final) - plant.hydraulic_energy(run.pressure_initial);
  a.residual = a.battery - (a.kinetic + a.road_load + a.brakes + a.machine_losses + a.transmission_losses +
                            a.hydraulic_losses + a.battery_losses + a.hydraulic_storage + a.auxiliaries);
  run.energy = a.battery;
  return run;
}

}  // namespace hhv::ctl
