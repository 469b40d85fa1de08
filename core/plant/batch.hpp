// VehiclePlant's batched form: the step physics of core/plant/vehicle_plant.hpp over a slab of S HPA
// pressures, in loops over contiguous arrays the compiler vectorizes (the DP's hot loop). Inline,
// so that a DP adapter including this header gets the loops inlined into its evaluate(); every
// translation unit that calls these functions includes it. Bitwise the same arithmetic for any S,
// so results do not depend on how the DP engine blocks its states.
#pragma once

#include <algorithm>

#include "core/plant/vehicle_plant.hpp"

namespace hhv::plant {

inline void VehiclePlant::accumulator_state(std::size_t S, const double* pressure, double* oil_volume,
                                            double* pressure_diff) const {
  for (std::size_t s = 0; s < S; ++s) {
    oil_volume[s] = hydraulics_ ? hpa_.oil_volume(pressure[s]) : 0.0;
    pressure_diff[s] = hydraulics_ ? pressure_difference(hpa_, lpa_, pressure[s]) : 0.0;
  }
}

inline void VehiclePlant::hpm_linear_coefficients(const StepPhysics& c, std::size_t S, const double* dp,
                                                  const HpmLinear& k) const {
  for (std::size_t s = 0; s < S; ++s) {
    const HpmPoint p1 = hpm_.evaluate(1.0, dp[s], c.hpm_speed), ph = hpm_.evaluate(0.5, dp[s], c.hpm_speed);
    const HpmPoint n1 = hpm_.evaluate(-1.0, dp[s], c.hpm_speed), nh = hpm_.evaluate(-0.5, dp[s], c.hpm_speed);
    k.torque_b_pos[s] = 2.0 * (p1.torque_shaft - ph.torque_shaft);
    k.torque_a_pos[s] = p1.torque_shaft - k.torque_b_pos[s];
    k.flow_b_pos[s] = 2.0 * (p1.flow_from_hpa - ph.flow_from_hpa);
    k.flow_a_pos[s] = p1.flow_from_hpa - k.flow_b_pos[s];
    k.torque_b_neg[s] = -2.0 * (n1.torque_shaft - nh.torque_shaft);  // T(x) = a + b x, b from x = −1, −½
    k.torque_a_neg[s] = n1.torque_shaft + k.torque_b_neg[s];
    k.flow_b_neg[s] = -2.0 * (n1.flow_from_hpa - nh.flow_from_hpa);
    k.flow_a_neg[s] = n1.flow_from_hpa + k.flow_b_neg[s];
  }
}

inline std::size_t VehiclePlant::hpm_row(const StepPhysics& c, double x, std::size_t S, const HpmLinear& k,
                                         const double* __restrict oil_volume, double* __restrict hpm_wheel,
                                         double* __restrict pressure_next) const {
  const bool pos = x > 0.0;
  const double* ta = pos ? k.torque_a_pos : k.torque_a_neg;
  const double* tb = pos ? k.torque_b_pos : k.torque_b_neg;
  const double* qa = pos ? k.flow_a_pos : k.flow_a_neg;
  const double* qb = pos ? k.flow_b_pos : k.flow_b_neg;
  const double drive = c.hpm_to_wheel_drive, overrun = c.hpm_to_wheel_overrun, dt = c.dt;
  const double* table = pressure_table_.data();
  const double vlo = table_volume_lo_, vinv = table_inverse_step_;
  const double tlast = static_cast<double>(pressure_table_.size()) - 1.0;
  const std::size_t ilast = pressure_table_.size() >= 2 ? pressure_table_.size() - 2 : 0;
  const double below = pressure_min_ - 1e6, above = pressure_max_ + 1e6;
  const double lo = pressure_min_, hi = pressure_max_;
  std::size_t outside = 0;
  for (std::size_t s = 0; s < S; ++s) {
    const double T = ta[s] + tb[s] * x;
    const double q = qa[s] + qb[s] * x;
    hpm_wheel[s] = T * (T >= 0.0 ? drive : overrun);
    const double t = (oil_volume[s] - q * dt - vlo) * vinv;
    double pn;
    if (t >= 0.0 && t <= tlast) {
      std::size_t j = static_cast<std::size_t>(t);
      j = j < ilast ? j : ilast;
      const double f = t - static_cast<double>(j);
      pn = table[j] + f * (table[j + 1] - table[j]);
    } else {
      pn = t < 0.0 ? below : above;
    }
    pressure_next[s] = pn;
    outside += !(pn >= lo && pn <= hi);
  }
  return outside;
}

inline void VehiclePlant::engine_fuel(const StepPhysics& c, std::size_t g, bool hpm_engaged, std::size_t S,
                                      const double* __restrict hpm_wheel, double* __restrict fuel) const {
  if (!c.gear_allowed[g]) {
    std::fill_n(fuel, S, kInf);
    return;
  }
  const double demand_coupled = c.wheel_demand(g, true, hpm_engaged);
  const double demand_declutched = c.wheel_demand(g, false, hpm_engaged);
  const double drive = c.wheel_to_engine_drive[g], overrun = c.wheel_to_engine_overrun[g];
  const double torque_max = c.engine_torque_max[g], drag = c.engine_drag[g];
  // T_e < 0 as EngineModel::fuel_rate: idle fuel while idling (launch on the slipping clutch, or at
  // idle speed), else the Willans line from the row's 0 N·m fuel down to the fuel cut at T_drag
  const bool idling = c.clutch_slips[g] || c.engine_speed[g] <= engine_.idle_speed();
  const double declutched = c.declutched_fuel;
  const double inv = c.fuel_row_inverse_step;
  const double* row = c.fuel_row[g];
  const std::size_t nt = fuel_torques_.size();
  for (std::size_t s = 0; s < S; ++s) {
    const double rest = demand_coupled - hpm_wheel[s];
    const double te = rest * (rest >= 0.0 ? drive : overrun);
    double coupled;
    if (te > torque_max) {
      coupled = kInf;
    } else if (te < 0.0) {
      coupled = idling ? c.idle_fuel : (te <= drag ? 0.0 : row[0] * ((te - drag) / -drag));
    } else {
      const double t = te * inv;
      std::size_t j = static_cast<std::size_t>(t);
      j = j < nt - 2 ? j : nt - 2;
      const double f = t - static_cast<double>(j);
      coupled = row[j] + f * (row[j + 1] - row[j]);
    }
    const double off = demand_declutched - hpm_wheel[s] <= 0.0 ? declutched : kInf;
    fuel[s] = off <= coupled ? off : coupled;
  }
}

inline double VehiclePlant::table_pressure_after(double p, double dv) const {
  const double t = (hpa_.oil_volume(p) + dv - table_volume_lo_) * table_inverse_step_;
  const double last = static_cast<double>(pressure_table_.size() - 1);
  if (!(t >= 0.0 && t <= last)) return t < 0.0 ? pressure_min_ - 1e6 : pressure_max_ + 1e6;
  const std::size_t i = std::min(static_cast<std::size_t>(t), pressure_table_.size() - 2);
  const double f = t - static_cast<double>(i);
  return pressure_table_[i] + f * (pressure_table_[i + 1] - pressure_table_[i]);
}

}  // namespace hhv::plant
