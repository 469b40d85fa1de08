// The practical rule-based EMS of thesis §3.3 (Fig. 3.5): torque allocation (§3.3.1),
// regenerative braking (§3.3.2, core/regen_braking.hpp) and a shift schedule (§3.3.3,
// controllers/shift_schedule.hpp), as a Strategy for the forward simulator.
//
// Per step, at the actual HPA pressure P:
//   gear      the schedule's gear at (speed, pedal) from the previous step's gear; if the plant
//             cannot run it (engine overspeed, or a demand above engine + HPM at full load) the
//             nearest lower gear that can (kickdown), else the nearest higher one.
//   traction  (wheel demand > 0) HPM alone, engine declutched and stopped, when the HPM can give
//             the demand at P and its speed within the displacement that keeps P ≥ P_min + reserve;
//             otherwise engine + HPM, the HPM at the largest such displacement (full, unless the
//             HPA is nearly empty) and the engine the rest; engine alone when the HPA is down to
//             its reserve or with the HPM clutch open (above the HPM's maximum speed). The engine
//             never charges the HPA. The reserve (1 MPa above P_min, our choice) is for steps the
//             engine alone cannot follow (a demand above its full load on a cycle that is not
//             capped): there the HPM gives the least displacement that makes the step feasible,
//             down to P_min.
//   braking   (wheel demand ≤ 0) braking force F_b = −T_w/R_w with the engine declutched; the
//             rule splits it (z = F_b/G; the thesis defines z by the deceleration and takes
//             F_b = z G, neglecting road load and rotating inertia — here z is the intensity of the
//             force the brakes must actually give, so the split sums to it); the HPM takes F_brh
//             as far as its torque at P and speed and a full HPA (P ≤ P_max) allow, unless at
//             that small a displacement it leaks more oil than it pumps (then it stays
//             declutched); the mechanical brakes take the rest.
//   standstill HPM valve closed, 1st gear.
// The original vehicle (no hydraulics) runs the same code with the HPM absent: schedule only.
//
// RuleParameters hold the rule's thresholds; the defaults are the thesis's rule above, and
// `rule-opt` is the same code with thresholds calibrated on training cycles
// (design/rule_calibration.hpp). Each threshold moves one physical choice of the rule:
//   pressure_reserve            how far down the HPM may drain the HPA for traction (the reserve above);
//   assist_margin               with the engine coupled the HPM assists only above P_min + reserve +
//                               this: the energy below it is kept for launches on the HPM alone,
//                               where it replaces the engine's worst operating points (0: the
//                               thesis's rule, full assist down to the reserve);
//   hpm_only_speed_max          HPM alone only below this speed: the HPM suits launches (high torque,
//                               low speed), the engine cruising;
//   hpm_only_displacement_max   HPM alone only up to this displacement: at small displacements the
//                               HPM's losses are a large part of its work;
//   engine_hold_s               once the engine has been needed (a traction step the HPM could not
//                               drive alone), it stays coupled for this long: it drives alone where
//                               the HPM alone could take over (a braking stops it, as in the thesis's rule).
//                               An engine start costs about a gram of fuel, so HPM-only spells of
//                               a few seconds between engine steps cost more than they save (0:
//                               the thesis's rule, which restarts);
//   engine_load_min             with the engine coupled the HPM gives only what takes the engine's
//                               torque down to this share of its full load, so that the engine does
//                               not run at the light loads of its worst BSFC (0: the HPM at its
//                               largest displacement, as the thesis);
//   upshift_offset, downshift_offset   added to the schedule's upshift and downshift speeds (the
//                               downshift speed held at most at the upshift's);
//   regen_share                 the regenerative share of a braking force from the thesis's I/β
//                               split (0, eq 3.12–3.15) to the rear-lock line BD of Fig. 3.3 with
//                               no rear mechanical brake below it (1, braking "bd"), linearly.
#pragma once

#include <limits>
#include <string>

#include "core/regen_braking.hpp"
#include "controllers/shift_schedule.hpp"
#include "controllers/simulator.hpp"

namespace hhv::ctl {

/// The rule's thresholds, SI (the thesis's rule as defaults; see the header comment).
struct RuleParameters {
  double pressure_reserve = 1.0e6;                                         ///< Pa above P_min
  double assist_margin = 0.0;                                              ///< Pa above the reserve
  double hpm_only_speed_max = std::numeric_limits<double>::infinity();     ///< m/s
  double hpm_only_displacement_max = 1.0;                                  ///< (0, 1]
  double engine_hold_s = 0.0;                                              ///< s
  double engine_load_min = 0.0;                                            ///< [0, 1] of the full load
  double upshift_offset = 0.0, downshift_offset = 0.0;                     ///< m/s
  double regen_share = 0.0;                                                ///< [0, 1]
  /// @throws InputError naming the parameter and the rule it breaks.
  void validate() const;
  bool operator==(const RuleParameters&) const = default;
};

/// The braking allocation `a` (of allocate_braking) with its regenerative share moved a fraction
/// `share` ∈ [0, 1] of the way to the rear-lock limit (regen_force_limit, braking bd), the
/// mechanical brakes scaled to take the rest (all on the front at share 1).
BrakeAllocation toward_rear_lock(const BrakeAllocation& a, const RegenBrakingRule& rule, const BrakingGeometry& g,
                                 double share);

class RuleBasedStrategy final : public Strategy {
 public:
  /// `name`: "rule" for the thesis's thresholds, "rule-opt" for calibrated ones (run.source).
  RuleBasedStrategy(ShiftSchedule schedule, RuleParameters parameters = {}, RegenBrakingRule braking = {},
                    std::string name = "rule");

  std::string name() const override { return name_; }
  void reset(const VehiclePlant& plant) override;
  Control decide(const VehiclePlant& plant, const StepPhysics& d, double pressure) override;
  void observe(const OperatingPoint& point) override;
  /// pedal, braking_intensity, brake_force_demand_N, brake_front_mech_N, brake_rear_mech_N,
  /// regen_force_demand_N, regen_force_N, brake_segment, rear_lock_limited, gear_forced.
  std::vector<std::string> signal_names() const override;
  std::vector<std::string> signal_units() const override;
  void signals(std::span<double> out) const override;

  const ShiftSchedule& schedule() const { return schedule_; }
  int forced_gear_steps() const { return forced_; }

 private:
  // First feasible gear at displacement x: g, then g−1 … 1, then g+1 … n; 0 if none.
  int feasible_gear(const VehiclePlant& plant, const StepPhysics& d, double p, double x, int g) const;

  ShiftSchedule schedule_;  // with the parameters' shift offsets
  RuleParameters parameters_;
  RegenBrakingRule rule_;
  std::string name_;
  double wheel_radius_ = 1, beta_ = 0.5;
  int gear_ = 1;
  int forced_ = 0;
  double hold_left_ = 0;              // s the engine stays coupled (engine_hold_s)
  bool engine_needed_ = false;        // this step's traction needs the engine
  double dt_ = 0;                     // s, this step's
  // last step, for signals()
  double pedal_ = 0;
  BrakeAllocation alloc_;
  double regen_actual_ = 0, shortfall_ = 0;
  bool braking_ = false, forced_now_ = false;
};

}  // namespace hhv::ctl
