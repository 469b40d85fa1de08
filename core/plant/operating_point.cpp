// VehiclePlant's scalar model at one point (the header's step physics, from the core models
// directly) and the Fig. 3.2 (b) classification of the point.
#include <algorithm>
#include <string>

#include "core/plant/vehicle_plant.hpp"
#include "core/vehicle.hpp"

namespace hhv::plant {

const char* to_string(DriveMode m) {
  switch (m) {
    case DriveMode::Standstill: return "standstill";
    case DriveMode::HpmOnly: return "hpm_only";
    case DriveMode::EngineOnly: return "engine_only";
    case DriveMode::Hybrid: return "hybrid";
    case DriveMode::EngineCharging: return "engine_charging";
    case DriveMode::RegenerativeBraking: return "regenerative_braking";
    case DriveMode::MechanicalBraking: return "mechanical_braking";
  }
  return "?";
}

const char* drive_mode_codes() {
  static const std::string codes = [] {
    std::string s;
    for (int m = 0; m < kDriveModeCount; ++m) {
      if (m > 0) s += ',';
      s += std::to_string(m);
      s += '=';
      s += to_string(static_cast<DriveMode>(m));
    }
    return s;
  }();
  return codes.c_str();
}

namespace {

// Fig. 3.2 (b): which machines drive or brake.
DriveMode classify(const OperatingPoint& o, bool standstill) {
  const bool engine_drives = o.engine_coupled && o.engine_torque > 0.0;
  const bool motoring = o.hpm_engaged && o.hpm_displacement * o.hpm_speed > 0.0;
  const bool pumping = o.hpm_engaged && o.hpm_displacement * o.hpm_speed < 0.0;
  if (standstill) return DriveMode::Standstill;
  if (engine_drives && pumping) return DriveMode::EngineCharging;
  if (engine_drives && motoring) return DriveMode::Hybrid;
  if (engine_drives) return DriveMode::EngineOnly;
  if (motoring && o.wheel_torque > 0.0) return DriveMode::HpmOnly;
  if (pumping) return DriveMode::RegenerativeBraking;
  return DriveMode::MechanicalBraking;
}

}  // namespace

OperatingPoint VehiclePlant::operating_point(const StepPhysics& c, double pressure, double x, int gear,
                                             std::optional<Mode> previous) const {
  return point(c, pressure, x, gear, EngineChoice::kCheaper, x != 0.0, previous);
}

OperatingPoint VehiclePlant::operating_point_in(const StepPhysics& c, double pressure, double x, Mode mode,
                                                std::optional<Mode> previous) const {
  return point(c, pressure, x, std::max(mode.gear, 1),
               mode.gear > 0 ? EngineChoice::kCoupled : EngineChoice::kDeclutched, mode.hpm_engaged, previous);
}

OperatingPoint VehiclePlant::point(const StepPhysics& c, double pressure, double x, int gear, EngineChoice choice,
                                   bool hpm_clutch, std::optional<Mode> previous) const {
  OperatingPoint o;
  if (hpm_part(c, pressure, x, hpm_clutch, o)) engine_part(c, gear, choice, previous, o);
  return o;
}

void VehiclePlant::operating_points(const StepPhysics& c, double pressure, double x, std::optional<Mode> previous,
                                    std::span<OperatingPoint> per_gear) const {
  OperatingPoint o;
  const bool hpm_ok = hpm_part(c, pressure, x, x != 0.0, o);
  for (std::size_t g = 0; g < per_gear.size() && g < gear_count_; ++g) {
    per_gear[g] = o;
    if (hpm_ok) engine_part(c, static_cast<int>(g) + 1, EngineChoice::kCheaper, previous, per_gear[g]);
  }
}

bool VehiclePlant::hpm_part(const StepPhysics& c, double pressure, double x, bool hpm_clutch,
                            OperatingPoint& o) const {
  o.speed = c.speed;
  o.accel = c.accel;
  o.pressure = hydraulics_ ? pressure : 0.0;
  o.pressure_next = o.pressure;
  o.hpm_displacement = x;
  o.hpm_speed = c.hpm_speed;
  o.hpm_engaged = hpm_clutch;
  if (hpm_clutch && !c.hpm_can_engage) {
    o.reason = !hydraulics_
                   ? "no HPM"
                   : (c.standstill ? "standstill: HPM valve closed" : "HPM clutch open above its maximum speed");
    return false;
  }
  if (x != 0.0 && !hpm_clutch) {
    o.reason = "HPM clutch open";
    return false;
  }
  if (hydraulics_) {
    o.pressure_difference = pressure_difference(hpa_, lpa_, pressure);
    if (o.hpm_engaged) {
      if (x == 0.0) {  // the held unit is isolated from the accumulators (valve closed): its drag alone
        o.hpm_torque = hpm_.evaluate(0.0, 0.0, c.hpm_speed).torque_shaft;
      } else {
        const HpmStep h = hpm_step(c, pressure, x);
        o.hpm_torque = h.torque.torque_shaft;
        o.hpm_flow = h.flow.flow_from_hpa;
        o.hpm_efficiency = h.torque.eta_mech * h.flow.eta_vol;  // = shaft over hydraulic power (pump: inverse)
        o.pressure_next = h.pressure_next;
        o.pressure_difference = h.pressure_difference;
      }
    }
    o.hpm_wheel_torque = hpm_to_wheel(o.hpm_torque);
    if (x != 0.0 && o.hpm_wheel_torque < c.regen_wheel_torque_min) {
      o.reason = "regenerative braking beyond the braking constraint";
      return false;
    }
  }
  return true;
}

void VehiclePlant::engine_part(const StepPhysics& c, int gear, EngineChoice choice, std::optional<Mode> previous,
                               OperatingPoint& o) const {
  const VehicleParams& vp = config_.vehicle;
  const DrivelineParams& dl = config_.driveline;
  o.gear = gear;
  const std::size_t g = static_cast<std::size_t>(gear - 1);
  const double hpm_ratio = o.hpm_engaged ? config_.hpm.gear_ratio : 0.0;
  // δ of the inertias at a fixed mode (the engine group's term comes from its energy: header)
  const double delta_coupled = rotational_inertia_factor(vp, dl, vp.mass, g, true, hpm_ratio);
  const double delta_declutched = rotational_inertia_factor(vp, dl, vp.mass, g, false, hpm_ratio);
  const double demand_coupled = c.wheel_demand(g, true, o.hpm_engaged);
  const double demand_declutched = c.wheel_demand(g, false, o.hpm_engaged);
  const double r = dl.gear_ratios[g] * dl.final_drive_ratio;
  const double eta = dl.gear_efficiencies[g] * dl.final_drive_efficiency;
  // (a) engine coupled
  const double we = c.engine_speed[g];
  double coupled_fuel = kInf, engine_torque = 0.0;
  const char* why_not_coupled = "";
  const double te = wheel_to_machine_torque(demand_coupled - o.hpm_wheel_torque, r, eta);
  if (!c.gear_allowed[g]) {  // declutched, the AMT sits in neutral: no overspeed
    why_not_coupled = "engine above its maximum speed in this gear";
  } else if (te > c.engine_torque_max[g]) {
    why_not_coupled = hydraulics_ ? "demand above engine + HPM capability at this speed"
                                  : "demand above the engine's capability at this speed";
  } else {
    // T_e: the engine absorbs at most its drag (fuel cut there; the brakes take the rest), none
    // while the clutch slips; between T_drag and 0 it burns the fuel of the Willans line
    engine_torque = std::max(te, c.engine_drag[g]);
    coupled_fuel = engine_.fuel_rate(we, engine_torque) * c.dt;
  }
  // (b) engine declutched
  const bool declutched_ok = demand_declutched - o.hpm_wheel_torque <= 0.0;
  const double idle_rate = engine_.idle_fuel_rate();
  double declutched_fuel = declutched_ok ? (engine_stop_ == EngineStopPolicy::Idle ? idle_rate * c.dt : 0.0) : kInf;
  const char* why_not_declutched = "the HPM cannot cover the demand with the engine declutched";
  if (choice == EngineChoice::kDeclutched) {
    coupled_fuel = kInf;
    why_not_coupled = why_not_declutched;
  }
  if (choice == EngineChoice::kCoupled) declutched_fuel = kInf;
  // the transition from the step before into each option
  Transition to_coupled, to_declutched;
  if (previous) {
    to_coupled = transition(c, *previous, Mode{gear, o.hpm_engaged});
    to_declutched = transition(c, *previous, Mode{0, o.hpm_engaged});
  }
  if (!(declutched_fuel < kInf) && !(coupled_fuel < kInf)) {
    o.reason = why_not_coupled;
    o.wheel_torque = demand_coupled;
    o.delta = delta_coupled;
    return;
  }
  o.feasible = true;
  const Transition& t =
      declutched_fuel + to_declutched.fuel <= coupled_fuel + to_coupled.fuel ? to_declutched : to_coupled;
  o.transition_work = t.work;
  o.transition_loss = t.loss;
  o.transition_fuel = t.fuel;
  if (&t == &to_declutched) {
    o.cost = declutched_fuel + t.fuel;
    o.delta = delta_declutched;
    o.wheel_torque = demand_declutched;
    o.engine_running = engine_stop_ == EngineStopPolicy::Idle;
    o.engine_speed = o.engine_running ? engine_.idle_speed() : 0.0;
    o.fuel_rate = o.engine_running ? idle_rate : 0.0;
    o.brake_torque = o.hpm_wheel_torque - demand_declutched;
  } else {
    o.cost = coupled_fuel + t.fuel;
    o.delta = delta_coupled;
    o.wheel_torque = demand_coupled;
    o.engine_running = o.engine_coupled = true;
    o.engine_speed = we;
    o.engine_torque = engine_torque;
    o.fuel_rate = coupled_fuel / c.dt;  // the engine's own: transition fuel apart
    o.engine_wheel_torque = machine_to_wheel_torque(engine_torque, r, eta);
    o.brake_torque = std::max(0.0, o.engine_wheel_torque + o.hpm_wheel_torque - demand_coupled);
  }
  o.mode = classify(o, c.standstill);
}

}  // namespace hhv::plant
