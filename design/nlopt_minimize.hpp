// One bounded NLopt run on scaled variables u ∈ [0, 1]^n, for every NLopt loop of the design
// module (design/optimize.cpp's sizing study, design/rule_calibration.cpp). Derivative-free
// algorithms only (the objectives are DP or simulation results, not smooth):
//   LN_COBYLA, GN_ISRES   take inequality constraints g_i(u) ≤ 0 natively;
//   LN_BOBYQA, LN_SBPLX, GN_DIRECT_L, GN_CRS2_LM   bounds only: a caller with constraints gives
//                         them a penalized objective (native_constraints() says which).
// The local methods start with a step of `initial_step` (scaled). GN_CRS2_LM and GN_ISRES draw
// random points from NLopt's generator, seeded with `seed` before the run (deterministic).
//
// NLopt turns an exception thrown by a callback into its generic "nlopt failure" and drops it: the
// callbacks keep the first one, stop NLopt with forced_stop, and nlopt_minimize rethrows it.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace hhv::design {

/// The algorithms nlopt_minimize knows, by NLopt's names.
const std::vector<std::string>& nlopt_algorithm_names();
/// Whether `algorithm` takes inequality constraints itself.
bool native_constraints(const std::string& algorithm);

struct NloptRunOptions {
  std::string algorithm = "LN_SBPLX";
  int max_evaluations = 100;
  double xtol_rel = 1e-3;
  double initial_step = 0.1;  ///< local methods: first step, scaled
  unsigned seed = 1;          ///< stochastic methods
};

using ScaledFunction = std::function<double(const std::vector<double>& u)>;

/// Minimizes `objective` from u0 within [0, 1]^n, with `constraints` g_i ≤ 0 passed to NLopt when
/// the algorithm takes them (ignored otherwise). Returns NLopt's termination as a word
/// ("xtol_reached", "maxeval_reached", …). @throws what a callback threw, std::invalid_argument
/// for an unknown algorithm.
std::string nlopt_minimize(const NloptRunOptions& options, std::vector<double> u0, const ScaledFunction& objective,
                           const std::vector<ScaledFunction>& constraints = {});

}  // namespace hhv::design
