// PID (controllers/control/pid.hpp) on a first-order plant τ ẏ = −y + K u, whose closed loops have
// closed forms: PI with the plant's pole cancelled (k_i = k_p/τ) gives y = r(1 − e^{−k_p K t/τ});
// P alone gives y = r k_p K/(1 + k_p K) · (1 − e^{−(1 + k_p K) t/τ}). The continuous form is
// integrated by RK4 (to ~1e-12), the sampled form runs with the plant discretized exactly (zero-order
// hold). Anti-windup: under a held saturation the integrator stays at its closed form (bounded) with
// back-calculation, at 0 with conditional integration, and grows as k_i e t without; on the plant it
// cuts the overshoot. The derivative filter turns a measurement step h into −k_d h/T_f e^{−t/T_f}
// (continuous) and −k_d h/(T_f + dt) (T_f/(T_f + dt))^{k−1} (sampled, backward Euler).
#include "controllers/control/pid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace hhv::control {
namespace {

constexpr double kTau = 2.0, kGain = 0.5;  // plant τ [s], K

struct Loop {
  double y;
  PidState x;
};

// d/dt of (y, I, x_f) with the plant τ ẏ = −y + K u
Loop rates(const Pid& pid, const Loop& s, double r) {
  const double u = pid.output(s.x, r, s.y);
  return {(-s.y + kGain * u) / kTau, pid.derivatives(s.x, r, s.y)};
}

Loop axpy(const Loop& s, double h, const Loop& d) {
  return {s.y + h * d.y, {s.x.integral + h * d.x.integral, s.x.filter + h * d.x.filter}};
}

Loop rk4_step(const Pid& pid, const Loop& s, double r, double h) {
  const Loop k1 = rates(pid, s, r);
  const Loop k2 = rates(pid, axpy(s, h / 2, k1), r);
  const Loop k3 = rates(pid, axpy(s, h / 2, k2), r);
  const Loop k4 = rates(pid, axpy(s, h, k3), r);
  return {s.y + h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
          {s.x.integral + h / 6 * (k1.x.integral + 2 * k2.x.integral + 2 * k3.x.integral + k4.x.integral),
           s.x.filter + h / 6 * (k1.x.filter + 2 * k2.x.filter + 2 * k3.x.filter + k4.x.filter)}};
}

PidParams pi(double kp, double ki) {
  PidParams p;
  p.kp = kp;
  p.ki = ki;
  return p;
}

TEST(Pid, ContinuousStepResponsesOfAFirstOrderPlantFollowTheClosedForms) {
  const double r = 1.0, h = 1e-3;
  const Pid pi_cancel(pi(4.0, 4.0 / kTau));  // k_p K/τ = 1 s⁻¹
  const Pid p_only(pi(4.0, 0.0));            // gain 2/3, rate (1 + 2)/2 = 1.5 s⁻¹
  Loop a{0.0, pi_cancel.initial_state(r, 0.0)}, b{0.0, p_only.initial_state(r, 0.0)};
  double worst_pi = 0, worst_p = 0;
  for (int k = 1; k <= 5000; ++k) {
    a = rk4_step(pi_cancel, a, r, h);
    b = rk4_step(p_only, b, r, h);
    const double t = k * h;
    worst_pi = std::max(worst_pi, std::abs(a.y - r * (1 - std::exp(-t))));
    worst_p = std::max(worst_p, std::abs(b.y - r * 2.0 / 3.0 * (1 - std::exp(-1.5 * t))));
  }
  EXPECT_LT(worst_pi, 1e-12);
  EXPECT_LT(worst_p, 1e-12);
  EXPECT_NEAR(a.x.integral, r / kGain * (1 - std::exp(-5.0)), 1e-11);  // I → r/K, the steady input
}

TEST(Pid, SampledStepResponseConvergesToTheContinuousOne) {
  const double r = 1.0, dt = 1e-4, decay = std::exp(-dt / kTau);
  Pid pid(pi(4.0, 4.0 / kTau));
  pid.reset(r, 0.0);
  double y = 0, worst = 0;
  for (int k = 1; k <= 50000; ++k) {
    const double u = pid.update(r, y, dt);
    y = decay * y + (1 - decay) * kGain * u;  // exact over the sample with u held
    worst = std::max(worst, std::abs(y - r * (1 - std::exp(-k * dt))));
  }
  EXPECT_LT(worst, 5e-5);  // O(dt) (1.25e-5 here): the integrator acts one sample late
}

TEST(Pid, AntiWindupKeepsTheIntegratorBoundedUnderAHeldSaturation) {
  // y held at 0, r = 10, u ∈ [−1, 1]: k_p e = 2 saturates from the start. With back-calculation
  // (k_t = 2) İ = k_i e + k_t (1 − k_p e − I) = 8 − 2I: I = 4(1 − (1 − 2dt)^k) sampled,
  // 4(1 − e^{−2t}) continuous; without, I = k_i e t = 10 t.
  const double r = 10.0, dt = 0.01;
  PidParams p = pi(0.2, 1.0);
  p.output_min = -1.0;
  p.output_max = 1.0;
  p.tracking_gain = 2.0;
  PidParams none = p, conditional = p;
  none.anti_windup = AntiWindup::None;
  conditional.anti_windup = AntiWindup::ConditionalIntegration;
  Pid back(p), wind(none), cond(conditional);
  back.reset(r, 0);
  wind.reset(r, 0);
  cond.reset(r, 0);
  for (int k = 1; k <= 1000; ++k) {
    EXPECT_EQ(back.update(r, 0.0, dt), 1.0);
    EXPECT_EQ(wind.update(r, 0.0, dt), 1.0);
    EXPECT_EQ(cond.update(r, 0.0, dt), 1.0);
    ASSERT_NEAR(back.state().integral, 4.0 * (1 - std::pow(1 - 2 * dt, k)), 1e-12) << k;
  }
  EXPECT_NEAR(back.state().integral, 4.0, 1e-8);
  EXPECT_NEAR(wind.state().integral, 100.0, 1e-10);
  EXPECT_EQ(cond.state().integral, 0.0);
  // continuous form: the same rate
  const Pid continuous(p);
  for (double I : {0.0, 1.0, 4.0, 6.0}) EXPECT_DOUBLE_EQ(continuous.derivatives({I, 0.0}, r, 0.0).integral, 8 - 2 * I);
}

TEST(Pid, AntiWindupCutsTheOvershootAfterSaturation) {
  // the plant needs u = r/K = 1.6 of at most 2: the input saturates on the way up
  const double r = 0.8, dt = 1e-3;
  PidParams p = pi(3.0, 6.0);
  p.output_min = 0.0;
  p.output_max = 2.0;
  p.tracking_gain = 5.0;
  PidParams none = p;
  none.anti_windup = AntiWindup::None;
  PidParams conditional = p;
  conditional.anti_windup = AntiWindup::ConditionalIntegration;
  auto run = [&](const PidParams& params, double& peak_integral) {
    const Pid pid(params);
    Loop s{0.0, pid.initial_state(r, 0.0)};
    double peak_y = 0;
    peak_integral = 0;
    for (int k = 0; k < 20000; ++k) {
      s = rk4_step(pid, s, r, dt);
      peak_y = std::max(peak_y, s.y);
      peak_integral = std::max(peak_integral, s.x.integral);
    }
    EXPECT_NEAR(s.y, r, 1e-3);  // all settle
    return (peak_y - r) / r;
  };
  double i_none = 0, i_back = 0, i_cond = 0;
  const double over_none = run(none, i_none), over_back = run(p, i_back), over_cond = run(conditional, i_cond);
  // 22 % overshoot and I up to 5.7 without; 4.5 % and 4.3 %, I up to 1.9, with
  EXPECT_GT(over_none, 0.2);
  EXPECT_LT(over_back, 0.05);
  EXPECT_LT(over_cond, 0.05);
  EXPECT_GT(i_none, 5.5);
  EXPECT_LT(i_back, 2.0);
  EXPECT_LT(i_cond, 2.0);
}

TEST(Pid, DerivativeFilterTurnsAMeasurementStepIntoItsClosedForm) {
  const double kd = 2.0, tf = 0.05, h = 1.0, dt = 1e-3;
  PidParams p = pi(0.0, 0.0);
  p.kd = kd;
  p.filter_time = tf;
  // sampled (backward Euler): −k_d h/(T_f + dt) · (T_f/(T_f + dt))^{k−1}
  Pid sampled(p);
  sampled.reset(0.0, 0.0);
  for (int k = 1; k <= 200; ++k) {
    const double u = sampled.update(0.0, h, dt);
    ASSERT_NEAR(u, -kd * h / (tf + dt) * std::pow(tf / (tf + dt), k - 1), 1e-12) << k;
    if (k == 1) {
      EXPECT_LT(std::abs(u), kd * h / tf);  // an unfiltered difference would give k_d h/dt = 2000
    }
  }
  // continuous: −k_d h/T_f e^{−t/T_f}
  const Pid continuous(p);
  PidState x = continuous.initial_state(0.0, 0.0);
  const double step = 1e-4;
  for (int k = 1; k <= 2000; ++k) {
    auto rate = [&](const PidState& s) { return continuous.derivatives(s, 0.0, h).filter; };
    const double k1 = rate(x), k2 = rate({0, x.filter + step / 2 * k1}), k3 = rate({0, x.filter + step / 2 * k2}),
                 k4 = rate({0, x.filter + step * k3});
    x.filter += step / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double t = k * step;
    ASSERT_NEAR(continuous.output(x, 0.0, h), -kd * h / tf * std::exp(-t / tf), 1e-9) << t;
  }
}

TEST(Pid, DerivativeOnMeasurementIgnoresASetpointStep) {
  PidParams p = pi(0.0, 0.0);
  p.kd = 1.0;
  p.filter_time = 0.1;
  Pid on_measurement(p);
  p.derivative_on = DerivativeOn::Error;
  Pid on_error(p);
  on_measurement.reset(0.0, 0.0);
  on_error.reset(0.0, 0.0);
  EXPECT_EQ(on_measurement.update(1.0, 0.0, 0.01), 0.0);
  EXPECT_NEAR(on_error.update(1.0, 0.0, 0.01), 1.0 / 0.11, 1e-12);
}

TEST(Pid, RefusesBadParameters) {
  auto message = [](const PidParams& p) -> std::string {
    try {
      Pid pid(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  PidParams p;
  p.filter_time = 0.0;
  EXPECT_EQ(message(p), "pid: filter_time = 0 must be > 0");
  p = {};
  p.output_min = 1.0;
  p.output_max = 1.0;
  EXPECT_EQ(message(p), "pid: output_min = 1 must be < output_max = 1");
  p = {};
  p.tracking_gain = -1.0;
  EXPECT_EQ(message(p), "pid: tracking_gain = -1 must be > 0");
  p.anti_windup = AntiWindup::None;
  EXPECT_EQ(message(p), "");
  p.ki = NAN;
  EXPECT_EQ(message(p), "pid: ki = nan must be finite");
}

}  // namespace
}  // namespace hhv::control
