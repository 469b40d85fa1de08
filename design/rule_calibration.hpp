// `rule-opt`: the thresholds of the rule-based EMS (controllers/rule_based.hpp, RuleParameters)
// calibrated on training cycles, to be frozen in a file (controllers/rule_parameters_file.hpp).
//
// Objective: the mean over the training cycles of the rule's gap to the DP, F_rule(θ)/F_DP − 1,
// both eq (3.17)-corrected, on the same plant (the options' braking constraint and demand cap);
// F_DP and the rule's shift schedule (o.ems.rule.schedule: "dp" extracts it from that DP, as the
// rule does) computed once per cycle, the rule run per evaluation (~10 ms a cycle). A cycle the
// rule cannot follow at θ counts a gap of 1 (100 %).
//
// The rule's fuel is piecewise constant in its thresholds (a threshold moves the fuel only when
// it moves some step across it), so no gradient: NLopt, bounded, derivative-free
// (design/nlopt_minimize.hpp), in two phases on the box below scaled to [0, 1]^9: a global search
// (GN_DIRECT_L: deterministic, divides the box, needs no start), then a local one (LN_SBPLX) from
// the best point so far. The result is the best point evaluated, the thesis's thresholds (the
// box's clamp of them) among them. Same inputs, same bits.
//
// The box (RuleParameters, SI inside, here in the file's units):
//   pressure_reserve_MPa        [0, 12]     (P_min 17 MPa, start 30 MPa)
//   assist_margin_MPa           [0, 12]
//   hpm_only_speed_max_kmh      [5, 100]    (100: above the HPM's clutch-open speed, no limit)
//   hpm_only_displacement_max   [0.05, 1]
//   engine_hold_s               [0, 60]
//   engine_load_min             [0, 0.8]
//   upshift_offset_kmh          [−10, 10]
//   downshift_offset_kmh        [−10, 10]
//   regen_share                 [0, 1]
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "controllers/ems_case.hpp"
#include "core/drive_cycle.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::design {

/// After each evaluation.
struct RuleCalibrationProgress {
  std::size_t evaluations = 0, budget = 0;  ///< so far, and the two phases' total
  double objective = 0, best = 0;           ///< this evaluation's, the best so far
};

struct RuleCalibrationOptions {
  ctl::EmsOptions ems;  ///< the plant (braking, cap_demand), the DP's grids and the rule's schedule
  int global_evaluations = 1500;  ///< GN_DIRECT_L
  int local_evaluations = 500;    ///< LN_SBPLX
  /// Called on the calling thread before the DPs (with evaluations 0) and after each evaluation.
  std::function<void(const RuleCalibrationProgress&)> progress;
  /// @throws InputError naming the option.
  void validate() const;
};

/// One training cycle's figures, g (eq 3.17-corrected).
struct CalibrationCycle {
  std::string cycle;
  double dp_g = 0, thesis_g = 0, calibrated_g = 0;
};

struct RuleCalibrationResult {
  ctl::RuleParameters parameters;  ///< the best evaluated
  double objective_thesis = 0;     ///< mean gap of the thesis's thresholds (unclamped)
  double objective = 0;            ///< mean gap at `parameters`
  int evaluations = 0;
  std::string algorithm;  ///< "GN_DIRECT_L (N) + LN_SBPLX (M)"
  std::string status;     ///< the phases' NLopt terminations
  std::vector<CalibrationCycle> cycles;
};

/// The calibration of the rule on `cycles` with vehicle v. @throws InputError for bad options or
/// no cycle, InfeasibleError naming the cycle whose DP cannot follow it.
RuleCalibrationResult calibrate_rule(const VehicleConfig& v, const std::vector<DriveCycle>& cycles,
                                     const RuleCalibrationOptions& options);

/// The mean gap of `parameters` on the cycles' cases (what calibrate_rule minimizes), for tests.
double rule_objective(const VehicleConfig& v, const std::vector<DriveCycle>& cycles, const ctl::EmsOptions& ems,
                      const ctl::RuleParameters& parameters);

}  // namespace hhv::design
