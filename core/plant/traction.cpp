// VehiclePlant's scalar helpers for causal strategies: what the HPM can do at the actual pressure
// without leaving [pressure_min, pressure_max], and the engine's full-load traction envelope (the
// driver's pedal reference). Same core models as operating_point(), and the one scalar HPM step
// (hpm_step) it uses too.
#include <algorithm>
#include <cmath>

#include "core/plant/vehicle_plant.hpp"
#include "core/vehicle.hpp"

namespace hhv::plant {

VehiclePlant::HpmStep VehiclePlant::hpm_step(const StepPhysics& d, double p, double x) const {
  HpmStep h;
  h.flow = hpm_.evaluate(x, pressure_difference(hpa_, lpa_, p), d.hpm_speed);
  const double dv = -h.flow.flow_from_hpa * d.dt;
  h.pressure_next = hpa_.pressure_after_oil_flow(p, dv);
  h.pressure_difference = mean_pressure_difference(hpa_, lpa_, p, dv);
  h.torque = hpm_.evaluate(x, h.pressure_difference, d.hpm_speed);
  return h;
}

double VehiclePlant::pressure_after(const StepPhysics& d, double p, double x) const {
  if (!d.hpm_can_engage || x == 0.0) return p;  // declutched, valve closed
  return hpm_step(d, p, x).pressure_next;
}

double VehiclePlant::max_motor_displacement(const StepPhysics& d, double p, double floor) const {
  if (!d.hpm_can_engage) return 0.0;
  const double pf = std::max(floor, pressure_min_);
  if (pressure_after(d, p, 1.0) >= pf) return 1.0;
  double lo = 0.0, hi = 1.0;  // the next pressure decreases with x
  if (!(pressure_after(d, p, 1e-9) >= pf)) return 0.0;
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (lo + hi);
    (pressure_after(d, p, m) >= pf ? lo : hi) = m;
  }
  return lo;
}

double VehiclePlant::max_pump_displacement(const StepPhysics& d, double p) const {
  if (!d.hpm_can_engage) return 0.0;
  double x = -1.0;
  if (!(pressure_after(d, p, -1.0) <= pressure_max_)) {
    double lo = -1.0, hi = 0.0;  // the next pressure increases as x goes down
    if (!(pressure_after(d, p, -1e-9) <= pressure_max_)) return 0.0;
    for (int i = 0; i < 60; ++i) {
      const double m = 0.5 * (lo + hi);
      (pressure_after(d, p, m) <= pressure_max_ ? hi : lo) = m;
    }
    x = hi;
  }
  // the braking constraint: a hair inside it, so that the plant's test holds despite rounding
  if (d.regen_wheel_torque_min > -kInf && hpm_wheel_torque(d, p, x) < d.regen_wheel_torque_min)
    x = std::min(0.0, displacement_for_wheel_torque(d, p, d.regen_wheel_torque_min * (1.0 - 1e-9)));
  return x;
}

double VehiclePlant::engine_to_wheel(std::size_t g, double engine_torque) const {
  const DrivelineParams& dl = config_.driveline;
  return machine_to_wheel_torque(engine_torque, dl.gear_ratios[g] * dl.final_drive_ratio,
                                 dl.gear_efficiencies[g] * dl.final_drive_efficiency);
}

double VehiclePlant::hpm_to_wheel(double hpm_torque) const {
  const DrivelineParams& dl = config_.driveline;
  return machine_to_wheel_torque(hpm_torque, config_.hpm.gear_ratio * dl.final_drive_ratio,
                                 config_.hpm.gear_efficiency * dl.final_drive_efficiency);
}

double VehiclePlant::hpm_wheel_torque(const StepPhysics& d, double p, double x) const {
  if (!d.hpm_can_engage || x == 0.0) return 0.0;  // declutched
  return hpm_to_wheel(hpm_step(d, p, x).torque.torque_shaft);
}

double VehiclePlant::hpm_full_wheel_torque(double p, double v) const {
  const double w = hpm_.speed_from_driveshaft(config_.driveline.final_drive_ratio * v / config_.vehicle.wheel_radius);
  if (!hydraulics_ || !hpm_.clutch_engaged(w)) return 0.0;
  return hpm_to_wheel(hpm_.evaluate(1.0, pressure_difference(hpa_, lpa_, p), w).torque_shaft);
}

double VehiclePlant::displacement_for_wheel_torque(const StepPhysics& d, double p, double wheel_torque,
                                                   bool* saturated) const {
  if (saturated) *saturated = !d.hpm_can_engage;
  if (!d.hpm_can_engage) return 0.0;
  const DrivelineParams& dl = config_.driveline;
  const double t = wheel_to_machine_torque(wheel_torque, config_.hpm.gear_ratio * dl.final_drive_ratio,
                                           config_.hpm.gear_efficiency * dl.final_drive_efficiency);
  // The torque acts at the step's mean Δp, which moves with x through the flow: a fixed point from
  // the start-of-step Δp (each pass shrinks the error about tenfold: ∂Δp_eff/∂x is small).
  HpmDisplacement r = hpm_.displacement_for_torque(t, pressure_difference(hpa_, lpa_, p), d.hpm_speed);
  for (int i = 0; i < 50 && r.x != 0.0; ++i) {
    const HpmDisplacement next = hpm_.displacement_for_torque(t, hpm_step(d, p, r.x).pressure_difference, d.hpm_speed);
    const bool converged = std::abs(next.x - r.x) <= 1e-15;
    r = next;
    if (converged) break;
  }
  if (saturated) *saturated = r.saturated;
  return r.x;
}

double VehiclePlant::gear_force_max(int gear, double v) const {
  const DrivelineParams& dl = config_.driveline;
  const std::size_t g = static_cast<std::size_t>(gear - 1);
  const double we = dl.final_drive_ratio * v / config_.vehicle.wheel_radius * dl.gear_ratios[g];
  if (we > engine_.max_speed()) return 0.0;
  const double t = engine_.max_torque(std::max(we, engine_.idle_speed()));
  return engine_to_wheel(g, t) / config_.vehicle.wheel_radius;
}

double VehiclePlant::envelope_force(double v) const {
  double best = 0.0;
  for (std::size_t g = 1; g <= gear_count_; ++g) best = std::max(best, gear_force_max(static_cast<int>(g), v));
  return best;
}

double VehiclePlant::pedal(const StepPhysics& d, int gear) const {
  if (d.standstill || d.envelope_force <= 0.0) return 0.0;
  const double f = d.wheel_demand(static_cast<std::size_t>(gear - 1), true, true) / config_.vehicle.wheel_radius;
  return std::clamp(f / d.envelope_force, 0.0, 1.0);
}

}  // namespace hhv::plant
