// What a design optimization (design/optimize.hpp) found, and its tables and summary:
//   history_table  one row per design asked for by the optimizers (memoized DP runs repeat):
//                  eval, run, the design, objective_L_per_100km, fuel_g, feasible,
//                  penalized_objective, gas_volume_L, accumulator_mass_kg, brake_margin,
//                  meets_constraints and every constraint value g_<name>
//   rounds_table   ipopt: one row per trust-region round (radius, the centre's and Ipopt's
//                  objective, the surrogate's prediction and rms, ρ, step, Ipopt's status,
//                  accepted, the centre and the new point)
//   front_table    pareto: one row per ε (the best design within it, its objective, fuel, gas
//                  volume, accumulator mass, found)
//   optimize_summary  method, algorithm, how it ended, the best design and its metrics, counts
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/summary.hpp"
#include "design/evaluate.hpp"
#include "design/point_table.hpp"

namespace hhv::design {

/// Constraint values are relative (g = available/required − 1, …): a design within 1e-6 (1 ppm,
/// Ipopt's and COBYLA's feasibility tolerance) meets the constraint.
inline constexpr double kConstraintTolerance = 1e-6;

enum class OptimizeStatus {
  kSolved,      ///< OptimizeResult::best is the best evaluated design meeting the constraints
  kInfeasible,  ///< no design meets the constraints (before any DP, or among those evaluated); see message
  kCancelled,   ///< stopped by OptimizeOptions::cancel; best holds the best design so far, if any
};

/// One design asked for by an optimizer (a row of the history).
struct OptimizeEvaluation {
  std::vector<double> x;  ///< the design, keys' units
  PointMetrics metrics;   ///< constraints[gas_volume] against the run's ε for pareto
  double penalized = 0;   ///< objective (1000 L/100km when infeasible) + penalty · Σ max(0, g)
  int run = 0;            ///< ipopt: the round; pareto: the ε index; nlopt: 0
};

/// One trust-region round of the ipopt method.
struct SurrogateRound {
  std::vector<double> center_x, new_x;             ///< the region's centre and Ipopt's point, keys' units
  double radius = 0;                               ///< half-width, fraction of each variable's range
  double objective_center = 0, objective_new = 0;  ///< L/100km, by the DP
  double predicted = 0, surrogate_rms = 0;         ///< the surrogate at Ipopt's point, its fit error
  double rho = 0;                                  ///< actual / predicted decrease
  double step = 0;                                 ///< max |Δu| of Ipopt's point
  int ipopt_status = 0;
  int accepted = 0;  ///< 0 rejected, 1 Ipopt's point, 2 the best sample of the region
};

/// One ε of the pareto method.
struct FrontPoint {
  double gas_volume_max_L = 0;      ///< ε
  std::string optimizer_status;     ///< NLopt's termination; empty when no design meets ε
  std::optional<std::size_t> best;  ///< into OptimizeResult::history
};

struct OptimizeResult {
  OptimizeStatus status = OptimizeStatus::kSolved;
  std::string message;  ///< kInfeasible: why, naming the study file (and the closest design)
  std::string study_name, method, algorithm;
  std::string constraint_handling;           ///< nlopt: "native" or "exact penalty"
  std::string optimizer_status;              ///< nlopt: NLopt's termination ("xtol_reached", …)
  std::vector<std::string> keys, key_units;  ///< the variables
  std::vector<OptimizeEvaluation> history;
  std::optional<std::size_t> best;     ///< into history
  std::size_t dp_evaluations = 0;      ///< distinct designs evaluated
  std::vector<SurrogateRound> rounds;  ///< ipopt
  std::vector<FrontPoint> front;       ///< pareto
  double wall_seconds = 0;
};

PointTable history_table(const OptimizeResult& result);
PointTable rounds_table(const OptimizeResult& result);
PointTable front_table(const OptimizeResult& result);
Summary optimize_summary(const OptimizeResult& result);

}  // namespace hhv::design
