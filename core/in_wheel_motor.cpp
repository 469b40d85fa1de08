#include "core/in_wheel_motor.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/range.hpp"

namespace hhv {

void InWheelMotorParams::validate() const {
  using units::kKW;
  // Physical ranges: in-wheel motors of road vehicles (Protean's 1250 N·m, 80 kW, 36 kg; truck hub
  // motors a few kN·m); each loss term bounded far above any such machine's.
  require_in_range("iem.torque_max_Nm", torque_max, Range::open_closed(0.0, 10000.0));
  require_in_range("iem.power_max_kW", power_max, Range::open_closed(0.0, 1000.0), kKW);
  require_in_range("iem.torque_continuous_Nm", torque_continuous, Range::open_closed(0.0, 10000.0));
  require_parameter(torque_continuous <= torque_max, "iem.torque_continuous_Nm", torque_continuous,
                    "<= iem.torque_max_Nm = " + format_number(torque_max));
  require_in_range("iem.power_continuous_kW", power_continuous, Range::open_closed(0.0, 1000.0), kKW);
  require_parameter(power_continuous <= power_max, "iem.power_continuous_kW", power_continuous / kKW,
                    "<= iem.power_max_kW = " + format_number(power_max / kKW));
  require_in_range("iem.speed_max_rpm", speed_max, Range::closed(100.0, 30000.0), units::kRpmToRadPerS);
  require_in_range("iem.mass_kg", mass, Range::closed(0.0, 500.0));
  require_in_range("iem.heat_rejection_continuous_kW", heat_rejection_continuous, Range::open_closed(0.0, 200.0), kKW);
  require_in_range("iem.inverter_loss_W_per_Nm", inverter_loss_per_torque, Range::closed(0.0, 100.0));
  require_in_range("iem.iron_hysteresis_loss_kW", iron_hysteresis_loss, Range::closed(0.0, 100.0), kKW);
  require_in_range("iem.iron_eddy_loss_kW", iron_eddy_loss, Range::closed(0.0, 100.0), kKW);
  require_in_range("iem.friction_torque_Nm", friction_torque, Range::closed(0.0, 1000.0));
  require_parameter(grid_speeds >= 3 && grid_speeds <= 1000, "iem.grid_speeds", grid_speeds, "in [3, 1000]");
  require_parameter(grid_torques >= 3 && grid_torques <= 1000, "iem.grid_torques", grid_torques, "in [3, 1000]");
}

double InWheelMotorParams::loss(double omega, double torque) const noexcept {
  const double w = std::abs(omega), t = std::abs(torque);
  const double x = w / speed_max;
  return copper_coefficient() * t * t + inverter_loss_per_torque * t + iron_hysteresis_loss * x +
         iron_eddy_loss * x * x + friction_torque * w;
}

ElectricMachineData in_wheel_motor_data(const InWheelMotorParams& p) {
  p.validate();
  ElectricMachineData d;
  d.name = "in_wheel";
  const auto nt = static_cast<std::size_t>(p.grid_torques);
  const auto grid = static_cast<std::size_t>(p.grid_speeds);
  for (std::size_t i = 0; i < grid; ++i) d.speed_axis.push_back(p.speed_max * static_cast<double>(i) / (grid - 1));
  // The corner speed is a node, so the interpolated limit has its kink where the physics has it.
  const double corner = p.power_max / p.torque_max;
  if (corner < p.speed_max) {
    const auto it = std::lower_bound(d.speed_axis.begin(), d.speed_axis.end(), corner);
    if (std::abs(*it - corner) > 1e-9 * p.speed_max && std::abs(*(it - 1) - corner) > 1e-9 * p.speed_max)
      d.speed_axis.insert(it, corner);
  }
  const std::size_t ns = d.speed_axis.size();
  for (std::size_t j = 0; j < nt; ++j) d.torque_axis.push_back(p.torque_max * static_cast<double>(j) / (nt - 1));
  d.efficiency.assign(ns * nt, 1.0);
  d.placeholder.assign(ns * nt, false);
  d.loss_power_W.assign(ns * nt, 0.0);
  for (std::size_t i = 0; i < ns; ++i) {
    for (std::size_t j = 0; j < nt; ++j) {
      const double w = d.speed_axis[i], t = d.torque_axis[j];
      d.loss_power_W[i * nt + j] = p.loss(w, t);
      // Undefined at zero mechanical power: the neighbour inside the grid, flagged.
      const double we = i == 0 ? d.speed_axis[1] : w, te = j == 0 ? d.torque_axis[1] : t;
      d.efficiency[i * nt + j] = te * we / (te * we + p.loss(we, te));
      d.placeholder[i * nt + j] = i == 0 || j == 0;
    }
    const double limit = d.speed_axis[i] > 0.0 ? std::min(p.torque_max, p.power_max / d.speed_axis[i]) : p.torque_max;
    d.max_torque_Nm.push_back(limit);
    d.max_generating_torque_Nm.push_back(limit);
  }
  d.generating_limit_measured = false;
  d.mass_kg = p.mass;
  d.power_peak = 0.0;
  for (std::size_t i = 0; i < ns; ++i) d.power_peak = std::max(d.power_peak, d.max_torque_Nm[i] * d.speed_axis[i]);
  d.validate();
  return d;
}

}  // namespace hhv
