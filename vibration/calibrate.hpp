// Calibration of a detailed torsional network to target natural frequencies (thesis Table 4.3 for
// the 14-DOF model of eq 4.1–4.16, whose parameter Table 4.2 is lost).
//
// Free parameters: the stiffness of chosen shafts and the split of chosen inertia groups; each
// group keeps its reduced inertia Σ J_m s_m² (s_m: the member's speed relative to the group's first
// member), so the calibrated network still reduces exactly to the lumped model (Table 4.4). All
// parameters move in log space within [p0/bound_factor, p0·bound_factor]. The cost is
//     Σ_k (ln f_k / f*_k)²  +  prior_weight · Σ_j (ln p_j / p0_j)²,
// over the known targets f*_k (flexible modes in ascending order of the damped natural frequencies
// |λ|/2π, the quantity the thesis reports), minimized with NLopt's BOBYQA from the prior and from
// deterministic perturbed starts; the best is kept. Deterministic for a given spec.
//
// Note (Courant–Fischer): making shafts rigid can only raise natural frequencies, so a detailed
// model that reduces exactly to the lumped one has its k-th frequency at or below the lumped
// model's k-th. Table 4.3's 212 Hz lies above the 6-DOF model's highest, 193.6 Hz; no consistent
// parameter set reaches it, and the calibration reports the gap instead of hiding it.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "vibration/network.hpp"

namespace hhv::vibration {

struct CalibrationSpec {
  std::vector<std::vector<std::string>> inertia_groups;  // node names; each group's split is free
  std::vector<std::string> free_shafts;                  // stiffness is free
  /// Target frequencies (Hz) of the flexible modes in ascending order; NaN = unknown (not fitted).
  std::vector<double> targets_Hz;
  double prior_weight = 1e-2;
  double bound_factor = 10.0;
  int restarts = 12;
  int max_evaluations = 4000;  // per start
  /// Keep only the part with this node (the vehicle) when computing frequencies.
  std::string keep_part_with = "vehicle";
};

struct CalibrationResult {
  Network network;                     // calibrated
  std::vector<double> frequencies_Hz;  // damped natural frequencies, flexible modes, ascending
  std::vector<double> prior_frequencies_Hz;
  double cost = 0.0;
  double prior_cost = 0.0;
  int evaluations = 0;
};

/// Table 4.3 targets (Hz) for the 13 flexible modes of the hybrid-mode 14-DOF model; the 1st is
/// missing in the text (NaN).
std::vector<double> table_4_3_targets_Hz();

/// The spec used for phhv14: engine, output/driveshaft and final-drive splits and the stiff
/// couplings of the [reduction] list; targets Table 4.3, with the lost 1st frequency replaced by
/// the reduced model's 1st (the thesis: the reduction retains the first five frequencies).
CalibrationSpec phhv14_spec(const Network& prior);

/// Flexible-mode damped natural frequencies of the network's part with `keep_part_with`.
std::vector<double> flexible_frequencies_Hz(const Network& network, const std::string& keep_part_with);

/// @throws InputError for unknown names in the spec.
CalibrationResult calibrate(const Network& prior, const CalibrationSpec& spec);

}  // namespace hhv::vibration
