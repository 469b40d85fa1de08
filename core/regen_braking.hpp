// Regenerative-braking control strategy of thesis §3.3.2 (eq 3.12–3.15, Fig. 3.3–3.4): how a
// braking force F_b = z G is split between the front mechanical brakes F_bf, the rear mechanical
// brakes F_brm and the HPM on the rear (driven) axle F_brh (eq 3.6).
//
//   OA  z ≤ z_A (0.1):       F_bf = 0, F_brm = 0, F_brh = F_b                               (3.12)
//   AB  z_A < z ≤ z_B (0.2): F_bf = (z − z_A)/(z_B − z_A) · F_bf,I(z_B)                    (3.13)
//                            (the thesis's 2(z − 0.1)(L_b + 0.2 H_g) G / L)
//   BC  z_B < z ≤ z_C (0.8): F_bf = F_bf,I(z) = z G (L_b + z H_g)/L  (on the I curve)       (3.14)
//       in AB and BC:        F_brm = (1 − β)/β · F_bf  (the β valve), F_brh = F_b − F_bf − F_brm
//   after C, z > z_C:        F_bf = β F_b, F_brm = (1 − β) F_b, F_brh = 0                  (3.15)
// plus the rear-lock boundary of line BD: for z ≤ φ_r (0.2) the rear force never exceeds the
// rear-lock force at adhesion φ_r, F_br ≤ φ_r G (L_a − z H_g)/L (eq 3.7–3.8); where OA or AB
// would cross it (an unladen, front-heavy truck) the excess moves to the front mechanical brakes
// (with its β share of rear mechanical force). F_brh is never negative: where the β line lies
// above the I curve (the synchronous adhesion below z), braking is all mechanical.
//
// The HPM's torque at the current pressure and speed and a full HPA limit F_brh further: that is
// the simulator's business (controllers/rule_based.hpp); any shortfall goes to the mechanical
// brakes.
#pragma once

#include <string>
#include <vector>

#include "core/braking.hpp"

namespace hhv {

/// The rule's thresholds (thesis values as defaults).
struct RegenBrakingRule {
  double z_hpm_only = 0.1;          ///< point A: HPM alone up to this intensity
  double z_blend_end = 0.2;         ///< point B: on the I curve from here
  double z_regen_max = 0.8;         ///< point C: mechanical only beyond
  double rear_lock_adhesion = 0.2;  ///< φ of line BD (snow/ice margin)
  /// @throws InputError unless 0 < z_A < z_B < z_C and 0 < φ.
  void validate() const;
  bool operator==(const RegenBrakingRule&) const = default;
};

enum class BrakeSegment : int { None = 0, OA = 1, AB = 2, BC = 3, AfterC = 4 };

/// Forces in N (≥ 0, magnitudes); front + rear_mech + regen = total.
struct BrakeAllocation {
  double z = 0;          ///< braking intensity F_b / G
  double total = 0;      ///< F_b
  double front = 0;      ///< F_bf, mechanical
  double rear_mech = 0;  ///< F_brm
  double regen = 0;      ///< F_brh, asked of the HPM
  BrakeSegment segment = BrakeSegment::None;
  bool rear_lock_limited = false;  ///< line BD moved force to the front
};

/// Allocation of a braking force `braking_force` [N] ≥ 0 for the geometry g.
BrakeAllocation allocate_braking(const RegenBrakingRule& rule, const BrakingGeometry& g, double braking_force);

/// The curves of Fig. 3.3–3.4 sampled at intensities z (for plots and tests).
struct BrakingCurves {
  std::vector<double> z, front, rear_mech, regen, regen_ratio;  ///< allocation vs z; ratio = F_brh/F_b
  std::vector<double> ideal_front, ideal_rear;                  ///< I curve at φ = z, eq (3.10)
  std::vector<double> beta_front, beta_rear;                    ///< β line at F_b = z G
  std::vector<double> lock_front, lock_rear;                    ///< line BD: rear lock at φ_r, F_bf from 0
};
/// How much of a braking force the plant lets the HPM take (PlantOptions::braking), the DP's
/// braking variants of the like-with-like gap (controllers/gap_decomposition.hpp):
///   ideal  the HPM's own limits only (its torque, a full HPA), the thesis's DP;
///   ibeta  at most the rule's F_brh of eq (3.12)–(3.15) above (allocate_braking);
///   bd     at most what the rear axle takes without locking and with no rear mechanical brake:
///          the rear-lock line BD of Fig. 3.3 at φ_r for z ≤ φ_r, F_brh ≤ φ_r G (L_a − z H_g)/L,
///          and above it the I curve's rear force at φ = z, z G (L_a − z H_g)/L (a road that gives
///          the intensity z has at least that adhesion); never more than F_b.
enum class BrakingConstraint : int { kIdeal = 0, kIBeta = 1, kRearLock = 2 };
/// "ideal", "ibeta", "bd".
const char* to_string(BrakingConstraint c);
/// @throws InputError unless `name` is ideal, ibeta or bd.
BrakingConstraint braking_constraint_from(const std::string& name);
/// N ≥ 0, the largest regenerative braking force for a braking force `braking_force` ≥ 0 [N].
double regen_force_limit(BrakingConstraint c, const RegenBrakingRule& rule, const BrakingGeometry& g,
                         double braking_force);

BrakingCurves braking_curves(const RegenBrakingRule& rule, const BrakingGeometry& g, std::size_t points = 101);

}  // namespace hhv
