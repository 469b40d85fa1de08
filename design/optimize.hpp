// Design optimization with the DP inside: the study's [[variable]]s (any numeric vehicle key,
// bounded), objective = the study's (DP or rule-based fuel, L/100 km, weighted over the cases,
// design/evaluate.hpp), design constraints g ≤ 0 of design/evaluate.hpp (braking torque at P_min
// for z, gas volume limit, accumulator mass limit). Variables are scaled to u ∈ [0, 1]^n by their
// bounds. optimize() returns an OptimizeResult of values (design/optimize_result.hpp makes its
// tables and summary); it opens no file and prints nothing.
//
// optimize.method:
//   nlopt   NLopt's optimize.algorithm: LN_COBYLA and GN_ISRES take the constraints natively;
//           LN_BOBYQA, LN_SBPLX, GN_DIRECT_L and GN_CRS2_LM see an exact penalty
//           f + penalty·Σ max(0, g_i) (they handle bounds only).
//   ipopt   Ipopt on a smooth NLP. The DP fuel is not smooth in the design: the state grid moves
//           with P_min, so the optimum's interpolation error jumps by ~0.1 % from point to point,
//           and finite differences of it are noise. Instead each round fits a quadratic surrogate
//           by least squares to the DP at a 3^n (n ≤ 3; else a composite design) sample of the
//           trust region [c − r, c + r], Ipopt minimizes the surrogate (exact gradient and Hessian)
//           subject to the real constraints (smooth, cheap: central differences) inside the
//           region, the DP is evaluated at Ipopt's point, and the region moves there when the DP
//           agrees (ratio actual/predicted decrease ρ > 0; r doubles when ρ > 0.75 at the
//           boundary) or shrinks (r/2); a sample better than both becomes the centre (a guard
//           against the grid noise; accepted = 2). It stops when r or the step falls below
//           optimize.xtol_rel (scaled), or after optimize.surrogate_rounds rounds.
//   pareto  ε-constraint front of fuel against accumulator size: for each ε in
//           optimize.front_gas_volume_max_L, NLopt (optimize.algorithm; LN_COBYLA by default)
//           minimizes fuel subject to gas volume ≤ ε and the other constraints, warm-started from
//           the previous ε's optimum (the study's start for the first), moved to the nearest
//           design of a sample of the box that meets the new limit when it does not.
//
// Every DP evaluation goes to the history (design vector, metrics, the penalized value, the run:
// the ε index for pareto, the round for ipopt). The optimum is the best evaluated point meeting
// the constraints. Before any DP the constraints alone are checked over a sample of the box: when
// no design meets them the result is OptimizeStatus::kInfeasible, with no DP run.
//
// An exception thrown while evaluating a design inside NLopt or Ipopt (an InputError for a
// combination of variable values that makes no valid vehicle, say) stops the optimizer and is
// rethrown by optimize() as it was thrown.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <span>

#include "design/evaluate.hpp"
#include "design/optimize_result.hpp"
#include "design/study.hpp"

namespace hhv::design {

enum class OptimizeEvent {
  kEvaluation,  ///< a design was evaluated (a DP run, not a memoized one)
  kRound,       ///< ipopt: a trust-region round finished
  kFrontPoint,  ///< pareto: the optimizer of one ε finished
};

/// What just happened, for OptimizeOptions::progress; pointers are valid during the call only.
struct OptimizeProgress {
  OptimizeEvent event = OptimizeEvent::kEvaluation;
  std::size_t dp_evaluations = 0;                  ///< so far
  std::size_t run = 0;                             ///< kRound: the round; kFrontPoint: the ε index
  std::span<const double> x;                       ///< kEvaluation: the design, keys' units
  const PointMetrics* metrics = nullptr;           ///< kEvaluation: its metrics
  const SurrogateRound* round = nullptr;           ///< kRound
  const FrontPoint* front_point = nullptr;         ///< kFrontPoint
  const OptimizeEvaluation* front_best = nullptr;  ///< kFrontPoint: its best design; nullptr when none
};

struct OptimizeOptions {
  /// Cores for the DP evaluations (designs evaluated together share them as a sweep does).
  /// 0 (default): the study's `threads`, or when that is 0 too, the machine's hardware threads.
  int cores = 0;
  /// Called on the calling thread after each event. Default: none. An exception thrown from it
  /// stops the optimization and propagates out of optimize().
  std::function<void(const OptimizeProgress&)> progress;
  /// Read before each batch of DP evaluations: once it is true the optimization stops and returns
  /// OptimizeStatus::kCancelled with what was evaluated. Default nullptr: never cancelled.
  const std::atomic<bool>* cancel = nullptr;

  /// @throws InputError naming the field and the rule it broke.
  void validate() const;
};

/// Runs the study's optimization (study.optimize.method).
/// @throws InputError for invalid options, and whatever evaluating a design throws (see above).
OptimizeResult optimize(const Study& study, const OptimizeOptions& options = {});

}  // namespace hhv::design
