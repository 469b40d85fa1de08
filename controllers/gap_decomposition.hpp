// The like-with-like gap of a causal strategy S to the DP, split into named parts (the thesis's
// Table 3.1 reports only the total: its rule within 1.53 % of its DP). Every part is the
// difference of two runs on the same plant, cycle and mass; they sum to the total exactly.
//
//   total                   F_S − F_DP,ideal, F_S the strategy's eq (3.17)-corrected fuel and
//                           F_DP,ideal the DP's with braking "ideal" (the HPM's own limits)
//   braking_constraint      F_DP,b − F_DP,ideal: the DP held to S's braking constraint b
//                           (core/regen_braking.hpp: the rule carries its own I/β split, "ibeta";
//                           every other strategy the plant's PlantOptions::braking)
//   end_pressure_valuation  F_S − F_S,ctg: eq (3.17)'s worth of S's final pressure p_f against the
//                           DP's own, F_S,ctg = F_S,raw − [J_0(p_0) − J_0(p_f)], J_0 the cost-to-go
//                           at step 0 of the DP with braking b (the best over its modes, linear
//                           between nodes): the fuel a DP starting at p_f instead of p_0 saves
//   gear_choice             F_DP,b,gears − F_DP,b: the DP held to S's gear on each step S drives
//                           coupled (in it, or declutched; VehicleProblemOptions::allowed_modes),
//                           free where S is declutched (it has no gear there)
//   traction_allocation     F_DP,b,modes − F_DP,b,gears: the DP held also to S's machines (engine
//                           coupled or not, HPM clutch closed or open) — the torque allocation
//                           of §3.3.1, which machines drive
//   remainder               F_S,ctg − F_DP,b,modes: with its modes fixed, S's displacements (how
//                           much the HPM gives or takes) against the DP's, and the DP's grid
// A DP variant that cannot follow the cycle leaves its parts NaN and says which in `note`.
#pragma once

#include <string>

#include "controllers/ems_case.hpp"
#include "core/regen_braking.hpp"
#include "core/summary.hpp"

namespace hhv::ctl {

/// kg; the parts and the fuels they come from.
struct GapDecomposition {
  double strategy = 0;              ///< F_S, eq (3.17)-corrected
  double strategy_by_dp_value = 0;  ///< F_S,ctg
  double dp_ideal = 0, dp_braking = 0, dp_gears = 0, dp_modes = 0;
  double braking_constraint = 0, end_pressure_valuation = 0, gear_choice = 0, traction_allocation = 0, remainder = 0,
         total = 0;
  BrakingConstraint braking = BrakingConstraint::kIdeal;  ///< b, S's braking
  std::string note;                                       ///< empty, or the DP variant that failed
};

/// The braking constraint a strategy carries: "rule" its own I/β split (ibeta); "rule-opt" bd when
/// its regen_share is 1 (its split is the rear-lock line), else ibeta (the nearest the DP carries
/// below a blend), ibeta too under the plant's ibeta; any other the plant's.
BrakingConstraint strategy_braking(const std::string& strategy, const EmsOptions& o);

/// The decomposition of `run`, a completed run of a strategy with braking `braking` on vehicle v
/// and `cycle` with options o; `dp_ideal`, a completed solve_dp with braking ideal on the same, is
/// reused when given.
GapDecomposition decompose_gap(const VehicleConfig& v, const DriveCycle& cycle, const EmsOptions& o,
                               const EvaluatedRun& run, BrakingConstraint braking,
                               const EvaluatedRun* dp_ideal = nullptr);

/// Keys <prefix>.<part>_g (grams) and <prefix>.<part> (fraction of F_DP,ideal), the braking and
/// any note.
void add_gap_summary(Summary& s, const std::string& prefix, const GapDecomposition& d);

}  // namespace hhv::ctl
