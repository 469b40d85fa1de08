// PID controller of the mode switch (thesis §5.3 phases 3 and 4: engine speed, Fig. 5.4, and the
// HPM's feedback on vehicle speed, eq (5.28) and Fig. 5.5), in parallel form with a filtered
// derivative and output limits:
//
//   e = r − y,   v = e (derivative on error) or −y (on measurement: no kick on setpoint steps),
//   D = s/(T_f s + 1) · v,          i.e. ẋ_f = (v − x_f)/T_f, D = (v − x_f)/T_f,
//   u_lin = k_p e + I + k_d D,      u = clamp(u_lin, u_min, u_max),
//   İ = k_i e + k_t (u − u_lin)     (back-calculation: the integrator is pulled back while u saturates)
//   İ = 0 while u_lin is beyond a limit and k_i e pushes further out, else k_i e  (conditional integration)
//   İ = k_i e                       (none).
//
// The state (I, x_f) is PidState. Two ways to run it: a simulator that integrates the plant with
// CVODE carries the state among its own and calls output() and derivatives(); a sampled loop calls
// update(), which advances the filter by backward Euler (stable for every dt, the exact filter as
// dt → 0) and then the integrator by forward Euler from the step's output, as a sampled PID does
// (with back-calculation the integrator is stable for dt < 2/k_t). No allocation, no exceptions
// after construction.
#pragma once

#include <limits>

namespace hhv::control {

enum class DerivativeOn { Measurement, Error };
enum class AntiWindup { None, BackCalculation, ConditionalIntegration };

/// Gains in output units per unit of the error (k_i per second, k_d times seconds).
struct PidParams {
  double kp = 1.0;            ///< proportional gain
  double ki = 0.0;            ///< 1/s, integral gain
  double kd = 0.0;            ///< s, derivative gain
  double filter_time = 0.01;  ///< s, T_f of the derivative's first-order filter, > 0
  DerivativeOn derivative_on = DerivativeOn::Measurement;
  double output_min = -std::numeric_limits<double>::infinity();
  double output_max = std::numeric_limits<double>::infinity();
  AntiWindup anti_windup = AntiWindup::BackCalculation;
  double tracking_gain = 1.0;  ///< 1/s, k_t of the back-calculation, > 0
  /// @throws InputError naming the field: gains not finite, filter_time ≤ 0, output_min ≥ output_max,
  ///         tracking_gain ≤ 0 (with back-calculation).
  void validate() const;
};

/// The controller's state: I in output units, x_f in units of v.
struct PidState {
  double integral = 0.0;
  double filter = 0.0;
};

class Pid {
 public:
  /// @throws InputError if params.validate() fails.
  explicit Pid(const PidParams& params);

  const PidParams& params() const { return p_; }

  // ---- continuous form, for a simulator that integrates the state ------------------------------
  /// The state that starts at setpoint r and measurement y without a derivative kick (x_f = v).
  PidState initial_state(double setpoint, double measurement, double integral = 0.0) const noexcept;
  /// u, limited.
  double output(const PidState& x, double setpoint, double measurement) const noexcept;
  /// (İ, ẋ_f) at the state x.
  PidState derivatives(const PidState& x, double setpoint, double measurement) const noexcept;

  // ---- sampled form ----------------------------------------------------------------------------
  /// Sets the held state to initial_state(setpoint, measurement, integral).
  void reset(double setpoint, double measurement, double integral = 0.0) noexcept;
  /// One sample dt > 0 [s] later: filter, output, then integrator; returns u.
  double update(double setpoint, double measurement, double dt) noexcept;
  const PidState& state() const { return x_; }

 private:
  double signal(double setpoint, double measurement) const noexcept;
  double unlimited(const PidState& x, double error, double v) const noexcept;
  double limit(double u) const noexcept;
  double integral_rate(double error, double u, double u_lin) const noexcept;

  PidParams p_;
  PidState x_;
};

}  // namespace hhv::control
