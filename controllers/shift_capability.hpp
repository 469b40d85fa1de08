// The HPM's torque-compensation capability during power-on gear shifts (thesis §6.2, "HPM torque
// compensation capability", Fig. 6.11–6.13).
//
// While the engine clutch is open in a power-on shift the HPM drives alone: it replaces the engine's
// driveshaft torque, T_h = T_e i_g / i_h (eq 6.10), i.e. the engine's traction force at the wheels
//   F_req   = T_e i_g i_f η_g η_f / R_w.
// What it can give at HPA pressure P and vehicle speed v is its torque at full displacement at the
// working pressure Δp = P − P_LPA(P) (core/accumulator.hpp pressure_difference), losses included:
//   F_avail = (D Δp / 2π − T_loss(1, Δp, ω_h)) i_h i_f η_h η_f / R_w,   ω_h = i_h i_f v / R_w
// (core/hpm.hpp, eq 2.15), and 0 above the HPM's maximum speed, where its clutch opens (Table 2.2):
// VehiclePlant::hpm_full_wheel_torque. A shift is compensable at P when F_avail ≥ F_req.
//
// Two sets of shifts:
//  - the points of a shift schedule (Fig. 6.11): per adjacent gear pair the upshift (g → g+1) and the
//    downshift (g+1 → g) speed at every pedal grid point a. The schedule's pedal is the traction demand
//    over the engine's full-load envelope at that speed (VehiclePlant::pedal, gear-independent), so the
//    demand at a point is a F_env(v); the engine in the from-gear delivers it up to its full load:
//    F_req = min(a F_env(v), F_max,from(v)).
//  - the gear changes of a run (Fig. 6.12–6.13): consecutive moving steps in different gears, the
//    shift_count of controllers/run_evaluation.hpp. F_req is the engine's wheel force in the step
//    before the change, 0 when it was declutched or motoring (nothing to replace); speed and HPA
//    pressure are those at the change (the end of that step). Power-on events are those with
//    F_req > 0. Each event is tested at the given pressures and at the run's own pressure.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "controllers/ems_case.hpp"
#include "controllers/plant_names.hpp"
#include "controllers/shift_schedule.hpp"
#include "controllers/simulator.hpp"
#include "core/drive_cycle.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::ctl {

/// One point of a shift schedule.
struct ShiftPointCapability {
  int from_gear = 1, to_gear = 2;
  double pedal = 0;                     ///< −, the schedule's pedal grid point
  double speed = 0;                     ///< m/s, the schedule's shift speed there
  double required_force = 0;            ///< N, F_req
  std::vector<double> available_force;  ///< N, F_avail per pressure
  bool compensable(std::size_t i) const { return available_force[i] >= required_force; }
};

/// One gear change of a run.
struct ShiftEventCapability {
  std::size_t step = 0;  ///< the run's step that starts in the new gear
  double time = 0;       ///< s, its start
  int from_gear = 1, to_gear = 2;
  double speed = 0;                     ///< m/s at the change
  double pressure = 0;                  ///< Pa, the run's HPA pressure at the change
  double required_force = 0;            ///< N, F_req (0: the engine was not driving)
  std::vector<double> available_force;  ///< N, F_avail per pressure
  double available_force_actual = 0;    ///< N, F_avail at `pressure`
  bool power_on() const { return required_force > 0; }
  bool compensable(std::size_t i) const { return available_force[i] >= required_force; }
  bool compensable_actual() const { return available_force_actual >= required_force; }
};

/// The gear changes of a run and their compensable shares (NaN over no event).
struct RunShiftCapability {
  std::vector<ShiftEventCapability> events;
  std::size_t power_on_events = 0;
  std::vector<double> share;           ///< per pressure, over every event
  double share_actual = 0;             ///< at the run's own pressure, over every event
  std::vector<double> power_on_share;  ///< per pressure, over the power-on events
  double power_on_share_actual = 0;
};

/// The rule-based EMS on one cycle (as `hhv simulate --strategy rule`) and its shifts.
struct CycleShiftCapability {
  std::string cycle;
  /// The rule-based run, or the failed DP run when the "dp" schedule could not be made.
  EvaluatedRun run;
  ShiftSchedule schedule;                             ///< the schedule the run used
  std::vector<ShiftPointCapability> schedule_points;  ///< of that schedule
  RunShiftCapability shifts;                          ///< of the run (empty unless run.ok())
};

/// @throws InputError naming the first pressure [Pa] that is not finite and > 0.
void check_pressures(std::span<const double> pressures);

/// N at the wheels: F_avail at HPA pressure [Pa] and vehicle speed v [m/s] (0 above the HPM's
/// maximum speed and without hydraulics).
double hpm_available_force(const VehiclePlant& plant, double pressure, double v);

/// Every point of `schedule`: per pair i (gears i+1, i+2) its upshift then its downshift points, in
/// pedal order. @param pressures HPA pressures [Pa], each > 0 (outside the HPA's range allowed).
/// @throws InputError for a pressure ≤ 0 or not finite, or a schedule with another gear count.
std::vector<ShiftPointCapability> schedule_capability(const VehiclePlant& plant, const ShiftSchedule& schedule,
                                                      std::span<const double> pressures);

/// The gear changes of a completed run of `plant` (run.pressure holds the HPA pressure per step).
/// @throws InputError for a bad pressure (as schedule_capability).
RunShiftCapability run_capability(const VehiclePlant& plant, const Run& run, std::span<const double> pressures);

/// `hhv simulate --strategy rule` on the cycle (the DP first when o.rule.schedule is "dp"), the
/// schedule's points and the run's gear changes. An infeasible DP or rule run comes back in `run`.
/// @throws InputError for bad options or pressures.
CycleShiftCapability cycle_shift_capability(const VehicleConfig& vehicle, const DriveCycle& cycle,
                                            const EmsOptions& options, std::span<const double> pressures);

}  // namespace hhv::ctl
