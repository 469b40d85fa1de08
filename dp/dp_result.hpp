// What the DP engine (dp/solver.hpp) returns: the status, the optimal trajectory with its signals,
// and the solve's figures (evaluations, infeasible nodes, boundary lines, timings, memory).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dp/dp_options.hpp"
#include "dp/grid.hpp"

namespace hhv::dp {
/// The optimal run from x_0, one row per step.
struct DpTrajectory {
  std::size_t steps = 0, dims = 0, num_controls = 0;
  std::vector<double> state;              ///< (steps+1) × dims, x_k at [k*dims + d]
  std::vector<std::uint32_t> control;     ///< steps: control combination index
  std::vector<double> control_value;      ///< steps × num_controls
  std::vector<double> stage_cost;         ///< steps (with the mode transition's cost)
  std::vector<std::uint32_t> mode;        ///< steps+1: mode[0] the initial mode, mode[k+1] that of step k
  std::vector<double> transition_cost;    ///< steps: the part of stage_cost the mode transition costs
  std::vector<std::string> signal_names;  ///< from the problem's signals() hook, if any
  std::vector<double> signals;            ///< steps × signal_names.size()
  double x(std::size_t k, std::size_t d = 0) const { return state[k * dims + d]; }
  double u(std::size_t k, std::size_t j = 0) const { return control_value[k * num_controls + j]; }
  double signal(std::size_t k, std::size_t i) const { return signals[k * signal_names.size() + i]; }
};

struct DpResult {
  DpStatus status = DpStatus::kOptimal;
  std::string message;
  double cost = kInf;                  ///< forward run: Σ stage costs + φ(x_N)
  double terminal_cost = kInf;         ///< φ(x_N) of the forward run
  double cost_to_go_initial = kInf;    ///< interpolated J_0(x_0) from the backward pass
  std::size_t infeasible_step = 0;     ///< when kInfeasible: first step found infeasible
  std::uint64_t evaluations = 0;       ///< state-control evaluations (backward, lines, forward)
  std::uint64_t infeasible_nodes = 0;  ///< Σ over steps of nodes with J = +inf (every control infeasible)
  std::vector<std::uint32_t> infeasible_nodes_per_step;              ///< steps+1
  std::vector<double> line_lo, line_hi, line_cost_lo, line_cost_hi;  ///< boundary lines (kLine), steps+1
  int threads = 0;
  double setup_seconds = 0, backward_seconds = 0, forward_seconds = 0;
  std::size_t memory_bytes = 0;  ///< bytes held by the solver's buffers
  std::size_t slab_states = 0;
  DpTrajectory trajectory;
  bool ok() const { return status == DpStatus::kOptimal; }
  /// One line: status, cost, evaluations, timings, memory.
  std::string brief_report() const;
};

}  // namespace hhv::dp
