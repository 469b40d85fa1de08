// Cubic blends of thesis eq (5.24)–(5.26), (6.11)–(6.12) and the throttle-rate limiter of §5.4
// (controllers/control/trajectory.hpp): end values and zero end slopes, the midpoint (a + b)/2 with
// the largest slope 1.5 (b − a)/Δt, monotone in between, the thesis's eq (5.25)/(5.26) pair summing
// to a constant; a step through the limiter ramps at exactly K (sampled and continuous).
#include "controllers/control/trajectory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace hhv::control {
namespace {

TEST(Cubic, HitsItsEndsWithZeroSlopeAndTheMidpointHalfway) {
  const Cubic c(120.0, 30.0, 2.0, 0.5);  // e.g. a clutch torque falling from 120 to 30 N·m in 0.5 s
  EXPECT_EQ(c.value(2.0), 120.0);
  EXPECT_EQ(c.value(2.5), 30.0);
  EXPECT_EQ(c.value(1.0), 120.0);  // held outside the window
  EXPECT_EQ(c.value(9.0), 30.0);
  EXPECT_EQ(c.derivative(2.0), 0.0);
  EXPECT_EQ(c.derivative(2.5), 0.0);
  EXPECT_EQ(c.derivative(0.0), 0.0);
  EXPECT_EQ(c.value(2.25), 75.0);
  EXPECT_DOUBLE_EQ(c.derivative(2.25), 1.5 * (30.0 - 120.0) / 0.5);  // the steepest point
  EXPECT_EQ(c.end_time(), 2.5);
}

TEST(Cubic, IsMonotoneAndItsDerivativeMatchesFiniteDifferences) {
  const Cubic c(-1.0, 3.0, 0.0, 2.0);
  double previous = c.value(0.0);
  for (int k = 1; k <= 1000; ++k) {
    const double t = 2.0 * k / 1000, y = c.value(t);
    EXPECT_GT(y, previous) << t;
    previous = y;
    if (k < 1000) {
      const double e = 1e-6;
      EXPECT_NEAR(c.derivative(t), (c.value(t + e) - c.value(t - e)) / (2 * e), 1e-7) << t;
    }
  }
  // the polynomial of eq (5.24) written out, at s = 0.3
  const double s = 0.3;
  EXPECT_NEAR(c.value(0.6), 3.0 + (-1.0 - 3.0) * (1 - 3 * s * s + 2 * s * s * s), 1e-15);
}

TEST(Cubic, ThesisTorqueTransferTrajectoriesKeepTheirSumConstant) {
  // eq (5.25) T_e = ΔT_e(3s² − 2s³) and eq (5.26) T_h = ΔT_h(1 − 3s² + 2s³): with ΔT_e = ΔT_h
  // (same ratio to the wheels) the sum holds ΔT while the torque moves from the HPM to the engine.
  const double dT = 150.0;
  const Cubic engine(0.0, dT, 8.4, 0.3), hpm(dT, 0.0, 8.4, 0.3);
  for (double t = 8.3; t <= 8.8; t += 0.01) {
    EXPECT_NEAR(engine.value(t) + hpm.value(t), dT, 1e-12) << t;
    const double s = std::clamp((t - 8.4) / 0.3, 0.0, 1.0);
    EXPECT_NEAR(engine.value(t), 3 * dT * s * s - 2 * dT * s * s * s, 1e-12) << t;
  }
}

TEST(Cubic, RefusesANonPositiveDuration) {
  try {
    Cubic(0.0, 1.0, 0.0, 0.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cubic: duration = 0 s must be > 0");
  }
}

TEST(RateLimiter, SampledStepRampsAtExactlyK) {
  const double K = 0.5, dt = 0.01;  // throttle per second
  RateLimiter limiter(K);
  limiter.reset(0.0);
  double previous = 0.0;
  for (int k = 1; k <= 200; ++k) {
    const double y = limiter.step(1.0, dt);
    EXPECT_NEAR(y, K * dt * k, 1e-14) << k;
    EXPECT_NEAR((y - previous) / dt, K, 1e-10) << k;
    previous = y;
  }
  EXPECT_NEAR(limiter.value(), 1.0, 1e-14);
  EXPECT_EQ(limiter.step(1.0, dt), 1.0);                      // arrived: held, no overshoot
  EXPECT_EQ(limiter.step(0.999, dt), 0.999);                  // a change within K dt passes at once
  EXPECT_NEAR(limiter.step(0.0, dt), 0.999 - K * dt, 1e-15);  // and down at −K
}

TEST(RateLimiter, ContinuousFormRampsAtKThenClosesWithTheTrackingTime) {
  const double K = 2.0, T = 0.01;
  const RateLimiter limiter(K, T);
  EXPECT_EQ(limiter.derivative(0.0, 1.0), K);
  EXPECT_EQ(limiter.derivative(1.0, 0.0), -K);
  EXPECT_DOUBLE_EQ(limiter.derivative(0.99, 1.0), 1.0);  // within K T = 0.02: (u − y)/T
  // integrated exactly: y = K t until u − y = K T at t₁ = (u − K T)/K, then u − K T e^{−(t − t₁)/T}
  const double u = 1.0, t1 = (u - K * T) / K, h = 1e-5;
  double y = 0.0;
  for (int k = 1; k <= 60000; ++k) {  // RK4 to 0.6 s
    const double k1 = limiter.derivative(y, u), k2 = limiter.derivative(y + h / 2 * k1, u),
                 k3 = limiter.derivative(y + h / 2 * k2, u), k4 = limiter.derivative(y + h * k3, u);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double t = k * h;
    const double exact = t <= t1 ? K * t : u - K * T * std::exp(-(t - t1) / T);
    ASSERT_NEAR(y, exact, 1e-9) << t;
  }
}

}  // namespace
}  // namespace hhv::control
