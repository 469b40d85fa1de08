#include "experiments/cli/vibration_options.hpp"

#include <CLI/CLI.hpp>
#include <map>

#include "core/error.hpp"

namespace hhv::cli {

void ModelOptions::add_to(CLI::App& c) {
  c.add_option("--model", model, "driveline preset (phhv6, original6, phhv14, ...) or TOML file")
      ->capture_default_str();
  c.add_option("--mode", mode,
               "working mode of the network (phhv*: hybrid, hpm, engine; original6: engine, disengaged)");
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

void ExcitationFlags::add_to(CLI::App& c, const std::string& source) {
  c.add_option("--vehicle", vehicle, "vehicle preset or TOML giving the engine and HPM parameters")
      ->capture_default_str();
  if (source != "hpm")
    c.add_option("--load", load, "engine: fraction of the full-load brake torque, 0..1")->capture_default_str();
  if (source == "engine") return;
  c.add_option("--pressure-MPa", pressure_MPa, "HPM: high-pressure (HPA) side [MPa]")->capture_default_str();
  c.add_option("--low-pressure-MPa", low_pressure_MPa, "HPM: low-pressure (LPA) side [MPa]")->capture_default_str();
  c.add_option("--displacement", displacement, "HPM: displacement fraction x, (0, 1]")->capture_default_str();
  c.add_option("--operation", operation, "HPM: motor or pump")
      ->check(CLI::IsMember({"motor", "pump"}))
      ->capture_default_str();
}

vibration::ExcitationOptions ExcitationFlags::operating_point() const {
  vibration::ExcitationOptions o;
  o.engine_load = load;
  o.hpm_high_pressure = pressure_MPa * 1e6;
  o.hpm_low_pressure = low_pressure_MPa * 1e6;
  o.hpm_displacement_fraction = displacement;
  o.hpm_operation = operation == "pump" ? vibration::HpmOperation::Pump : vibration::HpmOperation::Motor;
  return o;
}

}  // namespace hhv::cli
