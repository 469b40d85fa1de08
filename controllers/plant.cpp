#include "controllers/plant.hpp"

#include <algorithm>
#include <cmath>

#include "core/vehicle.hpp"

namespace hhv::ctl {

Plant::Plant(const dp::VehicleProblem& problem) : problem_(problem) {
  gears_ = problem.vehicle().driveline.gear_count();
  if (problem.has_hydraulics()) {
    p_min_ = problem.state_grid().axis(0).lo();
    p_max_ = problem.state_grid().axis(0).hi();
  }
  const VehicleConfig& c = problem.vehicle();
  braking_ = braking_geometry(c.braking, c.vehicle.wheelbase, c.vehicle.mass);
}

StepDemand Plant::demand(std::size_t k) const {
  const VehicleConfig& cfg = problem_.vehicle();
  const VehicleParams& vp = cfg.vehicle;
  const DrivelineParams& dl = cfg.driveline;
  const CycleStep& st = problem_.steps()[k];
  StepDemand d;
  d.k = k;
  d.dt = st.dt_s;
  d.speed = st.mean_speed_mps;
  d.accel = problem_.accel(k);
  d.standstill = st.v0_mps < kStandstillSpeedMps && st.v1_mps < kStandstillSpeedMps;
  d.wheel_speed = d.speed / vp.wheel_radius;
  const double w_d = dl.final_drive_ratio * d.wheel_speed;
  const bool hyd = problem_.has_hydraulics();
  d.hpm_speed = hyd ? cfg.hpm.gear_ratio * w_d : 0.0;
  d.hpm_engaged = hyd && !d.standstill && problem_.hpm().clutch_engaged(d.hpm_speed);
  const double hr = d.hpm_engaged ? cfg.hpm.gear_ratio : 0.0;
  const double fl = road_load_force(vp, vp.mass, d.speed);
  d.gears = gears_;
  for (std::size_t g = 0; g < gears_; ++g) {
    const auto demand = [&](bool engine, double hpm_ratio) {
      return d.standstill ? 0.0 : wheel_torque_demand(vp, dl, vp.mass, g, engine, hpm_ratio, d.accel, fl);
    };
    d.torque_closed[g] = demand(true, hr);
    d.torque_open[g] = demand(false, hr);
    d.torque_closed_x0[g] = demand(true, 0.0);
    d.torque_open_x0[g] = demand(false, 0.0);
  }
  d.envelope_force = envelope_force(d.speed);
  return d;
}

double Plant::gear_force_max(int gear, double v) const {
  const VehicleConfig& cfg = problem_.vehicle();
  const DrivelineParams& dl = cfg.driveline;
  const std::size_t g = static_cast<std::size_t>(gear - 1);
  const EngineModel& e = problem_.engine();
  const double we = dl.final_drive_ratio * v / cfg.vehicle.wheel_radius * dl.gear_ratios[g];
  if (we > e.max_speed()) return 0.0;
  const double t = e.max_torque(std::max(we, e.idle_speed()));
  return machine_to_wheel_torque(t, dl.gear_ratios[g] * dl.final_drive_ratio,
                                 dl.gear_efficiencies[g] * dl.final_drive_efficiency) /
         cfg.vehicle.wheel_radius;
}

double Plant::envelope_force(double v) const {
  double best = 0.0;
  for (std::size_t g = 1; g <= gears_; ++g) best = std::max(best, gear_force_max(static_cast<int>(g), v));
  return best;
}

double Plant::pedal(const StepDemand& d, int gear) const {
  if (d.standstill || d.envelope_force <= 0.0) return 0.0;
  const double f = d.torque_closed[static_cast<std::size_t>(gear - 1)] / problem_.vehicle().vehicle.wheel_radius;
  return std::clamp(f / d.envelope_force, 0.0, 1.0);
}

double Plant::pressure_after(const StepDemand& d, double p, double x) const {
  if (!d.hpm_engaged || x == 0.0) return p;  // declutched, valve closed
  const double dp = pressure_difference(problem_.hpa(), problem_.lpa(), p);
  const HpmPoint h = problem_.hpm().evaluate(x, dp, d.hpm_speed);
  return problem_.hpa().pressure_after_oil_flow(p, -h.flow_from_hpa * d.dt);
}

double Plant::max_motor_displacement(const StepDemand& d, double p, double floor) const {
  if (!d.hpm_engaged) return 0.0;
  const double pf = std::max(floor, p_min_);
  if (pressure_after(d, p, 1.0) >= pf) return 1.0;
  double lo = 0.0, hi = 1.0;  // p_next decreases with x
  if (!(pressure_after(d, p, 1e-9) >= pf)) return 0.0;
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (lo + hi);
    (pressure_after(d, p, m) >= pf ? lo : hi) = m;
  }
  return lo;
}

double Plant::max_pump_displacement(const StepDemand& d, double p) const {
  if (!d.hpm_engaged) return 0.0;
  if (pressure_after(d, p, -1.0) <= p_max_) return -1.0;
  double lo = -1.0, hi = 0.0;  // p_next increases as x goes down
  if (!(pressure_after(d, p, -1e-9) <= p_max_)) return 0.0;
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (lo + hi);
    (pressure_after(d, p, m) <= p_max_ ? hi : lo) = m;
  }
  return hi;
}

double Plant::hpm_wheel_torque(const StepDemand& d, double p, double x) const {
  if (!d.hpm_engaged || x == 0.0) return 0.0;  // declutched
  const VehicleConfig& cfg = problem_.vehicle();
  const double dp = pressure_difference(problem_.hpa(), problem_.lpa(), p);
  const double t = problem_.hpm().evaluate(x, dp, d.hpm_speed).torque_shaft;
  return machine_to_wheel_torque(t, cfg.hpm.gear_ratio * cfg.driveline.final_drive_ratio,
                                 cfg.hpm.gear_efficiency * cfg.driveline.final_drive_efficiency);
}

double Plant::displacement_for_wheel_torque(const StepDemand& d, double p, double wheel_torque, bool* saturated) const {
  if (saturated) *saturated = !d.hpm_engaged;
  if (!d.hpm_engaged) return 0.0;
  const VehicleConfig& cfg = problem_.vehicle();
  const double dp = pressure_difference(problem_.hpa(), problem_.lpa(), p);
  const double t = wheel_to_machine_torque(wheel_torque, cfg.hpm.gear_ratio * cfg.driveline.final_drive_ratio,
                                           cfg.hpm.gear_efficiency * cfg.driveline.final_drive_efficiency);
  const HpmDisplacement r = problem_.hpm().displacement_for_torque(t, dp, d.hpm_speed);
  if (saturated) *saturated = r.saturated;
  return r.x;
}

}  // namespace hhv::ctl
