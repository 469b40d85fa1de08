// VehiclePlant: which steps the powertrain can follow at all, and the demand capping of
// PlantOptions::cap_demand (engine alone at full load in its best gear, eq 2.1–2.2 solved for a).
#include <algorithm>
#include <cstdio>

#include "core/plant/vehicle_plant.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"

namespace hhv::plant {

void VehiclePlant::cap_accelerations() {
  StepPhysics c;
  const DrivelineParams& dl = config_.driveline;
  const VehicleParams& vp = config_.vehicle;
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    compute_step(k, c, false);
    if (c.standstill) continue;
    double a_best = -kInf;
    bool ok = false;
    const double road_load = road_load_force(vp, vp.mass, c.speed);
    for (std::size_t g = 0; g < gear_count_; ++g) {
      if (!c.gear_allowed[g]) continue;
      // engine alone (the PHHV and the original get the same trace): HPM clutch open, its inertia not in δ
      const double cap = engine_to_wheel(g, c.engine_torque_max[g]);
      if (c.wheel_demand(g, true, false) <= cap) ok = true;
      const double delta = rotational_inertia_factor(vp, dl, vp.mass, g, true, 0.0);
      a_best = std::max(a_best, (cap / vp.wheel_radius - road_load) / (delta * vp.mass));
    }
    if (ok || !(a_best > -kInf)) continue;
    accel_[k] = a_best - 1e-9;  // may be < 0: beyond top speed the vehicle slows at full load
    capped_.push_back(k);
  }
}

std::string VehiclePlant::describe_step(std::size_t k) const {
  const CycleStep& st = steps_[k];
  char b[256];
  std::snprintf(b, sizeof b, "step %zu (t = %.0f s, %.1f -> %.1f km/h, a = %.2f m/s^2)", k, st.t_s,
                units::mps_to_kmh(st.v0_mps), units::mps_to_kmh(st.v1_mps), st.accel_mps2);
  return b;
}

std::optional<std::string> VehiclePlant::capability_check() const {
  StepPhysics c;
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    step(k, c, false);
    if (c.standstill) continue;
    // best HPM wheel torque: full displacement at the highest pressure
    const double hpm_best = c.hpm_can_engage ? hpm_full_wheel_torque(pressure_max_, c.speed) : 0.0;
    // engine declutched (the AMT in neutral: any speed)
    bool ok = c.wheel_demand(0, false, true) - hpm_best <= 0.0 || c.wheel_demand(0, false, false) <= 0.0;
    bool any_gear = false;
    double best = -kInf, demand = 0.0;
    for (std::size_t g = 0; g < gear_count_ && !ok; ++g) {
      if (!c.gear_allowed[g]) continue;  // the engine would overspeed coupled in this gear
      any_gear = true;
      const double engine = engine_to_wheel(g, c.engine_torque_max[g]);
      const double cap = engine + hpm_best;
      if (c.wheel_demand(g, true, true) <= cap || c.wheel_demand(g, true, false) <= engine)
        ok = true;  // with the HPM, or alone
      if (cap - c.wheel_demand(g, true, true) > best - demand) {
        best = cap;
        demand = c.wheel_demand(g, true, true);
      }
    }
    if (ok) continue;
    if (!any_gear) return describe_step(k) + ": the engine exceeds its maximum speed in every gear";
    char b[200];
    std::snprintf(b, sizeof b, ": wheel torque demand %.0f N*m above the %s capability %.0f N*m at %.1f km/h", demand,
                  hydraulics_ ? "engine + HPM" : "engine's", best, units::mps_to_kmh(c.speed));
    return describe_step(k) + b;
  }
  return std::nullopt;
}

}  // namespace hhv::plant
