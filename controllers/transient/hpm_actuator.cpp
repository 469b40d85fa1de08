#include "controllers/transient/hpm_actuator.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::transient {

void HpmActuatorParams::validate() const {
  auto positive = [](const char* name, double v) {
    if (!(v > 0.0)) throw ParameterError(name, format_printf("%s = %g must be > 0", name, v));
  };
  positive("spool_mass", spool_mass);
  positive("spool_damping", spool_damping);
  positive("spool_stiffness", spool_stiffness);
  positive("solenoid_gain", solenoid_gain);
  positive("current_max", current_max);
  positive("discharge_coefficient", discharge_coefficient);
  positive("port_width", port_width);
  positive("oil_density", oil_density);
  positive("laminar_pressure", laminar_pressure);
  positive("bulk_modulus", bulk_modulus);
  positive("piston_area", piston_area);
  positive("chamber_volume", chamber_volume);
  positive("leakage_resistance", leakage_resistance);
  positive("swashplate_inertia", swashplate_inertia);
  positive("lever_arm", lever_arm);
  positive("position_gain", position_gain);
  if (!(supply_pressure > tank_pressure && tank_pressure >= 0.0))
    throw ParameterError("supply_pressure", format_printf("supply_pressure = %g Pa must exceed tank_pressure = %g Pa >= 0",
                                                          supply_pressure, tank_pressure));
  if (!(angle_max > 0.0 && angle_max < 0.7))
    throw ParameterError("angle_max", format_printf("angle_max = %g rad must be in (0, 0.7)", angle_max));
  if (!(reset_stiffness >= 0.0 && swashplate_damping >= 0.0 && rate_gain >= 0.0))
    throw ParameterError("reset_stiffness", "reset_stiffness, swashplate_damping and rate_gain must be >= 0");
  // The stroke must fit in the chambers: V_1,2 = V_i ± A_p r_sw α stays positive.
  if (!(piston_area * lever_arm * angle_max < chamber_volume))
    throw ParameterError("chamber_volume", "chamber_volume must exceed the piston's swept volume A_p r_sw α_max");
}

HpmActuator::HpmActuator(const HpmActuatorParams& params) : p_(params) {
  p_.validate();
  tan_max_ = std::tan(p_.angle_max);
}

double HpmActuator::angle_for(double x) const { return std::atan(std::clamp(x, -1.0, 1.0) * tan_max_); }

double HpmActuator::displacement(std::span<const double> s) const {
  return std::clamp(std::tan(s[4]) / tan_max_, -1.0, 1.0);
}

double HpmActuator::current(std::span<const double> s, double x_cmd) const {
  const double i = p_.position_gain * (s[4] - angle_for(x_cmd)) + p_.rate_gain * s[5];
  return std::clamp(i, -p_.current_max, p_.current_max);
}

// Eq (2.4)–(2.7): Q = C_v w |x| √(2|Δp|/ρ) sgn Δp, laminar below laminar_pressure.
double HpmActuator::gap_flow(double opening, double dp) const {
  const double k = p_.discharge_coefficient * p_.port_width * opening;
  const double a = std::abs(dp);
  if (a >= p_.laminar_pressure) return std::copysign(k * std::sqrt(2.0 * a / p_.oil_density), dp);
  return k * std::sqrt(2.0 * p_.laminar_pressure / p_.oil_density) * dp / p_.laminar_pressure;
}

void HpmActuator::rest_state(std::span<double> s) const {
  s[0] = s[1] = s[4] = s[5] = 0.0;
  s[2] = s[3] = 0.5 * (p_.supply_pressure + p_.tank_pressure);
}

void HpmActuator::derivatives(std::span<const double> s, double x_cmd, std::span<double> d) const {
  const double x_sp = s[0], v_sp = s[1], p1 = s[2], p2 = s[3], alpha = s[4], rate = s[5];
  // Eq (2.3): the spool.
  d[0] = v_sp;
  d[1] = (p_.solenoid_gain * current(s, x_cmd) - p_.spool_damping * v_sp - p_.spool_stiffness * x_sp) / p_.spool_mass;
  // Eq (2.4)–(2.7): x_sp > 0 opens a (1 → tank) and c (supply → 2); x_sp < 0 opens b and d.
  const double open_pos = std::max(x_sp, 0.0), open_neg = std::max(-x_sp, 0.0);
  const double qa = gap_flow(open_pos, p1 - p_.tank_pressure);
  const double qb = gap_flow(open_neg, p_.supply_pressure - p1);
  const double qc = gap_flow(open_pos, p_.supply_pressure - p2);
  const double qd = gap_flow(open_neg, p2 - p_.tank_pressure);
  // Eq (2.8)–(2.12) in derivative form; x_p = r_sw α.
  const double xp = p_.lever_arm * alpha, xp_dot = p_.lever_arm * rate;
  const double pc = p1 - p2;
  const double v1 = p_.chamber_volume + p_.piston_area * xp, v2 = p_.chamber_volume - p_.piston_area * xp;
  d[2] = p_.bulk_modulus / v1 * (qb - qa - p_.piston_area * xp_dot - pc / p_.leakage_resistance);
  d[3] = p_.bulk_modulus / v2 * (qc - qd + p_.piston_area * xp_dot + pc / p_.leakage_resistance);
  // Eq (2.13): the swashplate (M_sw = 0).
  d[4] = rate;
  d[5] = (pc * p_.piston_area * p_.lever_arm - p_.reset_stiffness * alpha - p_.swashplate_damping * rate) /
         p_.swashplate_inertia;
}

}  // namespace hhv::transient
