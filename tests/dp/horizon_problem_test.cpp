// dp::HorizonProblem: a window of a problem solves as the problem of the window's steps alone,
// bitwise (cost-to-go at every node and step, the forward run), after moving along the steps; a
// window beyond the problem is refused.
#include "dp/problems/horizon_problem.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "dp/solver.hpp"
#include "tests/dp/test_problems.hpp"

namespace hhv::dp {
namespace {

using test::AffineProblem;

// The steps [first, first + steps) of p as a problem of their own.
AffineProblem slice(const AffineProblem& p, std::size_t first, std::size_t steps) {
  AffineProblem s = p;
  s.steps = steps;
  s.a.assign(p.a.begin() + first, p.a.begin() + first + steps);
  s.w.assign(p.w.begin() + first, p.w.begin() + first + steps);
  s.limit.assign(p.limit.begin() + first, p.limit.begin() + first + steps);
  return s;
}

TEST(HorizonProblem, AWindowSolvesAsItsStepsAloneBitwise) {
  std::mt19937 rng(14);
  AffineProblem full = test::random_affine_problem(rng, 1);
  full.grid = StateGrid({Axis::uniform(-1.0, 1.0, 9)});
  std::uniform_real_distribution<double> u(0.0, 1.0);
  full.steps = 12;
  full.a.clear(), full.w.clear(), full.limit.clear();
  for (std::size_t k = 0; k < full.steps; ++k) {
    full.a.push_back(0.6 + 0.5 * u(rng));
    full.w.push_back(0.5 + u(rng));
    full.limit.push_back(0.4 + 0.6 * u(rng));
  }
  DpOptions o;
  o.threads = 1;
  o.boundary = BoundaryMethod::kLine;
  o.final_state.window_lo = {-0.2};
  o.final_state.window_hi = {0.3};
  o.final_state.cost = [](std::span<const double> x) { return 0.7 * x[0]; };
  const std::size_t steps = 5;
  HorizonProblem<AffineProblem> window(full, steps);
  DpSolver<HorizonProblem<AffineProblem>> moving(window, o);
  const std::vector<double> x0{0.1};
  for (std::size_t first : {0u, 3u, 7u}) {  // 7 + 5 = 12: the window reaching the end
    window.set_first_step(first);
    const DpResult& r = moving.solve(x0);
    const AffineProblem alone = slice(full, first, steps);
    DpSolver<AffineProblem> reference(alone, o);
    const DpResult& q = reference.solve(x0);
    ASSERT_TRUE(r.ok() && q.ok()) << "first " << first;
    EXPECT_EQ(r.cost, q.cost) << "first " << first;
    EXPECT_EQ(r.trajectory.state, q.trajectory.state) << "first " << first;
    EXPECT_EQ(r.trajectory.control, q.trajectory.control) << "first " << first;
    for (std::size_t k = 0; k <= steps; ++k)
      for (std::size_t i = 0; i < full.grid.size(); ++i)
        ASSERT_EQ(moving.cost_to_go(k, i), reference.cost_to_go(k, i)) << "first " << first << " k " << k;
  }
}

TEST(HorizonProblem, AWindowBeyondTheProblemIsRefused) {
  std::mt19937 rng(3);
  const AffineProblem full = test::random_affine_problem(rng, 1);
  EXPECT_THROW(HorizonProblem<AffineProblem>(full, full.steps + 1), std::invalid_argument);
  EXPECT_THROW(HorizonProblem<AffineProblem>(full, 0), std::invalid_argument);
  HorizonProblem<AffineProblem> w(full, full.steps);
  EXPECT_THROW(w.set_first_step(1), std::invalid_argument);
}

}  // namespace
}  // namespace hhv::dp
