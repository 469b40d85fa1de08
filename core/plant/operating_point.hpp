// What the vehicle plant does at one (step, HPA pressure, HPM displacement, gear) point, and the
// operating modes of thesis Fig. 3.2 (b) it is classified into. Produced by VehiclePlant's scalar
// model (core/plant/vehicle_plant.hpp); every run of every strategy is a sequence of these.
#pragma once

#include <limits>

namespace hhv::plant {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// What the engine does while declutched (HPM driving alone, braking declutched, standstill).
enum class EngineStopPolicy {
  StartStop,  ///< engine off: no fuel
  Idle,       ///< engine idling: idle fuel rate
};

/// Operating modes of Fig. 3.2 (b), plus standstill.
enum class DriveMode : int {
  Standstill = 0,
  HpmOnly = 1,
  EngineOnly = 2,
  Hybrid = 3,
  EngineCharging = 4,
  RegenerativeBraking = 5,
  MechanicalBraking = 6,
};
inline constexpr int kDriveModeCount = 7;
/// "standstill", "hpm_only", "engine_only", "hybrid", "engine_charging", "regenerative_braking",
/// "mechanical_braking".
const char* to_string(DriveMode m);
/// "0=standstill,1=hpm_only,…": the legend of a mode signal.
const char* drive_mode_codes();

struct OperatingPoint {
  bool feasible = false;
  const char* reason = "";      ///< why infeasible
  double cost = kInf;           ///< kg of fuel over the step
  double speed = 0, accel = 0;  ///< m/s, m/s²
  double wheel_torque = 0;      ///< N·m, demand (with the δ of the clutch states chosen)
  double delta = 1;             ///< rotational inertia factor used
  double engine_speed = 0;      ///< rad/s (0 when off)
  double engine_torque = 0;     ///< N·m at the flywheel
  bool engine_coupled = false;  ///< engine clutch closed (or slipping) and running
  bool engine_running = false;
  double fuel_rate = 0;                    ///< kg/s
  double hpm_displacement = 0;             ///< −1…1
  double hpm_speed = 0;                    ///< rad/s
  double hpm_torque = 0;                   ///< N·m at the HPM shaft
  double hpm_wheel_torque = 0;             ///< N·m at the wheels
  double hpm_flow = 0;                     ///< m³/s out of the HPA
  double hpm_efficiency = 0;               ///< overall η of the HPM
  bool hpm_engaged = false;                ///< HPM clutch closed
  double engine_wheel_torque = 0;          ///< N·m at the wheels
  double brake_torque = 0;                 ///< N·m at the wheels, mechanical brakes (>= 0)
  double pressure = 0, pressure_next = 0;  ///< Pa, HPA at the step's start and end
  /// Pa, the HPM's working pressure over the step: the mean Δp = ∫(P_HPA − P_LPA) dV / ΔV of its oil
  /// volume ΔV (mean_pressure_difference() of core/accumulator.hpp), the Δp its torque acts at, so
  /// Δp·hpm_flow·Δt is exactly the stored-energy change; the start-of-step Δp without HPM flow.
  double pressure_difference = 0;
  int gear = 1;  ///< 1-based
  DriveMode mode = DriveMode::Standstill;
  /// Rotating energy at the step's start, where a clutch closing or opening, an engine start or a
  /// gear change makes an inertia's speed jump: J the engine supplies to synchronize (downshift,
  /// clutch closing, cranking, HPM spin-up), J of rotating energy dissipated (upshift, declutching,
  /// engine stop, clutch slip). transition_fuel (kg) is part of cost.
  double transition_work = 0, transition_loss = 0, transition_fuel = 0;
};

}  // namespace hhv::plant
