#include "experiments/cli/vibration_options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/format.hpp"
#include "vibration/engine_excitation.hpp"
#include "vibration/hpm_excitation.hpp"

namespace hhv::cli {

void ModelOptions::add_to(CLI::App& c) {
  c.add_option("--model", model, "driveline preset (phhv6, original6, phhv14, ...) or TOML file")->capture_default_str();
  c.add_option("--mode", mode, "working mode of the network (phhv*: hybrid, hpm, engine; original6: engine, disengaged)");
  c.add_option("--gear", gear, "AMT gear, 1..6");
  c.add_option("--mass", mass_kg, "vehicle mass [kg] (J_v = M R_w^2)");
  c.add_option("--hpm-clutch-stiffness", hpm_clutch_stiffness, "HPM clutch stiffness [N*m/rad] (Fig. 4.17)");
  c.add_flag("--all-parts", all_parts, "keep parts not connected to the vehicle (e.g. a disengaged engine)");
}

vibration::Network ModelOptions::network() const {
  vibration::Network n = vibration::load_driveline(model);
  if (!mode.empty()) vibration::apply_mode(n, mode);
  if (gear) vibration::set_gear(n, *gear);
  if (mass_kg) vibration::set_vehicle_mass(n, *mass_kg);
  if (hpm_clutch_stiffness) vibration::set_shaft_stiffness(n, "hpm_clutch_spring", *hpm_clutch_stiffness);
  return n;
}

vibration::System ModelOptions::system(const vibration::Network& n) const {
  vibration::AssembleOptions o;
  if (!all_parts && !n.vehicle_node.empty()) o.keep_part_with = n.vehicle_node;
  return vibration::assemble(n, o);
}

void ExcitationOptions::add_to(CLI::App& c, const std::string& source) {
  c.add_option("--vehicle", vehicle, "vehicle preset or TOML giving the engine and HPM parameters")->capture_default_str();
  if (source != "hpm") c.add_option("--load", load, "engine: fraction of the full-load brake torque, 0..1")->capture_default_str();
  if (source == "engine") return;
  c.add_option("--pressure-MPa", pressure_MPa, "HPM: high-pressure (HPA) side [MPa]")->capture_default_str();
  c.add_option("--low-pressure-MPa", low_pressure_MPa, "HPM: low-pressure (LPA) side [MPa]")->capture_default_str();
  c.add_option("--displacement", displacement, "HPM: displacement fraction x, (0, 1]")->capture_default_str();
  c.add_option("--operation", operation, "HPM: motor or pump")->check(CLI::IsMember({"motor", "pump"}))->capture_default_str();
}

ExcitationSignal compute_excitation(const std::string& source, double speed_rpm, const ExcitationOptions& o,
                                    const VehicleConfig& v, bool fine) {
  HHV_THROW_UNLESS(std::isfinite(speed_rpm) && speed_rpm > 0.0, "--speed-rpm " + format_number(speed_rpm) + " must be > 0");
  const double w = speed_rpm * std::numbers::pi / 30.0;
  ExcitationSignal s;
  s.source = source;
  s.speed_rpm = speed_rpm;
  if (source == "engine") {
    const EngineModel engine(v.engine);
    const auto p = vibration::EngineExcitationParams::from_engine(v.engine);
    vibration::EngineTorque t = vibration::engine_torque(p, engine, v.engine, w, o.load);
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
  } else if (source == "hpm") {
    HHV_THROW_UNLESS(v.has_hydraulics(), "vehicle '" + v.name + "' has no HPM: no HPM excitation");
    auto p = vibration::HpmExcitationParams::from_hpm(v.hpm);
    if (!fine) p.step = 0.05 * std::numbers::pi / 180.0;
    vibration::HpmOperatingPoint op;
    op.speed = w;
    op.high_pressure = o.pressure_MPa * 1e6;
    op.low_pressure = o.low_pressure_MPa * 1e6;
    op.displacement_fraction = o.displacement;
    op.operation = o.operation == "pump" ? vibration::HpmOperation::Pump : vibration::HpmOperation::Motor;
    vibration::HpmTorque t = vibration::hpm_torque(p, op);
    s.revolutions_per_period = 1.0;
    s.angle_rad = std::move(t.shaft_angle);
    s.torque = std::move(t.torque);
    s.pressure = std::move(t.pressure);
    s.discharge_area_a = std::move(t.discharge_area_a);
    s.discharge_area_b = std::move(t.discharge_area_b);
    s.ideal_torque = t.ideal_torque;
  } else {
    throw InputError("unknown excitation source '" + source + "' (valid: engine, hpm)");
  }
  s.spectrum = vibration::order_spectrum(s.torque, s.revolutions_per_period);
  return s;
}

double lowest_order(const vibration::OrderSpectrum& sp) {
  if (sp.amplitudes.empty()) return 0.0;
  const double top = sp.amplitudes[sp.largest()];
  for (std::size_t k = 0; k < sp.amplitudes.size(); ++k) {
    if (sp.amplitudes[k] >= 1e-3 * top && top > 0.0) return sp.orders[k];
  }
  return 0.0;
}

}  // namespace hhv::cli
