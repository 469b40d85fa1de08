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
#pragma once

#include "core/regen_braking.hpp"
#include "controllers/shift_schedule.hpp"
#include "controllers/simulator.hpp"

namespace hhv::ctl {

class RuleBasedStrategy final : public Strategy {
 public:
  RuleBasedStrategy(ShiftSchedule schedule, RegenBrakingRule braking = {}, double pressure_reserve = 1.0e6);

  std::string name() const override { return "rule"; }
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

  ShiftSchedule schedule_;
  RegenBrakingRule rule_;
  double reserve_ = 1.0e6;  // Pa above P_min kept for steps the engine alone cannot follow
  double wheel_radius_ = 1, beta_ = 0.5;
  int gear_ = 1;
  int forced_ = 0;
  // last step, for signals()
  double pedal_ = 0;
  BrakeAllocation alloc_;
  double regen_actual_ = 0, shortfall_ = 0;
  bool braking_ = false, forced_now_ = false;
};

}  // namespace hhv::ctl
