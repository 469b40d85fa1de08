// DP cost-to-go against known optima: the scalar linear-quadratic problem (discrete Riccati
// equation) and the boundary-line method of Sundström & Guzzella (DPM, CCA 2009) against a very
// fine plain grid.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dp/solver.hpp"

namespace hhv::dp {
namespace {

// x+ = a x + b u, L = q x^2 + r u^2, terminal P x^2 with P the discrete Riccati solution, so the
// exact cost-to-go is P x^2 at every step. a = 1, b = 0.5, q = 1, r = 0.5 give P = 2, K = 1.
struct LqProblem {
  struct StepCache {};
  double a = 1.0, b = 0.5, q = 1.0, r = 0.5;
  std::size_t steps = 20;
  StateGrid grid;
  ControlGrid controls;
  std::size_t num_steps() const { return steps; }
  const StateGrid& state_grid() const { return grid; }
  const ControlGrid& control_grid() const { return controls; }
  void prepare_step(std::size_t, StepCache&) const {}
  void evaluate(std::size_t, const StepCache&, const SlabView& v) const {
    const double* u = controls.combo_values(0);
    for (std::size_t c = 0; c < v.num_controls; ++c) {
      double* nx = v.next_row(0, c);
      double* g = v.cost_row(c);
      for (std::size_t s = 0; s < v.num_states; ++s) {
        const double x = v.x[0][s];
        nx[s] = a * x + b * u[c];
        g[s] = q * x * x + r * u[c] * u[c];
      }
    }
  }
};

double riccati_p(double a, double b, double q, double r) {
  double P = q;
  for (int i = 0; i < 10000; ++i) P = q + a * a * P - (a * b * P) * (a * b * P) / (r + b * b * P);
  return P;
}

TEST(DpConvergence, LinearQuadraticCostToGoConvergesToRiccati) {
  const double P = riccati_p(1.0, 0.5, 1.0, 0.5);
  ASSERT_NEAR(P, 2.0, 1e-12);
  std::vector<double> err;
  for (std::size_t n : {21u, 41u, 81u, 161u}) {
    LqProblem p;
    p.grid = StateGrid({Axis::uniform(-1.0, 1.0, n)});
    p.controls = ControlGrid({Axis::uniform(-1.5, 1.5, n).points()});
    DpOptions opt;
    opt.final_state.quadratic_penalty = {P};
    opt.final_state.reference = {0.0};
    DpSolver<LqProblem> s(p, opt);
    ASSERT_TRUE(s.solve(std::vector<double>{0.0}).ok());
    double e = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = p.grid.axis(0)[i];
      if (std::abs(x) <= 0.5) e = std::max(e, std::abs(s.cost_to_go(0, i) - P * x * x));
    }
    err.push_back(e);
  }
  // Observed max error on |x| <= 0.5 for 21/41/81/161 points: it falls by 3.2x, 3.4x, 3.4x per
  // halving of both spacings, i.e. order 1.69, 1.76, 1.76: close to second order (linear
  // interpolation error O(dx^2) and control quantization O(du^2), accumulated over the steps).
  for (std::size_t i = 0; i + 1 < err.size(); ++i) {
    const double order = std::log2(err[i] / err[i + 1]);
    std::printf("LQ grid refinement %zu: max error %.3e, observed order %.2f\n", i, err[i + 1], order);
    EXPECT_GT(order, 1.5);
    EXPECT_LT(order, 2.3);
  }
  EXPECT_LT(err.back(), 2e-3);
}

// An HEV-like charge-sustaining problem: state SoC, control battery power fraction u, exogenous
// demand d_k; fuel is paid on what the engine delivers; SoC must end in [0.55, 0.56].
struct HevLike {
  struct StepCache {
    double d = 0;
  };
  std::vector<double> demand;
  StateGrid grid;
  ControlGrid controls;
  std::size_t num_steps() const { return demand.size(); }
  const StateGrid& state_grid() const { return grid; }
  const ControlGrid& control_grid() const { return controls; }
  void prepare_step(std::size_t k, StepCache& c) const { c.d = demand[k]; }
  void evaluate(std::size_t, const StepCache& cache, const SlabView& v) const {
    const double* u = controls.combo_values(0);
    for (std::size_t c = 0; c < v.num_controls; ++c) {
      double* nx = v.next_row(0, c);
      double* g = v.cost_row(c);
      const double pb = 0.6 * u[c];   // battery power
      const double e = cache.d - pb;  // engine power
      const double fuel = e > 0 ? 0.05 + e + 0.4 * e * e : (cache.d < 0 ? 0.0 : kInf);
      const double dsoc = -(pb > 0 ? pb / 0.9 : 0.9 * pb) * 0.004;
      for (std::size_t s = 0; s < v.num_states; ++s) {
        const double x = v.x[0][s];
        nx[s] = x + dsoc * (1.0 + 0.3 * (0.55 - x));  // SoC-dependent efficiency: off-grid
        g[s] = fuel;
      }
    }
  }
};

HevLike hev_like(std::size_t nx) {
  HevLike p;
  for (int k = 0; k < 60; ++k) p.demand.push_back(0.5 + 0.45 * std::sin(0.31 * k) + (k % 9 == 0 ? -1.2 : 0.0));
  p.grid = StateGrid({Axis::uniform(0.4, 0.7, nx)});
  p.controls = ControlGrid({Axis::uniform(-1.0, 1.0, 21).points()});
  return p;
}

double solve_hev(std::size_t nx, BoundaryMethod m, double* final_soc = nullptr) {
  const HevLike p = hev_like(nx);
  DpOptions opt;
  opt.boundary = m;
  opt.final_state.window_lo = {0.55};
  opt.final_state.window_hi = {0.56};
  DpSolver<HevLike> s(p, opt);
  const DpResult& r = s.solve(std::vector<double>{0.55});
  EXPECT_TRUE(r.ok()) << r.message;
  if (final_soc) *final_soc = r.trajectory.x(p.num_steps());
  if (m == BoundaryMethod::kLine) {
    EXPECT_NEAR(r.line_lo.back(), 0.55, 1e-15);
    EXPECT_NEAR(r.line_hi.back(), 0.56, 1e-15);
    for (std::size_t k = 0; k < p.num_steps(); ++k) EXPECT_LE(r.line_lo[k], r.line_hi[k]);
  }
  return r.cost;
}

// Measured (SoC grid, 21 controls): plain window 2001 / 6001 / 12001 nodes: 32.0865 / 32.0592 /
// 32.0650; boundary line 61 / 241 / 961 / 3001 nodes: 32.1627 / 32.1060 / 32.0863 / 32.0855; plain
// window on 61 nodes: 32.5930 (+1.6 %, DPM's coarse-grid bias). The fine plain grids scatter by
// 0.08 % among themselves (interpolating a J that is not convex), so tolerances below are set
// from that scatter, not tuned to pass.
TEST(DpBoundaryLine, CoarseLineAgreesWithVeryFinePlainGrid) {
  double soc_fine = 0, soc_line = 0, soc_plain = 0;
  const double fine = solve_hev(12001, BoundaryMethod::kNone, &soc_fine);
  const double line = solve_hev(61, BoundaryMethod::kLine, &soc_line);
  const double plain = solve_hev(61, BoundaryMethod::kNone, &soc_plain);
  const double line_fine = solve_hev(961, BoundaryMethod::kLine);
  std::printf("fine plain %.7f (SoC_N %.5f), coarse line %.7f (%.5f), coarse plain %.7f (%.5f), 961 line %.7f\n", fine,
              soc_fine, line, soc_line, plain, soc_plain, line_fine);
  for (double soc : {soc_fine, soc_line, soc_plain}) {
    EXPECT_GE(soc, 0.55 - 1e-12);
    EXPECT_LE(soc, 0.56 + 1e-12);
  }
  EXPECT_NEAR(line, fine, 4e-3 * fine);
  EXPECT_NEAR(line_fine, fine, 1e-3 * fine);
  // The plain coarse window is biased high by interpolating against +inf near the window.
  EXPECT_GT(plain - fine, 1e-2 * fine);
  EXPECT_GT(plain - fine, 4.0 * std::abs(line - fine));
}

TEST(DpBoundaryLine, LinesBracketEveryFeasibleNode) {
  const HevLike p = hev_like(121);
  DpOptions opt;
  opt.boundary = BoundaryMethod::kLine;
  opt.final_state.window_lo = {0.55};
  opt.final_state.window_hi = {0.56};
  DpSolver<HevLike> s(p, opt);
  const DpResult& r = s.solve(std::vector<double>{0.55});
  ASSERT_TRUE(r.ok());
  for (std::size_t k = 0; k <= p.num_steps(); ++k)
    for (std::size_t i = 0; i < 121; ++i) {
      const double x = p.grid.axis(0)[i];
      const bool inside = x >= r.line_lo[k] - 1e-12 && x <= r.line_hi[k] + 1e-12;
      EXPECT_EQ(std::isfinite(s.cost_to_go(k, i)), inside) << "k " << k << " x " << x;
    }
  // The lines' own costs are finite and continue the node values.
  EXPECT_TRUE(std::isfinite(r.line_cost_lo[10]));
  EXPECT_TRUE(std::isfinite(r.line_cost_hi[10]));
}

}  // namespace
}  // namespace hhv::dp
