// Finite-horizon LQR (controllers/control/riccati_ode.hpp), CVODE backward from t_f. The scalar
// equation dp/dτ = 2ap − βp² + q (τ = t_f − t, β = b²/r) has closed forms with u = p − a/β:
//   q > −a²/β:  u = ω tanh(βωτ + artanh(u₀/ω)),  ω² = a²/β² + q/β   (→ the CARE root a/β + ω)
//   q < −a²/β:  u = ω tan(arctan(u₀/ω) − βωτ),   ω² = −q/β − a²/β²  (escapes to −∞ at
//               τ* = (arctan(u₀/ω) + π/2)/(βω); ‖P‖ = B at τ_B = (arctan(u₀/ω) − arctan(u_B/ω))/(βω),
//               u_B = −B − a/β)
// Checked: the tanh solution at every sample, convergence to solve_care() as the window grows, the
// escape time against τ_B, an indefinite Q that does not escape, sampling and interpolation, refusals.
#include "controllers/control/riccati_ode.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "controllers/control/lqr.hpp"
#include "core/error.hpp"

namespace hhv::control {
namespace {

using Eigen::MatrixXd;
using ::testing::HasSubstr;
using ::testing::StartsWith;

MatrixXd scalar(double v) { return MatrixXd::Constant(1, 1, v); }

FiniteHorizonGains scalar_window(double a, double b, double q, double r, double s_f, double t0, double tf,
                                 const RiccatiOdeOptions& options = {}) {
  return solve_riccati_ode(scalar(a), scalar(b), scalar(q), scalar(r), scalar(0), scalar(s_f), t0, tf, options);
}

TEST(RiccatiOde, ScalarSolutionFollowsTheTanhClosedForm) {
  const double a = 1.0, b = 2.0, q = 3.0, r = 0.5, s_f = 0.5, t0 = 0.0, tf = 2.0;
  RiccatiOdeOptions tight;
  tight.rtol = 1e-11;
  tight.atol = 1e-13;
  const FiniteHorizonGains g = scalar_window(a, b, q, r, s_f, t0, tf, tight);
  ASSERT_TRUE(g.ok()) << g.message;
  ASSERT_EQ(g.t.size(), 2001u);  // 1 ms samples
  EXPECT_EQ(g.t.front(), t0);
  EXPECT_EQ(g.t.back(), tf);
  const double beta = b * b / r, omega = std::sqrt(a * a / (beta * beta) + q / beta), u0 = s_f - a / beta;
  double worst = 0;
  for (std::size_t k = 0; k < g.t.size(); ++k) {
    const double p = a / beta + omega * std::tanh(beta * omega * (tf - g.t[k]) + std::atanh(u0 / omega));
    worst = std::max(worst, std::abs(g.P[k](0, 0) - p) / p);
    EXPECT_NEAR(g.K[k](0, 0), b * g.P[k](0, 0) / r, 1e-14);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_DOUBLE_EQ(g.P.back()(0, 0), s_f);
  // 2 s at βω = 8 s⁻¹ is long: P(t_0) is the CARE root a/β + ω
  EXPECT_NEAR(g.P.front()(0, 0), a / beta + omega, 1e-9);
}

TEST(RiccatiOde, ConvergesToTheCareSolutionAsTheWindowGrows) {
  // a 3-state system with an unstable mode, two inputs and a cross term; Q − N R⁻¹ Nᵀ > 0
  MatrixXd A(3, 3), B(3, 2), Q(3, 3), R(2, 2), N(3, 2);
  A << 0.2, 1.0, 0.0, -0.5, -0.1, 0.3, 0.1, 0.0, -1.0;
  B << 0.0, 1.0, 1.0, 0.0, 0.5, 0.2;
  Q << 2.0, 0.3, 0.0, 0.3, 1.0, 0.1, 0.0, 0.1, 1.5;
  R << 1.0, 0.2, 0.2, 0.5;
  N << 0.1, 0.0, 0.0, 0.2, 0.1, 0.1;
  const CareSolution care = solve_care(A, B, Q, R, N);
  double previous = INFINITY;
  for (double window : {1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
    const FiniteHorizonGains g = solve_riccati_ode(A, B, Q, R, N, MatrixXd::Zero(3, 3), 0.0, window);
    ASSERT_TRUE(g.ok()) << g.message;
    const double err = (g.P.front() - care.P).norm() / care.P.norm();
    EXPECT_LT(err, previous) << window;
    previous = err;
    if (window == 32.0) {
      EXPECT_LT(err, 1e-7);
      EXPECT_LT((g.gain(0.0) - care.K).norm() / care.K.norm(), 1e-7);
    }
  }
}

TEST(RiccatiOde, ReportsTheEscapeAtTheClosedFormTime) {
  // q = −2 < −a²/β = −0.25: p decreases without bound; the pole is at τ* = 0.914243 s, t = 4.085757 s
  const double a = 0.5, b = 1.0, q = -2.0, r = 1.0, t0 = 0.0, tf = 5.0;
  const double beta = b * b / r, omega = std::sqrt(-q / beta - a * a / (beta * beta)), u0 = -a / beta;
  const double tau_star = (std::atan(u0 / omega) + std::numbers::pi / 2) / (beta * omega);
  EXPECT_NEAR(tau_star, 0.914243, 1e-6);
  for (const double rtol : {1e-8, 1e-11}) {
    RiccatiOdeOptions options;
    options.rtol = rtol;
    options.atol = 1e-3 * rtol;
    options.escape_bound = 1e6;
    const FiniteHorizonGains g = scalar_window(a, b, q, r, 0.0, t0, tf, options);
    ASSERT_EQ(g.status, RiccatiStatus::Escaped);
    const double u_bound = -options.escape_bound - a / beta;
    const double tau_bound = (std::atan(u0 / omega) - std::atan(u_bound / omega)) / (beta * omega);
    // the bound is reached ≈ 1/(β·1e6) s before the pole; the time is as good as CVODE's global error
    EXPECT_NEAR(tau_star - tau_bound, 1e-6, 1e-9);
    EXPECT_NEAR(g.stop_time, tf - tau_bound, rtol == 1e-8 ? 5e-7 : 1e-9) << rtol;
    EXPECT_EQ(g.message, "riccati: the solution escapes at t = 4.08576 s (‖P‖_F = 1e+06)");
    // the samples cover [stop_time, t_f], the first one on the bound
    EXPECT_EQ(g.t.front(), g.stop_time);
    EXPECT_EQ(g.t.back(), tf);
    EXPECT_NEAR(g.P.front()(0, 0), -options.escape_bound, 1e-6 * options.escape_bound);
    // and before it the tan closed form
    const std::size_t k = g.t.size() / 2;
    const double p = a / beta + omega * std::tan(std::atan(u0 / omega) - beta * omega * (tf - g.t[k]));
    EXPECT_NEAR(g.P[k](0, 0), p, 100 * rtol * std::abs(p));
  }
}

TEST(RiccatiOde, ReportsSolverFailureWithoutAnEscapeBound) {
  RiccatiOdeOptions options;
  options.escape_bound = INFINITY;
  const FiniteHorizonGains g = scalar_window(0.5, 1.0, -2.0, 1.0, 0.0, 0.0, 5.0, options);
  ASSERT_EQ(g.status, RiccatiStatus::SolverFailed);
  EXPECT_THAT(g.message, StartsWith("riccati: CVODE failed at t = 4.0857"));
  EXPECT_NEAR(g.stop_time, 5.0 - 0.914243, 1e-5);
}

TEST(RiccatiOde, IndefiniteQThatDoesNotEscapeIsIntegrated) {
  // a = −1, q = −0.5 > −a²/β = −1: p → −1 + √0.5, the larger root of 2ap − p² + q (solve_care refuses it)
  const FiniteHorizonGains g = scalar_window(-1.0, 1.0, -0.5, 1.0, 0.0, 0.0, 20.0);
  ASSERT_TRUE(g.ok()) << g.message;
  EXPECT_NEAR(g.P.front()(0, 0), -1.0 + std::sqrt(0.5), 1e-8);
  EXPECT_THROW(solve_care(scalar(-1.0), scalar(1.0), scalar(-0.5), scalar(1.0)), InputError);
}

TEST(RiccatiOde, SamplesFromTheFinalTimeAndInterpolatesTheGainByCubicHermite) {
  RiccatiOdeOptions options;
  options.sample_interval = 0.1;
  const FiniteHorizonGains g = scalar_window(1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 1.05, options);
  ASSERT_TRUE(g.ok());
  // t_f − k h down to 0.05, then t_0: the last interval is the short one
  ASSERT_EQ(g.t.size(), 12u);
  EXPECT_EQ(g.t[0], 0.0);
  EXPECT_NEAR(g.t[1], 0.05, 1e-15);
  EXPECT_NEAR(g.t[10], 0.95, 1e-15);
  EXPECT_EQ(g.t[11], 1.05);
  // Hermite at the midpoint: the mean plus h/8 (K̇₀ − K̇₁); K̇ is the Riccati equation's (scalar:
  // dK/dt = (b/r) dp/dt, dp/dt = −(2 a p − b² p²/r + q)).
  const double mid = 0.5 * (g.t[3] + g.t[4]), h = g.t[4] - g.t[3];
  for (int k : {3, 4}) {
    const double p = g.P[k](0, 0);
    EXPECT_NEAR(g.K_rate[k](0, 0), -(2.0 * p - p * p + 1.0), 1e-12);
  }
  EXPECT_NEAR(g.gain(mid)(0, 0),
              0.5 * (g.K[3](0, 0) + g.K[4](0, 0)) + h / 8.0 * (g.K_rate[3](0, 0) - g.K_rate[4](0, 0)), 1e-14);
  EXPECT_EQ(g.gain(g.t[5])(0, 0), g.K[5](0, 0));
  EXPECT_EQ(g.gain(-1.0)(0, 0), g.K.front()(0, 0));
  EXPECT_EQ(g.gain(2.0)(0, 0), 0.0);  // K(t_f) = R⁻¹BᵀS_f = 0
}

TEST(RiccatiOde, RefusesBadInput) {
  auto message = [](auto f) -> std::string {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message([] { scalar_window(1, 1, 1, -1, 0, 0, 1); }), "riccati: R = -1 must be > 0");
  EXPECT_EQ(message([] { scalar_window(1, 1, 1, 1, 0, 1, 1); }), "riccati: t_f = 1 must be > t_0 = 1");
  EXPECT_EQ(message([] { scalar_window(1, 1, 1, 1, 2e12, 0, 1); }),
            "riccati: ‖S_f‖_F = 2e+12 is not below escape_bound = 1e+12");
  RiccatiOdeOptions bad;
  bad.sample_interval = 0;
  EXPECT_EQ(message([&] { scalar_window(1, 1, 1, 1, 0, 0, 1, bad); }),
            "riccati: sample_interval = 0 must be > 0 and finite");
  MatrixXd S(2, 2);
  S << 1, 2, 0, 1;
  const MatrixXd I = MatrixXd::Identity(2, 2);
  EXPECT_EQ(message([&] { solve_riccati_ode(I, I, I, I, MatrixXd::Zero(2, 2), S, 0, 1); }),
            "riccati: S_f is not symmetric");
  EXPECT_THAT(message([&] { solve_riccati_ode(I, I, I, I, MatrixXd::Zero(2, 2), scalar(0), 0, 1); }),
              HasSubstr("riccati: S_f is 1×1, must be 2×2"));
}

}  // namespace
}  // namespace hhv::control
