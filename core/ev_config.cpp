#include "core/ev_config.hpp"

#include <algorithm>
#include <cmath>

#include "core/component_bind.hpp"
#include "core/config.hpp"
#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/range.hpp"
#include "core/units.hpp"

namespace hhv {

static_assert(config::field_count<EvConfig>() == 15, "an EvConfig field is not bound");
static_assert(config::field_count<ElectricDriveParams>() == 5, "an ElectricDriveParams field is not bound");
static_assert(config::field_count<InWheelMotorParams>() == 13, "an InWheelMotorParams field is not bound");
static_assert(config::field_count<BatteryPackParams>() == 9, "a BatteryPackParams field is not bound");

namespace {

// Fields bound without rules: the struct's validate() holds each range (one rule per key) and
// read_ev() reports it at the key's line.
template <class V>
void bind(V& v, ElectricDriveParams& p, const std::string& section) {
  const std::string s = section + ".";
  v.text(s + "machine", p.machine);
  v.number(s + "power_peak_kW", p.power_peak, units::kKW);
  v.number(s + "reduction_ratio", p.reduction_ratio, 1.0);
  v.number(s + "reduction_efficiency", p.reduction_efficiency, 1.0);
  v.integer(s + "machines", p.machines);
}

template <class V>
void bind(V& v, InWheelMotorParams& p) {
  v.number("iem.torque_max_Nm", p.torque_max, 1.0);
  v.number("iem.power_max_kW", p.power_max, units::kKW);
  v.number("iem.torque_continuous_Nm", p.torque_continuous, 1.0);
  v.number("iem.power_continuous_kW", p.power_continuous, units::kKW);
  v.number("iem.speed_max_rpm", p.speed_max, units::kRpmToRadPerS);
  v.number("iem.mass_kg", p.mass, 1.0);
  v.number("iem.heat_rejection_continuous_kW", p.heat_rejection_continuous, units::kKW);
  v.number("iem.inverter_loss_W_per_Nm", p.inverter_loss_per_torque, 1.0);
  v.number("iem.iron_hysteresis_loss_kW", p.iron_hysteresis_loss, units::kKW);
  v.number("iem.iron_eddy_loss_kW", p.iron_eddy_loss, units::kKW);
  v.number("iem.friction_torque_Nm", p.friction_torque, 1.0);
  v.integer("iem.grid_speeds", p.grid_speeds);
  v.integer("iem.grid_torques", p.grid_torques);
}

template <class V>
void bind(V& v, BatteryPackParams& p) {
  v.text("battery.module", p.module);
  v.integer("battery.modules_in_series", p.modules_in_series);
  v.integer("battery.strings_in_parallel", p.strings_in_parallel);
  v.number("battery.soc_min", p.soc_min, 1.0);
  v.number("battery.soc_max", p.soc_max, 1.0);
  v.number("battery.soc_initial", p.soc_initial, 1.0);
  v.number("battery.power_discharge_max_kW", p.power_discharge_max, units::kKW);
  v.number("battery.power_charge_max_kW", p.power_charge_max, units::kKW);
  v.number("battery.temperature_C", p.temperature_C, 1.0);
}

template <class V>
void bind(V& v, EvConfig& c) {
  std::string kind = to_string(c.kind);
  v.text("vehicle.name", c.name);
  v.text("vehicle.kind", kind, {"cev", "iev", "ihv"});
  c.kind = kind == "cev" ? EvKind::Cev : kind == "iev" ? EvKind::Iev : EvKind::Ihv;
  bind(v, c.vehicle);
  v.number("vehicle.front_axle_load_share", c.front_axle_load_share, 1.0, config::Rule{0.0, 1.0, true, true});
  v.number("vehicle.auxiliary_power_kW", c.auxiliary_power, units::kKW, config::between(0.0, 100.0));  // a bus's: ~25
  if (c.kind != EvKind::Ihv) {
    bind(v, c.front, "front");
    bind(v, c.rear, "rear");
  }
  if (c.kind == EvKind::Iev) bind(v, c.iem);
  if (c.kind == EvKind::Ihv) {
    bind(v, c.ihm, "ihm");
    v.integer("ihm.units_per_axle", c.ihm_per_axle);
    bind(v, c.chm, "chm");
    bind(v, c.cem, "cem");
    bind(v, c.hpa);
    bind(v, c.lpa);
  }
  bind(v, c.battery);
}

// The sections each kind reads; the others are refused in its file.
const std::vector<std::string>& sections_of(EvKind kind) {
  static const std::vector<std::string> cev{"vehicle", "front", "rear", "battery"};
  static const std::vector<std::string> iev{"vehicle", "front", "rear", "iem", "battery"};
  static const std::vector<std::string> ihv{"vehicle", "ihm", "chm", "cem", "hpa", "lpa", "battery"};
  return kind == EvKind::Cev ? cev : kind == EvKind::Iev ? iev : ihv;
}

// An HPM's validate() names [hpm]; the IHV's two HPMs are [ihm] and [chm].
void validate_hpm_as(const HpmParams& p, const std::string& section) {
  try {
    p.validate();
  } catch (const ParameterError& e) {
    std::string key = e.key(), message = e.what();
    const std::string from = "hpm.", to = section + ".";
    if (key.rfind(from, 0) == 0) key = to + key.substr(from.size());
    for (std::size_t at = 0; (at = message.find(from, at)) != std::string::npos; at += to.size())
      message.replace(at, from.size(), to);
    throw ParameterError(key, message);
  }
}

DataLookup ev_lookup(const std::filesystem::path& data_dir) {
  DataLookup lookup;
  lookup.kind = "electric vehicle";
  lookup.subfolders = {"vehicles"};
  lookup.extension = ".toml";
  lookup.data_dir = data_dir;
  return lookup;
}

// Reads an EV file onto its base (core/config.hpp: a file without one gives every key).
EvConfig read_ev(toml::table root, const std::string& source, const std::vector<std::string>& overrides,
                 const std::filesystem::path& data_dir, int depth) {
  const std::string base = config::take_base(root, source);
  EvConfig base_config;
  if (!base.empty()) {
    const auto path = config::resolve_base(base, source, ev_lookup(data_dir), depth + 1);
    base_config = read_ev(config::parse_toml_file(path.string()), path.string(), {}, data_dir, depth + 1);
  }
  EvConfig c = base_config;
  config::TomlReader reader(std::move(root), source, overrides);
  bind(reader, c);
  const auto& mine = sections_of(c.kind);
  for (const char* section : {"front", "rear", "iem", "ihm", "chm", "cem", "hpa", "lpa", "hpm", "driveline", "engine"}) {
    if (std::find(mine.begin(), mine.end(), section) != mine.end()) continue;
    HHV_THROW_UNLESS(!reader.has(section), reader.where(section) + ": [" + section + "] given for a vehicle of kind '" +
                                               to_string(c.kind) + "' (its sections: " + [&] {
                                                 std::string list;
                                                 for (const auto& s : mine) list += (list.empty() ? "" : ", ") + s;
                                                 return list;
                                               }() + ")");
  }
  reader.finish();
  // What the base does not give the file must (a PHHV on an 'original' base: its hydraulics).
  config::KeyLister every, inherited;
  EvConfig copy = c;
  bind(every, copy);
  if (!base.empty()) bind(inherited, base_config);
  std::vector<std::string> required;
  for (const auto& key : every.keys)
    if (std::find(inherited.keys.begin(), inherited.keys.end(), key) == inherited.keys.end()) required.push_back(key);
  config::require_every_key(reader, required, source);
  try {
    check_ev_config(c);
  } catch (const ParameterError& e) {
    throw ParameterError(e.key(), reader.where(e.key()) + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return c;
}

}  // namespace

const char* to_string(EvKind kind) {
  switch (kind) {
    case EvKind::Cev: return "cev";
    case EvKind::Iev: return "iev";
    case EvKind::Ihv: return "ihv";
  }
  return "cev";
}

void ElectricDriveParams::validate(const std::string& section) const {
  const std::string s = section + ".";
  HHV_THROW_UNLESS(!machine.empty(), s + "machine must name a machine map or 'in_wheel'");
  require_in_range(s + "power_peak_kW", power_peak, Range::closed(0.0, 2000.0), units::kKW);
  require_in_range(s + "reduction_ratio", reduction_ratio, Range::closed(0.1, 30.0));
  require_in_range(s + "reduction_efficiency", reduction_efficiency, Range::open_closed(0.0, 1.0));
  require_parameter(machines >= 1 && machines <= 2, s + "machines", machines, "1 or 2 (per axle)");
}

void check_ev_config(const EvConfig& c) {
  c.battery.validate();
  if (c.kind != EvKind::Ihv) {
    c.front.validate("front");
    c.rear.validate("rear");
  }
  if (c.kind == EvKind::Iev) c.iem.validate();
  if (c.kind == EvKind::Ihv) {
    validate_hpm_as(c.ihm, "ihm");
    require_parameter(c.ihm_per_axle >= 1 && c.ihm_per_axle <= 2, "ihm.units_per_axle", c.ihm_per_axle,
                      "1 or 2");
    validate_hpm_as(c.chm, "chm");
    c.cem.validate("cem");
    require_parameter(std::abs(c.cem.reduction_ratio * c.chm.gear_ratio - 1.0) < 1e-9, "cem.reduction_ratio",
                      c.cem.reduction_ratio,
                      "1 / chm.gear_ratio = " + format_number(1.0 / c.chm.gear_ratio) +
                          " (both give the CEM-to-CHM coupling)");
    c.hpa.validate();
    c.lpa.validate();
    validate_accumulator_pair(c.hpa, c.lpa);
  }
}

EvConfig load_ev_config(const std::string& name_or_path, const std::vector<std::string>& overrides,
                        const std::filesystem::path& data_dir) {
  const auto path = find_data_file(name_or_path, ev_lookup(data_dir));
  return read_ev(config::parse_toml_file(path.string()), path.string(), overrides, data_dir, 0);
}

EvConfig parse_ev_config(const std::string& toml_text, const std::string& source,
                         const std::vector<std::string>& overrides) {
  return read_ev(config::parse_toml(toml_text, source), source, overrides, {}, 0);
}

std::string to_toml(const EvConfig& config) {
  config::TomlWriter writer;
  EvConfig copy = config;
  bind(writer, copy);
  return writer.str();
}

ElectricMachine make_electric_machine(const ElectricDriveParams& drive, const EvConfig& config,
                                      const std::filesystem::path& data_dir) {
  if (drive.machine == "in_wheel") return ElectricMachine(in_wheel_motor_data(config.iem), drive.power_peak);
  return ElectricMachine(load_advisor_machine(find_electric_machine(drive.machine, data_dir)), drive.power_peak);
}

}  // namespace hhv
