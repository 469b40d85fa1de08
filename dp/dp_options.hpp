// Options of the DP engine (dp/solver.hpp): threads, cost-to-go storage, the final-state handling of
// thesis eq (3.1) and the boundary-line method, and a progress callback. Defaults inline.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

namespace hhv::dp {

enum class DpStatus { kOptimal, kInfeasible };
enum class CostToGoStorage { kDouble, kFloat };
enum class BoundaryMethod { kNone, kLine };

const char* to_string(DpStatus s);

/// Terminal cost and constraint on x_N. The terminal cost is
///   φ(x_N) = Σ_d γ_d (x_N,d − r_d) + Σ_d q_d (x_N,d − r_d)² + cost(x_N),  r = reference or x_0,
/// eq (3.1), and +inf outside the window [window_lo, window_hi] when one is given.
struct FinalStateOptions {
  std::vector<double> window_lo;                        ///< per dimension; empty = no window (default)
  std::vector<double> window_hi;                        ///< per dimension; empty = no window (default)
  std::vector<double> linear_penalty;                   ///< γ_d; empty = 0 (default)
  std::vector<double> quadratic_penalty;                ///< q_d; empty = 0 (default)
  std::vector<double> reference;                        ///< r; empty = the initial state x_0 (default)
  std::function<double(std::span<const double>)> cost;  ///< extra φ term; empty = 0 (default)
};

struct DpOptions {
  int threads = 0;  ///< OpenMP threads; 0 = OpenMP default, at most one per block of states
  CostToGoStorage storage = CostToGoStorage::kDouble;  ///< float halves the cost-to-go memory
  BoundaryMethod boundary = BoundaryMethod::kNone;     ///< kLine: 1-D states only, needs a window
  std::size_t slab_states = 0;                         ///< nodes per slab; 0 = automatic (working set ~192 KiB)
  bool store_policy = false;                           ///< keep the argmin control of every node and step
  FinalStateOptions final_state;
  /// Called from the master thread each time a step's per-step invariants are prepared, with
  /// (steps prepared, 2 · steps): the backward pass prepares every step, the forward pass every step
  /// again. For progress bars; must not throw. Empty (default): no call.
  std::function<void(std::size_t, std::size_t)> progress;
  /// @throws InputError naming the option and the rule it broke.
  void validate(std::size_t state_dims) const;
};

}  // namespace hhv::dp
