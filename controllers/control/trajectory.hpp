// Reference trajectories of the mode switch and the gear shift.
//
// Cubic: the third-order blend of thesis eq (5.24)–(5.26) and (6.11)–(6.12), from a to b over
// [t_i, t_i + Δt] with zero slope at both ends,
//
//   y(t) = b + (a − b)(1 − 3s² + 2s³),   s = (t − t_i)/Δt clamped to [0, 1],
//   ẏ(t) = 6 (b − a) s (1 − s)/Δt        (largest at s = ½: 1.5 (b − a)/Δt; 0 outside the window).
//
// The thesis's trajectories are Cubic(a, b, t_i, Δt) with (a, b) =
//   (5.24) engine clutch torque, phase 3:      (T_c,init, T_c,tar)
//   (5.25) engine torque, phase 4:              (0, ΔT_e)
//   (5.26) HPM torque, phase 4:                 (ΔT_h, 0)
//   (6.11) engine torque, shift torque transfer: (T_ei, 0)
//   (6.12) HPM torque, shift torque transfer:    (0, T_ei i_g/i_h)
//
// RateLimiter: the throttle-rate limit K of §5.4 (Fig. 5.6): the output follows the input with
// |dy/dt| ≤ K. Sampled: y ← y + clamp(u − y, −K dt, K dt), exact for any dt. Continuous: the ideal
// limiter ẏ = K sign(u − y) is discontinuous where y meets u, which makes a variable-step integrator
// chatter; the continuous form is instead a first-order lag of tracking time T whose rate saturates,
// ẏ = clamp((u − y)/T, −K, K): a ramp at exactly K while |u − y| > K T, then an exponential of
// time constant T onto u (it trails an input ramp slower than K by T times its slope).
#pragma once

namespace hhv::control {

class Cubic {
 public:
  /// From `from` at t = start_time [s] to `to` at start_time + duration.
  /// @throws InputError unless all are finite and duration > 0.
  Cubic(double from, double to, double start_time, double duration);

  /// y(t): `from` before the window, `to` after it.
  double value(double t) const noexcept;
  /// dy/dt [unit/s]: 0 outside the window and at its ends.
  double derivative(double t) const noexcept;

  double from() const noexcept { return a_; }
  double to() const noexcept { return b_; }
  double start_time() const noexcept { return t0_; }
  double end_time() const noexcept { return t0_ + dt_; }

 private:
  double fraction(double t) const noexcept;

  double a_, b_, t0_, dt_;
};

class RateLimiter {
 public:
  /// max_rate K > 0 [unit/s]; tracking_time T > 0 [s] of the continuous form.
  /// @throws InputError unless both are finite and > 0.
  explicit RateLimiter(double max_rate, double tracking_time = 1e-3);

  double max_rate() const noexcept { return k_; }
  double tracking_time() const noexcept { return t_; }

  // ---- sampled form ----------------------------------------------------------------------------
  void reset(double output) noexcept { y_ = output; }
  /// The output after dt > 0 [s] with the input held at `input`.
  double step(double input, double dt) noexcept;
  double value() const noexcept { return y_; }

  // ---- continuous form -------------------------------------------------------------------------
  /// dy/dt = clamp((input − output)/T, −K, K).
  double derivative(double output, double input) const noexcept;

 private:
  double k_, t_;
  double y_ = 0.0;
};

}  // namespace hhv::control
