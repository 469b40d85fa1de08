// The DP engine with a discrete mode besides the state (dp/solver.hpp, "Modes"): exhaustive
// enumeration over (control, mode) sequences, the mode-free solution recovered bitwise when every
// transition is free, boundary lines included, and thread-count independence.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "dp/solver.hpp"
#include "test_problems.hpp"

namespace hhv::dp {
namespace {

using test::AffineProblem;
using test::TableProblem;

// A problem P with M modes: combination c enters mode c % M; T_k(a, b) from a table (finite).
template <class P>
struct WithModes : P {
  std::size_t modes = 2;
  std::vector<double> transitions;  // steps × M × M
  std::size_t num_modes() const { return modes; }
  std::size_t mode_of_control(std::size_t c) const { return c % modes; }
  void transition_costs(std::size_t k, const typename P::StepCache&, std::span<double> t) const {
    for (std::size_t i = 0; i < modes * modes; ++i) t[i] = transitions[k * modes * modes + i];
  }
};

// Cost of a control sequence from (node, mode) in the DP's order: stage + transition, then the rest.
double sequence_cost(const WithModes<TableProblem>& p, const std::vector<double>& phi, std::size_t node,
                     std::size_t mode, const std::vector<std::size_t>& seq, std::size_t k = 0) {
  if (k == p.steps) return phi[node];
  const double g = p.stage(k, node, seq[k]);
  if (!(g < kInf)) return kInf;
  const long idx = static_cast<long>(node) + std::lround(p.controls.combo_values(0)[seq[k]]);
  if (idx < 0 || idx >= static_cast<long>(p.grid.size())) return kInf;
  const std::size_t next_mode = p.mode_of_control(seq[k]);
  const double t = p.transitions[(k * p.modes + mode) * p.modes + next_mode];
  return g + t + sequence_cost(p, phi, static_cast<std::size_t>(idx), next_mode, seq, k + 1);
}

TEST(DpSolverModes, ExhaustiveEnumerationOverControlAndModeSequences) {
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    WithModes<TableProblem> p;
    static_cast<TableProblem&>(p) = test::random_table_problem(rng, 1);
    p.modes = 1 + seed % 3;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    p.transitions.resize(p.steps * p.modes * p.modes);
    for (double& t : p.transitions) t = std::round(u(rng) * 80.0) / 8.0;
    std::vector<double> phi(p.grid.size());
    for (double& v : phi) v = u(rng) < 0.25 ? kInf : std::round(u(rng) * 64) / 4;
    DpOptions opt;
    opt.store_policy = true;
    opt.slab_states = 2;
    opt.final_state.cost = [&](std::span<const double> x) { return phi[p.node_of(x.data())]; };
    DpSolver<WithModes<TableProblem>> solver(p, opt);
    ASSERT_EQ(solver.num_modes(), p.modes);
    const std::size_t nc = p.controls.size();
    std::size_t total = 1;
    for (std::size_t k = 0; k < p.steps; ++k) total *= nc;
    for (std::size_t x0 = 0; x0 < p.grid.size(); ++x0)
      for (std::size_t m0 = 0; m0 < p.modes; ++m0) {
        double best = kInf;
        std::vector<std::size_t> seq(p.steps);
        for (std::size_t code = 0; code < total; ++code) {
          std::size_t c = code;
          for (std::size_t k = 0; k < p.steps; ++k, c /= nc) seq[k] = c % nc;
          best = std::min(best, sequence_cost(p, phi, x0, m0, seq));
        }
        const DpResult& r = solver.solve(std::vector<double>{p.grid.node_coordinates(0)[x0]}, m0);
        const double J0 = solver.cost_to_go(0, x0, m0);
        if (!(best < kInf)) {
          EXPECT_EQ(J0, kInf);
          EXPECT_EQ(r.status, DpStatus::kInfeasible);
          continue;
        }
        EXPECT_NEAR(J0, best, 1e-12 * (1 + best)) << "seed " << seed << " node " << x0 << " mode " << m0;
        ASSERT_TRUE(r.ok()) << r.message;
        const DpTrajectory& tr = r.trajectory;
        for (std::size_t k = 0; k < p.steps; ++k) {
          seq[k] = tr.control[k];
          EXPECT_EQ(tr.mode[k + 1], p.mode_of_control(tr.control[k]));
          EXPECT_EQ(tr.transition_cost[k], p.transitions[(k * p.modes + tr.mode[k]) * p.modes + tr.mode[k + 1]]);
        }
        EXPECT_EQ(tr.mode[0], m0);
        EXPECT_NEAR(sequence_cost(p, phi, x0, m0, seq), best, 1e-12 * (1 + best));
        EXPECT_NEAR(r.cost, best, 1e-12 * (1 + best));
        // the policy of the initial node and mode is the forward run's first control
        EXPECT_EQ(solver.policy(0, x0, m0), static_cast<std::int32_t>(tr.control[0]));
      }
  }
}

// With free transitions every mode's cost-to-go is the mode-free one, bitwise, boundary lines and
// interpolation included.
TEST(DpSolverModes, FreeTransitionsReproduceTheModeFreeSolutionBitwise) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    WithModes<AffineProblem> p;
    static_cast<AffineProblem&>(p) = test::random_affine_problem(rng, 1);
    p.modes = 3;
    p.transitions.assign(p.steps * 9, 0.0);
    for (const bool lines : {false, true}) {
      DpOptions opt;
      opt.slab_states = 2;
      if (lines) {
        opt.boundary = BoundaryMethod::kLine;
        opt.final_state.window_lo = {-0.3};
        opt.final_state.window_hi = {0.35};
      }
      DpSolver<AffineProblem> plain(static_cast<const AffineProblem&>(p), opt);
      DpSolver<WithModes<AffineProblem>> moded(p, opt);
      const std::vector<double> x0{0.1};
      const DpResult& a = plain.solve(x0);
      const DpResult& b = moded.solve(x0, 1);
      ASSERT_EQ(a.status, b.status) << "seed " << seed;
      for (std::size_t k = 0; k <= p.steps; ++k)
        for (std::size_t i = 0; i < p.grid.size(); ++i)
          for (std::size_t m = 0; m < 3; ++m)
            ASSERT_EQ(moded.cost_to_go(k, i, m), plain.cost_to_go(k, i)) << "seed " << seed << " k " << k;
      if (!a.ok()) continue;
      EXPECT_EQ(b.cost, a.cost);
      for (std::size_t k = 0; k <= p.steps; ++k) EXPECT_EQ(b.trajectory.x(k), a.trajectory.x(k));
      if (lines)
        for (std::size_t k = 0; k <= p.steps; ++k) {
          EXPECT_EQ(b.line_lo[k], a.line_lo[k]);
          EXPECT_EQ(b.line_cost_lo[k], a.line_cost_lo[k]);
        }
    }
  }
}

TEST(DpSolverModes, BitwiseIdenticalForOneAndTwoThreadsWithBoundaryLines) {
  std::mt19937 rng(7);
  WithModes<AffineProblem> p;
  static_cast<AffineProblem&>(p) = test::random_affine_problem(rng, 1);
  p.grid = StateGrid({Axis::uniform(-1.0, 1.0, 41)});
  p.modes = 2;
  std::uniform_real_distribution<double> u(0.0, 0.3);
  p.transitions.resize(p.steps * 4);
  for (double& t : p.transitions) t = u(rng);
  DpOptions opt;
  opt.boundary = BoundaryMethod::kLine;
  opt.final_state.window_lo = {-0.2};
  opt.final_state.window_hi = {0.25};
  opt.slab_states = 5;
  std::vector<double> costs;
  for (int threads : {1, 2}) {
    opt.threads = threads;
    DpSolver<WithModes<AffineProblem>> s(p, opt);
    const DpResult& r = s.solve(std::vector<double>{0.0}, 0);
    ASSERT_TRUE(r.ok()) << r.message;
    costs.push_back(r.cost);
    for (std::size_t k = 0; k <= p.steps; ++k)
      for (std::size_t i = 0; i < p.grid.size(); ++i)
        for (std::size_t m = 0; m < 2; ++m) costs.push_back(s.cost_to_go(k, i, m));
  }
  const std::size_t half = costs.size() / 2;
  for (std::size_t i = 0; i < half; ++i) ASSERT_EQ(costs[i], costs[half + i]) << i;
}

TEST(DpSolverModes, InitialModeOutOfRangeIsInputError) {
  std::mt19937 rng(3);
  WithModes<AffineProblem> p;
  static_cast<AffineProblem&>(p) = test::random_affine_problem(rng, 1);
  p.transitions.assign(p.steps * 4, 0.0);
  DpSolver<WithModes<AffineProblem>> s(p, DpOptions{});
  EXPECT_THROW(s.solve(std::vector<double>{0.0}, 2), InputError);
}

}  // namespace
}  // namespace hhv::dp
