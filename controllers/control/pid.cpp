#include "controllers/control/pid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::control {

void PidParams::validate() const {
  auto finite = [](double v, const char* key) {
    HHV_THROW_UNLESS(std::isfinite(v), std::string("pid: ") + key + " = " + format_number(v) + " must be finite");
  };
  finite(kp, "kp");
  finite(ki, "ki");
  finite(kd, "kd");
  HHV_THROW_UNLESS(std::isfinite(filter_time) && filter_time > 0.0,
                   "pid: filter_time = " + format_number(filter_time) + " must be > 0");
  HHV_THROW_UNLESS(output_min < output_max, "pid: output_min = " + format_number(output_min) +
                                                " must be < output_max = " + format_number(output_max));
  HHV_THROW_UNLESS(anti_windup != AntiWindup::BackCalculation || (std::isfinite(tracking_gain) && tracking_gain > 0.0),
                   "pid: tracking_gain = " + format_number(tracking_gain) + " must be > 0");
}

Pid::Pid(const PidParams& params) : p_(params) { p_.validate(); }

double Pid::signal(double setpoint, double measurement) const noexcept {
  return p_.derivative_on == DerivativeOn::Error ? setpoint - measurement : -measurement;
}

double Pid::unlimited(const PidState& x, double error, double v) const noexcept {
  return p_.kp * error + x.integral + p_.kd * (v - x.filter) / p_.filter_time;
}

double Pid::limit(double u) const noexcept { return std::clamp(u, p_.output_min, p_.output_max); }

double Pid::integral_rate(double error, double u, double u_lin) const noexcept {
  const double rate = p_.ki * error;
  switch (p_.anti_windup) {
    case AntiWindup::BackCalculation: return rate + p_.tracking_gain * (u - u_lin);
    case AntiWindup::ConditionalIntegration:
      return (u_lin > p_.output_max && rate > 0.0) || (u_lin < p_.output_min && rate < 0.0) ? 0.0 : rate;
    case AntiWindup::None: break;
  }
  return rate;
}

PidState Pid::initial_state(double setpoint, double measurement, double integral) const noexcept {
  return {integral, signal(setpoint, measurement)};
}

double Pid::output(const PidState& x, double setpoint, double measurement) const noexcept {
  return limit(unlimited(x, setpoint - measurement, signal(setpoint, measurement)));
}

PidState Pid::derivatives(const PidState& x, double setpoint, double measurement) const noexcept {
  const double error = setpoint - measurement, v = signal(setpoint, measurement);
  const double u_lin = unlimited(x, error, v);
  return {integral_rate(error, limit(u_lin), u_lin), (v - x.filter) / p_.filter_time};
}

void Pid::reset(double setpoint, double measurement, double integral) noexcept {
  x_ = initial_state(setpoint, measurement, integral);
}

double Pid::update(double setpoint, double measurement, double dt) noexcept {
  HHV_ASSERT(dt > 0.0);
  const double error = setpoint - measurement, v = signal(setpoint, measurement);
  x_.filter = (p_.filter_time * x_.filter + dt * v) / (p_.filter_time + dt);  // backward Euler
  const double u_lin = unlimited(x_, error, v);
  const double u = limit(u_lin);
  x_.integral += dt * integral_rate(error, u, u_lin);
  return u;
}

}  // namespace hhv::control
