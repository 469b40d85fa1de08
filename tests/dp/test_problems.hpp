// Small problems for the DP engine tests (thesis §3.2 recursion, eq (3.3)–(3.4)).
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "dp/problem.hpp"

namespace hhv::dp::test {

/// Exact-on-grid random problem: integer grid 0..n_d-1 per dimension; control j moves dimension
/// j mod D by an integer step; stage cost from a random table over (k, node, control) with +inf
/// entries (infeasible regions). Next states land on nodes, so the DP is exact.
struct TableProblem {
  struct StepCache {
    std::size_t k = 0;
  };
  StateGrid grid;
  ControlGrid controls;
  std::size_t steps = 0;
  std::vector<double> table;            // steps × nodes × combos
  std::vector<std::vector<int>> moves;  // per control j, its integer steps (equal to its values)

  std::size_t num_steps() const { return steps; }
  const StateGrid& state_grid() const { return grid; }
  const ControlGrid& control_grid() const { return controls; }
  void prepare_step(std::size_t k, StepCache& c) const { c.k = k; }

  std::size_t node_of(const double* x) const {
    std::size_t i = 0;
    for (std::size_t d = 0; d < grid.dims(); ++d) i += static_cast<std::size_t>(std::lround(x[d])) * grid.stride(d);
    return i;
  }
  double stage(std::size_t k, std::size_t node, std::size_t c) const {
    return table[(k * grid.size() + node) * controls.size() + c];
  }
  void evaluate(std::size_t k, const StepCache&, const SlabView& v) const {
    const std::size_t D = grid.dims();
    for (std::size_t c = 0; c < v.num_controls; ++c)
      for (std::size_t s = 0; s < v.num_states; ++s) {
        double x[kMaxStateDims] = {};
        for (std::size_t d = 0; d < D; ++d) x[d] = v.x[d][s];
        const std::size_t node = v.on_grid ? v.first_node + s : node_of(x);
        for (std::size_t d = 0; d < D; ++d) v.next_row(d, c)[s] = x[d];
        for (std::size_t j = 0; j < controls.num_controls(); ++j)
          v.next_row(j % D, c)[s] += controls.combo_values(j)[c];
        v.cost_row(c)[s] = stage(k, node, c);
      }
  }
};

inline TableProblem random_table_problem(std::mt19937& rng, std::size_t D) {
  TableProblem p;
  std::uniform_int_distribution<int> nsteps(1, 6), npts(2, D == 1 ? 5 : 3);
  std::vector<Axis> axes;
  for (std::size_t d = 0; d < D; ++d) {
    const int n = npts(rng);
    axes.push_back(Axis::uniform(0.0, n - 1.0, static_cast<std::size_t>(n)));
  }
  p.grid = StateGrid(axes);
  std::vector<std::vector<double>> vals;
  if (D == 1) {
    std::uniform_int_distribution<int> nc(1, 4);
    const int n = nc(rng);
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(static_cast<double>(i) - 1.0);  // -1, 0, 1, 2
    vals.push_back(v);
  } else {
    vals = {{-1.0, 1.0}, {0.0, 1.0}};
  }
  p.controls = ControlGrid(vals);
  p.steps = static_cast<std::size_t>(nsteps(rng));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  p.table.resize(p.steps * p.grid.size() * p.controls.size());
  for (double& t : p.table) t = u(rng) < 0.2 ? kInf : std::round(u(rng) * 1000.0) / 8.0 + u(rng);
  return p;
}

/// Off-grid problem with interpolation: x+ = a_k x + u (per dimension), stage cost
/// w_k (x - c)^2 + u^2, infeasible where x + u > limit_k (a moving infeasible region).
struct AffineProblem {
  struct StepCache {
    double a = 1, w = 1, limit = 0;
  };
  StateGrid grid;
  ControlGrid controls;
  std::size_t steps = 0;
  std::vector<double> a, w, limit;  // exogenous per-step inputs (DPM's W)
  std::size_t num_steps() const { return steps; }
  const StateGrid& state_grid() const { return grid; }
  const ControlGrid& control_grid() const { return controls; }
  void prepare_step(std::size_t k, StepCache& c) const { c = {a[k], w[k], limit[k]}; }
  double stage(const StepCache& c, const double* x, const double* u, std::size_t D) const {
    double g = 0;
    for (std::size_t d = 0; d < D; ++d) {
      if (x[d] + u[d] > c.limit) return kInf;
      g += c.w * (x[d] - 0.3) * (x[d] - 0.3) + u[d] * u[d];
    }
    return g;
  }
  void step(const StepCache& c, const double* x, const double* u, std::size_t D, double* xn) const {
    for (std::size_t d = 0; d < D; ++d) xn[d] = c.a * x[d] + u[d];
  }
  void evaluate(std::size_t, const StepCache& cache, const SlabView& v) const {
    const std::size_t D = grid.dims();
    for (std::size_t c = 0; c < v.num_controls; ++c)
      for (std::size_t s = 0; s < v.num_states; ++s) {
        double x[kMaxStateDims] = {}, u[kMaxStateDims] = {}, xn[kMaxStateDims] = {};
        for (std::size_t d = 0; d < D; ++d) {
          x[d] = v.x[d][s];
          u[d] = controls.combo_values(d % controls.num_controls())[c];
        }
        step(cache, x, u, D, xn);
        for (std::size_t d = 0; d < D; ++d) v.next_row(d, c)[s] = xn[d];
        v.cost_row(c)[s] = stage(cache, x, u, D);
      }
  }
};

inline AffineProblem random_affine_problem(std::mt19937& rng, std::size_t D) {
  AffineProblem p;
  std::uniform_int_distribution<int> nsteps(2, 6), npts(3, 5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Axis> axes;
  for (std::size_t d = 0; d < D; ++d) axes.push_back(Axis::uniform(-1.0, 1.0, static_cast<std::size_t>(npts(rng))));
  p.grid = StateGrid(axes);
  std::vector<std::vector<double>> vals;
  for (std::size_t d = 0; d < D; ++d) vals.push_back({-0.45, -0.1, 0.2, 0.55}), vals.back().resize(D == 1 ? 4 : 2);
  p.controls = ControlGrid(vals);
  p.steps = static_cast<std::size_t>(nsteps(rng));
  for (std::size_t k = 0; k < p.steps; ++k) {
    p.a.push_back(0.6 + 0.5 * u(rng));
    p.w.push_back(0.5 + u(rng));
    p.limit.push_back(0.2 + 0.9 * u(rng));
  }
  return p;
}

}  // namespace hhv::dp::test
