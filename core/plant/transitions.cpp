// VehiclePlant's modes and their transitions (core/plant/vehicle_plant.hpp). Where a clutch closes
// or opens, the engine starts or stops or the AMT changes gear between two steps, an inertia's speed
// jumps at the step's start speed v₀, and ½ J (ω₂² − ω₁²) is supplied or lost: the quasi-static
// steps do not resolve the shift's fraction of a second, and δ inside a step only covers speed
// changes at a fixed mode.
//   engine group  J_E = J_e + J_c + J_i at ω_E = max(i_g i_f v / R_w, idle) while coupled; while
//                 declutched J_e + J_c idle (EngineStopPolicy::Idle) or stand (StartStop) and J_i
//                 stands (the AMT in neutral).
//   HPM           J_h at ω_h while its clutch is closed.
//   A rise is work the engine supplies: the AMT's speed control synchronizes the engine before a
//   downshift or a clutch closing, priced at the engine's best BSFC (a lower bound on what the blip
//   costs). From standstill (StartStop) the starter cranks the engine to idle through a battery and
//   alternator chain of efficiency kStarterChainEfficiency, plus engine.start_fuel_g. The HPM's
//   clutch closing on the standing unit spins it up by slip: the driveline supplies twice the
//   unit's energy, half stored and half slip heat (a friction clutch bringing an inertia from rest
//   to speed dissipates what it stores), priced as engine work too: the vehicle's energy it takes
//   is what the powertrain has to replace.
//   A fall is dissipated: the engine slows on its own friction (upshift, declutching, stop), the
//   open HPM spins down.
#include <algorithm>

#include "core/plant/vehicle_plant.hpp"

namespace hhv::plant {

namespace {

// Starter motor (≈ 0.75) × battery round trip (≈ 0.85) × alternator (≈ 0.75): our choice, the
// usual figures of a 24 V truck system (Bosch Automotive Handbook, starter and alternator data).
constexpr double kStarterChainEfficiency = 0.5;

}  // namespace

double VehiclePlant::engine_group_energy(int gear, double v) const {
  const DrivelineParams& dl = config_.driveline;
  const double idle = engine_.idle_speed();
  if (gear > 0) {
    const double ratio = dl.gear_ratios[static_cast<std::size_t>(gear - 1)] * dl.final_drive_ratio;
    const double w = std::max(ratio * v / config_.vehicle.wheel_radius, idle);
    return 0.5 * engine_group_inertia(dl) * w * w;
  }
  if (engine_stop_ == EngineStopPolicy::Idle) return 0.5 * (dl.engine_inertia + dl.clutch_inertia) * idle * idle;
  return 0.0;
}

double VehiclePlant::hpm_energy(bool engaged, double v) const {
  if (!engaged) return 0.0;
  const double w = hpm_.speed_from_driveshaft(config_.driveline.final_drive_ratio * v / config_.vehicle.wheel_radius);
  return 0.5 * config_.driveline.hpm_inertia * w * w;
}

double VehiclePlant::switched_rotating_energy(Mode m, double v) const {
  return engine_group_energy(m.gear, v) + hpm_energy(m.hpm_engaged, v);
}

Transition VehiclePlant::transition(const StepPhysics& step, Mode from, Mode to) const {
  Transition t;
  if (from == to) return t;
  const double v = step.speed_start, sfc = sync_fuel_per_joule_;
  double before = engine_group_energy(from.gear, v);
  if (from.gear == 0 && to.gear > 0 && engine_stop_ == EngineStopPolicy::StartStop) {
    const DrivelineParams& dl = config_.driveline;
    const double idle = engine_.idle_speed();
    const double crank = 0.5 * (dl.engine_inertia + dl.clutch_inertia) * idle * idle;
    t.work += crank;
    t.fuel += crank / kStarterChainEfficiency * sfc + config_.engine.start_fuel;
    before = crank;
  }
  const double engine_rise = engine_group_energy(to.gear, v) - before;
  if (engine_rise > 0.0) {
    t.work += engine_rise;
    t.fuel += engine_rise * sfc;
  } else {
    t.loss -= engine_rise;
  }
  const double hpm_rise = hpm_energy(to.hpm_engaged, v) - hpm_energy(from.hpm_engaged, v);
  if (hpm_rise > 0.0) {
    t.work += 2.0 * hpm_rise;
    t.loss += hpm_rise;
    t.fuel += 2.0 * hpm_rise * sfc;
  } else {
    t.loss -= hpm_rise;
  }
  return t;
}

}  // namespace hhv::plant
