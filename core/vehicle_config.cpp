#include "core/vehicle_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/component_bind.hpp"
#include "core/config.hpp"
#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

namespace hhv {
namespace {

using config::efficiency;
using config::positive;

// Every field of every section, listed once: read and written by the same lines ([vehicle], [hpm],
// [hpa] and [lpa] in core/component_bind.hpp, shared with core/ev_config.cpp). Sections whose
// parameter struct has validate() (braking, engine, hpm, hpa, lpa) bind without rules: validate()
// holds each of their ranges, the one rule per key, and read_vehicle() reports it at the key's line.
template <class V>
void bind(V& v, DrivelineParams& p) {
  v.numbers("driveline.gear_ratios", p.gear_ratios, 1.0, config::between(0.2, 20.0));
  v.numbers("driveline.gear_efficiencies", p.gear_efficiencies, 1.0, efficiency());
  v.number("driveline.final_drive_ratio", p.final_drive_ratio, 1.0, config::between(1.0, 20.0));
  v.number("driveline.final_drive_efficiency", p.final_drive_efficiency, 1.0, efficiency());
  // Rotating inertias: a heavy truck's engine with its flywheel is 2-4 kg m², any other shaft of
  // a road vehicle far less; 50 kg m² bounds them all.
  v.number("driveline.engine_inertia_kgm2", p.engine_inertia, 1.0, config::Rule::open_closed(0.0, 50.0));
  v.number("driveline.clutch_inertia_kgm2", p.clutch_inertia, 1.0, config::between(0.0, 50.0));
  v.number("driveline.gearbox_input_inertia_kgm2", p.gearbox_input_inertia, 1.0, config::between(0.0, 50.0));
  v.number("driveline.driveshaft_inertia_kgm2", p.driveshaft_inertia, 1.0, config::between(0.0, 50.0));
  v.number("driveline.final_drive_inertia_kgm2", p.final_drive_inertia, 1.0, config::between(0.0, 50.0));
  v.number("driveline.hpm_inertia_kgm2", p.hpm_inertia, 1.0, config::between(0.0, 50.0));
}

template <class V>
void bind(V& v, ClutchParams& p) {
  v.number("clutch.friction_surfaces", p.friction_surfaces, 1.0, config::between(1.0, 20.0));
  v.number("clutch.friction_coefficient", p.friction_coefficient, 1.0, config::between(0.05, 1.0));
  v.number("clutch.mean_radius_m", p.mean_radius, 1.0, config::between(0.02, 0.5));
  v.number("clutch.max_normal_force_N", p.max_normal_force, 1.0, config::Rule::open_closed(0.0, 1e5));  // trucks: 10-40 kN
}

template <class V>
void bind(V& v, BrakingParams& p) {
  v.numbers("braking.load_points_kg", p.load_points, 1.0);
  v.numbers("braking.cg_to_front_axle_m", p.cg_to_front_axle, 1.0);
  v.numbers("braking.cg_height_m", p.cg_height, 1.0);
  v.numbers("braking.front_brake_share", p.front_brake_share, 1.0);
}

template <class V>
void bind(V& v, EngineParams& p) {
  using units::kRpmToRadPerS;
  std::string source = p.map_source == EngineMapSource::Physics ? "physics" : "csv";
  v.text("engine.map", source, {"physics", "csv"});
  p.map_source = source == "physics" ? EngineMapSource::Physics : EngineMapSource::Csv;
  v.number("engine.idle_speed_rpm", p.idle_speed, kRpmToRadPerS);
  v.number("engine.start_fuel_g", p.start_fuel, 1e-3);
  if (p.map_source == EngineMapSource::Csv) {
    v.text("engine.fuel_map_csv", p.fuel_map_csv);
    v.text("engine.max_torque_csv", p.max_torque_csv);
    return;
  }
  v.number("engine.max_speed_rpm", p.max_speed, kRpmToRadPerS);
  v.integer("engine.cylinders", p.cylinders);
  v.number("engine.bore_mm", p.bore, units::kMillimetre);
  v.number("engine.stroke_mm", p.stroke, units::kMillimetre);
  v.number("engine.compression_ratio", p.compression_ratio, 1.0);
  v.number("engine.bmep_peak_MPa", p.bmep_peak, units::kMPa);
  v.number("engine.idle_bmep_fraction", p.idle_bmep_fraction, 1.0);
  v.number("engine.peak_torque_speed_low_rpm", p.peak_torque_speed_low, kRpmToRadPerS);
  v.number("engine.peak_torque_speed_high_rpm", p.peak_torque_speed_high, kRpmToRadPerS);
  v.number("engine.rated_speed_rpm", p.rated_speed, kRpmToRadPerS);
  v.number("engine.cycle_gamma", p.cycle_gamma, 1.0);
  v.number("engine.intake_pressure_kPa", p.intake_pressure, units::kKPa);
  v.number("engine.volumetric_efficiency", p.volumetric_efficiency, 1.0);
  v.number("engine.relative_efficiency_peak", p.relative_efficiency_peak, 1.0);
  v.number("engine.relative_efficiency_piston_speed_m_per_s", p.relative_efficiency_piston_speed, 1.0);
  v.number("engine.relative_efficiency_curvature_s2_per_m2", p.relative_efficiency_curvature, 1.0);
  v.number("engine.friction_scale", p.friction_scale, 1.0);
  v.number("engine.fuel_lhv_MJ_per_kg", p.fuel_lhv, units::kMJPerKg);
  v.integer("engine.grid_speeds", p.grid_speeds);
  v.integer("engine.grid_torques", p.grid_torques);
}

template <class V>
void bind(V& v, VehicleConfig& c) {
  std::string kind = c.kind == VehicleKind::Phhv ? "phhv" : "original";
  v.text("vehicle.name", c.name);
  v.text("vehicle.kind", kind, {"phhv", "original"});
  c.kind = kind == "phhv" ? VehicleKind::Phhv : VehicleKind::Original;
  bind(v, c.vehicle);
  bind(v, c.driveline);
  bind(v, c.clutch);
  bind(v, c.braking);
  bind(v, c.engine);
  if (c.has_hydraulics()) {
    bind(v, c.hpm);
    bind(v, c.hpa);
    bind(v, c.lpa);
  }
}

// Relative CSV map paths in the file are taken relative to the vehicle file's folder; those of an
// override (--set engine.fuel_map_csv=F.csv) relative to the working directory, as any path typed.
void resolve_map_paths(EngineParams& engine, const std::string& source, const config::TomlReader& reader) {
  const auto base = std::filesystem::path(source).parent_path();
  const std::pair<const char*, std::string*> paths[] = {{"engine.fuel_map_csv", &engine.fuel_map_csv},
                                                         {"engine.max_torque_csv", &engine.max_torque_csv}};
  for (const auto& [key, path] : paths) {
    if (!path->empty() && std::filesystem::path(*path).is_relative() && !base.empty() && !reader.overridden(key)) {
      *path = (base / *path).lexically_normal().string();
    }
  }
}

// The engine keys of the other map kind than `engine`'s (a physics map's bore, stroke, ...; a CSV
// map's file names).
std::vector<std::string> engine_keys_of_the_other_map(const EngineParams& engine) {
  EngineParams mine = engine, other = engine;
  other.map_source = engine.map_source == EngineMapSource::Csv ? EngineMapSource::Physics : EngineMapSource::Csv;
  config::KeyLister of_mine, of_other;
  bind(of_mine, mine);
  bind(of_other, other);
  std::vector<std::string> only_other;
  for (const auto& k : of_other.keys)
    if (std::find(of_mine.keys.begin(), of_mine.keys.end(), k) == of_mine.keys.end()) only_other.push_back(k);
  return only_other;
}

// Rules that involve several keys.
void check_consistency(const VehicleConfig& c, const config::TomlReader& reader) {
  const auto& d = c.driveline;
  HHV_THROW_UNLESS(d.gear_efficiencies.size() == d.gear_ratios.size(),
                   reader.where("driveline.gear_efficiencies") + ": driveline.gear_efficiencies has " +
                       std::to_string(d.gear_efficiencies.size()) + " entries, driveline.gear_ratios has " +
                       std::to_string(d.gear_ratios.size()));
  for (std::size_t g = 1; g < d.gear_ratios.size(); ++g) {
    HHV_THROW_UNLESS(d.gear_ratios[g] < d.gear_ratios[g - 1],
                     reader.where("driveline.gear_ratios") +
                         ": driveline.gear_ratios must decrease from 1st gear up (" + std::to_string(g + 1) +
                         ". gear ratio is not below the " + std::to_string(g) + ".)");
  }
}

DataLookup vehicle_lookup(const std::filesystem::path& data_dir) {
  DataLookup lookup;
  lookup.kind = "vehicle";
  lookup.subfolders = {"vehicles"};
  lookup.extension = ".toml";
  lookup.data_dir = data_dir;
  return lookup;
}

// Reads a vehicle file onto its base (core/config.hpp: a file without one gives every key).
VehicleConfig read_vehicle(toml::table root, const std::string& source, const std::vector<std::string>& overrides,
                           const std::filesystem::path& data_dir, int depth) {
  const std::string base = config::take_base(root, source);
  VehicleConfig base_config;
  if (!base.empty()) {
    const auto path = config::resolve_base(base, source, vehicle_lookup(data_dir), depth + 1);
    base_config = read_vehicle(config::parse_toml_file(path.string()), path.string(), {}, data_dir, depth + 1);
  }
  VehicleConfig config = base_config;
  config::TomlReader reader(std::move(root), source, overrides);
  bind(reader, config);
  if (!config.has_hydraulics()) {
    for (const char* section : {"hpm", "hpa", "lpa"}) {
      HHV_THROW_UNLESS(!reader.has(section),
                       reader.where(section) + ": [" + section +
                           "] given for a vehicle of kind 'original' (it has no hydraulic drive)");
    }
  }
  // An override of the map kind (engine.map=csv on the physics preset) replaces the file's engine
  // description: the file's keys of the other kind go with it. The same keys given by an override
  // are still refused (they would change nothing).
  if (reader.overridden("engine.map"))
    for (const auto& key : engine_keys_of_the_other_map(config.engine))
      if (!reader.overridden(key)) reader.drop(key);
  reader.finish();
  // What the base does not give the file must (a PHHV on an 'original' base: its hydraulics).
  config::KeyLister every, inherited;
  VehicleConfig copy = config;
  bind(every, copy);
  if (!base.empty()) bind(inherited, base_config);
  std::vector<std::string> required;
  for (const auto& key : every.keys)
    if (std::find(inherited.keys.begin(), inherited.keys.end(), key) == inherited.keys.end()) required.push_back(key);
  config::require_every_key(reader, required, source);
  check_consistency(config, reader);
  if (config.engine.map_source == EngineMapSource::Csv) {
    HHV_THROW_UNLESS(!config.engine.fuel_map_csv.empty() && !config.engine.max_torque_csv.empty(),
                     source + ": engine.map = 'csv' needs engine.fuel_map_csv and engine.max_torque_csv");
    resolve_map_paths(config.engine, source, reader);
  }
  // The models' own rules: ranges and cross-key rules (e.g. hpa.pressure_max_MPa > hpa.pressure_min_MPa).
  try {
    check_vehicle(config);
  } catch (const ParameterError& e) {
    throw ParameterError(e.key(), reader.where(e.key()) + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return config;
}

// set_numeric's visitor: walks the same bind() lists as the reader and sets the one key it looks
// for, with the reader's unit factor and rule.
// Without a value it only looks for the key (require_numeric_key).
class NumericKeySetter {
 public:
  NumericKeySetter(std::string_view key, std::optional<double> value)
      : key_(key), value_(value.value_or(0.0)), set_(value.has_value()) {}

  void number(std::string_view key, double& si_value, double to_si, const config::Rule& rule = config::any_finite()) {
    if (key != key_) return;
    found_ = true;
    if (!set_) return;
    HHV_THROW_UNLESS(rule.admits(value_), key_ + " = " + format_number(value_) + " " + rule.describe());
    si_value = value_ * to_si;
  }
  void integer(std::string_view key, int& value, int min = std::numeric_limits<int>::min(),
               int max = std::numeric_limits<int>::max()) {
    if (key != key_) return;
    found_ = true;
    if (!set_) return;
    HHV_THROW_UNLESS(std::isfinite(value_) && value_ == std::trunc(value_),
                     key_ + " = " + format_number(value_) + " must be an integer");
    HHV_THROW_UNLESS(value_ >= min && value_ <= max, key_ + " = " + format_number(value_) + " must be in [" +
                                                         std::to_string(min) + ", " + std::to_string(max) + "]");
    value = static_cast<int>(value_);
  }
  void numbers(std::string_view key, std::vector<double>&, double, const config::Rule& = config::any_finite()) {
    refuse(key, "an array of numbers");
  }
  void text(std::string_view key, std::string&, const std::vector<std::string>& = {}) { refuse(key, "a string"); }
  void flag(std::string_view key, bool&) { refuse(key, "true or false"); }

  bool found() const { return found_; }

 private:
  void refuse(std::string_view key, const char* kind) {
    HHV_THROW_UNLESS(key != key_, key_ + " is " + kind + ", not a single number" +
                                      (set_ ? " (cannot be set to " + format_number(value_) + ")" : std::string()));
  }

  std::string key_;
  double value_;
  bool set_;
  bool found_ = false;
};

// numeric_keys' visitor: the keys of number() and integer() fields.
class NumericKeyLister {
 public:
  void number(std::string_view key, double&, double, const config::Rule& = config::any_finite()) {
    keys.emplace_back(key);
  }
  void integer(std::string_view key, int&, int = 0, int = 0) { keys.emplace_back(key); }
  void numbers(std::string_view, std::vector<double>&, double, const config::Rule& = config::any_finite()) {}
  void text(std::string_view, std::string&, const std::vector<std::string>& = {}) {}
  void flag(std::string_view, bool&) {}

  std::vector<std::string> keys;
};

}  // namespace

VehicleConfig load_vehicle(const std::string& name_or_file, const std::vector<std::string>& overrides,
                           const std::filesystem::path& data_dir) {
  const auto path = find_data_file(name_or_file, vehicle_lookup(data_dir));
  return read_vehicle(config::parse_toml_file(path.string()), path.string(), overrides, data_dir, 0);
}

VehicleConfig parse_vehicle(const std::string& toml_text, const std::string& source,
                            const std::vector<std::string>& overrides) {
  return read_vehicle(config::parse_toml(toml_text, source), source, overrides, {}, 0);
}

std::string to_toml(const VehicleConfig& config) {
  config::TomlWriter writer;
  VehicleConfig copy = config;
  bind(writer, copy);
  return writer.str();
}

namespace {

// Finds `key` in the bind() lists and sets it to `value` when there is one; throws when the key is
// not a numeric key of this vehicle.
void find_numeric_key(VehicleConfig& config, std::string_view key, std::optional<double> value) {
  NumericKeySetter setter(key, value);
  bind(setter, config);
  if (setter.found()) return;
  const auto dot = key.find('.');
  const std::string section(key.substr(0, dot == std::string_view::npos ? 0 : dot + 1));
  if (!config.has_hydraulics() && (section == "hpm." || section == "hpa." || section == "lpa."))
    throw InputError(std::string(key) + ": a vehicle of kind 'original' has no hydraulic drive");
  std::string known;
  for (const auto& k : numeric_keys(config))
    if (!section.empty() && k.starts_with(section)) known += (known.empty() ? "" : ", ") + k.substr(section.size());
  throw InputError(
      "unknown key '" + std::string(key) + "'" +
      (known.empty() ? std::string(" (no numeric key in such a section)") : " (numeric keys there: " + known + ")"));
}

}  // namespace

void set_numeric(VehicleConfig& config, std::string_view key, double value) { find_numeric_key(config, key, value); }

void require_numeric_key(const VehicleConfig& config, std::string_view key) {
  VehicleConfig copy = config;
  find_numeric_key(copy, key, std::nullopt);
}

std::vector<std::string> numeric_keys(const VehicleConfig& config) {
  NumericKeyLister lister;
  VehicleConfig copy = config;
  bind(lister, copy);
  return std::move(lister.keys);
}

void check_vehicle(const VehicleConfig& config) {
  config.braking.validate(config.vehicle.wheelbase);
  config.engine.validate();
  if (config.has_hydraulics()) {
    config.hpm.validate();
    config.hpa.validate();
    config.lpa.validate();
    validate_accumulator_pair(config.hpa, config.lpa);
  }
}

}  // namespace hhv
