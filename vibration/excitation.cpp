#include "vibration/excitation.hpp"

#include <cmath>
#include <numbers>
#include <utility>

#include "core/engine.hpp"
#include "core/error.hpp"
#include "core/range.hpp"
#include "vibration/engine_excitation.hpp"

namespace hhv::vibration {
namespace {

void fill_engine(ExcitationSignal& s, double w, const VehicleConfig& v, const ExcitationOptions& o) {
  const EngineModel engine(v.engine);
  const auto p = EngineExcitationParams::from_engine(v.engine);
  EngineTorque t = engine_torque(p, engine, v.engine, w, o.engine_load);
  s.revolutions_per_period = 2.0;
  s.angle_rad = std::move(t.crank_angle);
  s.torque = std::move(t.torque);
  s.pressure = std::move(t.pressure);
  s.gas_torque = std::move(t.gas_torque);
  s.inertia_torque = std::move(t.inertia_torque);
  s.brake_torque = t.brake_torque;
  s.friction_torque = t.friction_torque;
  s.heat_per_cycle = t.heat_per_cycle;
  s.peak_pressure = t.peak_pressure;
}

void fill_hpm(ExcitationSignal& s, double w, const VehicleConfig& v, const ExcitationOptions& o) {
  HHV_THROW_UNLESS(v.has_hydraulics(), "vehicle '" + v.name + "' has no HPM: no HPM excitation");
  auto p = HpmExcitationParams::from_hpm(v.hpm);
  if (o.hpm_step) p.step = *o.hpm_step;
  HpmOperatingPoint op;
  op.speed = w;
  op.high_pressure = o.hpm_high_pressure;
  op.low_pressure = o.hpm_low_pressure;
  op.displacement_fraction = o.hpm_displacement_fraction;
  op.operation = o.hpm_operation;
  HpmTorque t = hpm_torque(p, op);
  s.revolutions_per_period = 1.0;
  s.angle_rad = std::move(t.shaft_angle);
  s.torque = std::move(t.torque);
  s.pressure = std::move(t.pressure);
  s.discharge_area_a = std::move(t.discharge_area_a);
  s.discharge_area_b = std::move(t.discharge_area_b);
  s.ideal_torque = t.ideal_torque;
}

}  // namespace

const char* source_name(ExcitationSource source) { return source == ExcitationSource::Engine ? "engine" : "hpm"; }

ExcitationSource parse_excitation_source(std::string_view name) {
  if (name == "engine") return ExcitationSource::Engine;
  if (name == "hpm") return ExcitationSource::Hpm;
  throw ParameterError("source", "unknown excitation source '" + std::string(name) + "' (valid: engine, hpm)");
}

double default_max_order(ExcitationSource source) { return source == ExcitationSource::Engine ? 12.0 : 72.0; }

ExcitationSignal compute_excitation(ExcitationSource source, double speed_rpm, const VehicleConfig& vehicle,
                                    const ExcitationOptions& options) {
  require_in_range("speed_rpm", speed_rpm, Range::above(0.0));
  const double w = speed_rpm * std::numbers::pi / 30.0;
  ExcitationSignal s;
  s.source = source;
  s.speed_rpm = speed_rpm;
  if (source == ExcitationSource::Engine) {
    fill_engine(s, w, vehicle, options);
  } else {
    fill_hpm(s, w, vehicle, options);
  }
  s.spectrum = order_spectrum(s.torque, s.revolutions_per_period);
  return s;
}

}  // namespace hhv::vibration
