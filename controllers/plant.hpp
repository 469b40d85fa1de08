// The plant a practical strategy drives: exactly the DP's model (dp/problems/vehicle_problem.hpp),
// seen one step at a time at the actual HPA pressure, so that rule-based and DP runs are on the
// same plant and the same step. Plant adds what a strategy needs to *choose* a control and the
// DP does not expose as such: the wheel demands of both clutch states per gear (computed with the
// same core functions as VehicleProblem::operating_point, tests/controllers check they agree),
// the engine's traction envelope (the driver's pedal), the HPM displacement for a wanted wheel
// torque, and the displacement range that keeps the HPA within its pressure limits.
#pragma once

#include <cstddef>

#include "core/braking.hpp"
#include "dp/problems/vehicle_problem.hpp"

namespace hhv::ctl {

inline constexpr std::size_t kMaxGears = dp::VehicleProblem::kMaxGears;
using dp::kInf;

/// What the driver asks at step k, independent of the control.
struct StepDemand {
  std::size_t k = 0;
  double dt = 1, speed = 0, accel = 0;  ///< s, m/s (mean over the step), m/s² (capped if so)
  bool standstill = true;
  bool hpm_engaged = false;             ///< HPM clutch can close (moving, speed within its limit); it
                                        ///< closes only for x ≠ 0 (declutched at x = 0, Table 4.1)
  double hpm_speed = 0;                 ///< rad/s
  double wheel_speed = 0;               ///< rad/s
  std::size_t gears = 0;
  double torque_closed[kMaxGears] = {};  ///< N·m at the wheels, engine clutch closed, per gear
  double torque_open[kMaxGears] = {};    ///< N·m at the wheels, engine declutched, per gear
  /// The same with the HPM declutched (x = 0, Table 4.1): without its inertia.
  double torque_closed_x0[kMaxGears] = {}, torque_open_x0[kMaxGears] = {};
  double envelope_force = 0;             ///< N, engine full-load traction at this speed, best gear
};

class Plant {
 public:
  /// Keeps a reference: `problem` must outlive the Plant.
  explicit Plant(const dp::VehicleProblem& problem);

  const dp::VehicleProblem& problem() const { return problem_; }
  const VehicleConfig& vehicle() const { return problem_.vehicle(); }
  std::size_t num_steps() const { return problem_.num_steps(); }
  std::size_t gears() const { return gears_; }
  bool has_hydraulics() const { return problem_.has_hydraulics(); }
  double pressure_min() const { return p_min_; }  ///< Pa (the DP grid's lower end)
  double pressure_max() const { return p_max_; }  ///< Pa
  const BrakingGeometry& braking() const { return braking_; }

  StepDemand demand(std::size_t k) const;
  /// The plant's response to a control (the DP's scalar model).
  dp::OperatingPoint point(std::size_t k, double pressure, double displacement, int gear) const {
    return problem_.operating_point(k, pressure, displacement, gear);
  }

  /// N, the most traction the engine alone gives at speed v [m/s] in any gear it can run in
  /// (below idle speed: slipping at idle in 1st gear).
  double envelope_force(double v) const;
  /// N, engine full-load traction in gear (1-based) at v; 0 if the engine would overspeed.
  double gear_force_max(int gear, double v) const;
  /// Pedal ∈ [0, 1]: the traction demand (engine-closed demand in `gear`) over the envelope.
  double pedal(const StepDemand& d, int gear) const;

  /// Pa, HPA pressure after step k at displacement x (exact accumulator, as operating_point).
  double pressure_after(const StepDemand& d, double pressure, double x) const;
  /// Largest x ∈ [0, 1] whose step keeps the pressure ≥ floor (default pressure_min(); 0 if none).
  double max_motor_displacement(const StepDemand& d, double pressure, double floor = -1.0) const;
  /// Most negative x ∈ [−1, 0] whose step keeps the pressure ≤ pressure_max() (0 if none).
  double max_pump_displacement(const StepDemand& d, double pressure) const;
  /// HPM wheel torque at displacement x (through the HPM gear and final drive).
  double hpm_wheel_torque(const StepDemand& d, double pressure, double x) const;
  /// x ∈ [−1, 1] giving `wheel_torque` at the wheels; `saturated` when out of reach (x = ±1 then).
  double displacement_for_wheel_torque(const StepDemand& d, double pressure, double wheel_torque,
                                       bool* saturated = nullptr) const;

 private:
  const dp::VehicleProblem& problem_;
  std::size_t gears_ = 0;
  double p_min_ = 0, p_max_ = 0;
  BrakingGeometry braking_;
};

}  // namespace hhv::ctl
