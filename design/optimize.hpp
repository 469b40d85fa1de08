// Design optimization with the DP inside (issue 5 §3): the study's [[variable]]s (any vehicle key,
// bounded), objective = the study's (DP or rule-based fuel, L/100 km, weighted over the cases,
// design/evaluate.hpp), design
// constraints g ≤ 0 of design/evaluate.hpp (braking torque at P_min for z, gas volume limit,
// accumulator mass limit). Variables are scaled to u ∈ [0, 1]^n by their bounds.
//
// optimize.method:
//   nlopt   NLopt's optimize.algorithm: LN_COBYLA and GN_ISRES take the constraints natively;
//           LN_BOBYQA, LN_SBPLX, GN_DIRECT_L and GN_CRS2_LM see an exact penalty
//           f + penalty·Σ max(0, g_i) (they handle bounds only).
//   ipopt   Ipopt on a smooth NLP. The DP fuel is not smooth in the design: the state grid moves
//           with P_min, so the optimum's interpolation error jumps by ~0.1 % from point to point, and
//           finite differences of it are noise. Instead each round fits a quadratic surrogate by
//           least squares to the DP at a 3^n (n ≤ 3; else a composite design) sample of the trust
//           region [c − r, c + r], Ipopt minimizes the surrogate (exact gradient and Hessian) subject to the real constraints (smooth, cheap: central differences) inside
//           the region, the DP is evaluated at Ipopt's point, and the region moves there when the
//           DP agrees (ratio actual/predicted decrease ρ > 0; r doubles when ρ > 0.75 at the
//           boundary) or shrinks (r/2); a sample better than both becomes the centre (a guard against the
//           grid noise; /rounds accepted = 2). It stops when r or the step falls below optimize.xtol_rel
//           (scaled), or after optimize.surrogate_rounds rounds. /rounds records every round.
//   pareto  ε-constraint front of fuel against accumulator size: for each ε in
//           optimize.front_gas_volume_max_L, NLopt (optimize.algorithm; LN_COBYLA by default)
//           minimizes fuel subject to gas volume ≤ ε and the other constraints, warm-started from
//           the previous ε's optimum (the study's start for the first), moved to the nearest
//           design of a sample of the box that meets the new limit when it does not. /front holds
//           one row per ε.
//
// Every DP evaluation goes to /history (design vector, objective, fuel, feasibility, every
// constraint, the penalized value, the run: the ε index for pareto, the round for ipopt). The
// reported optimum is the best evaluated point meeting the constraints. Before any DP the
// constraints alone are checked over a sample of the box: when no design meets them the study is
// infeasible (InfeasibleError, exit 3).
#pragma once

#include <filesystem>
#include <string>

#include "core/summary.hpp"
#include "design/study.hpp"

namespace hhv::design {

/// Runs the study's optimization and writes `output`. @throws InputError, InfeasibleError.
Summary run_optimize(const Study& study, const std::filesystem::path& output, const std::string& command_line,
                     int cores);

}  // namespace hhv::design
