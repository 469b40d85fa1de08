// A whole vehicle as configuration: every parameter of the plant models in one TOML file, units in
// the key names where not SI. Presets live in data/vehicles/ (phhv.toml, the thesis's PHHV;
// original.toml, the truck it was refitted from); a name resolves along the data path like a cycle
// does, a path is read as is. Overrides ("section.key=value") replace any key before it is read.
// An override of engine.map (csv on the physics preset) replaces the file's engine description: the
// file's keys of the other map kind are dropped with it; map files named by an override are relative
// to the working directory, those named in a file to the file's folder.
//
// A loaded config can be changed key by key without TOML text (design variables of a study):
// set_numeric() takes a numeric key and a value in the key's external unit, converts and checks it
// with the same rule the loader uses (both read one list of fields), and check_vehicle() checks the
// rules between keys once every key is set.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/accumulator.hpp"
#include "core/braking.hpp"
#include "core/engine.hpp"
#include "core/hpm.hpp"
#include "core/vehicle.hpp"

namespace hhv {

enum class VehicleKind { Phhv, Original };

struct VehicleConfig {
  std::string name = "phhv";             // vehicle.name
  VehicleKind kind = VehicleKind::Phhv;  // vehicle.kind = "phhv" | "original"
  VehicleParams vehicle;
  DrivelineParams driveline;
  ClutchParams clutch;
  EngineParams engine;
  BrakingParams braking;  // [braking]: CG and brake proportioning per load (§3.3.2)
  // The hydraulic drive; ignored (and refused in the file) for VehicleKind::Original.
  HpmParams hpm;
  AccumulatorParams hpa;
  LpaParams lpa;

  bool has_hydraulics() const { return kind == VehicleKind::Phhv; }
  bool operator==(const VehicleConfig&) const = default;
};

/// Loads a preset name (data/vehicles/NAME.toml along the data path) or a TOML file, applies the
/// overrides, checks every value and the consistency between them.
/// @throws InputError naming file:line (or "override key=value") and the key.
VehicleConfig load_vehicle(const std::string& name_or_file, const std::vector<std::string>& overrides = {},
                           const std::filesystem::path& data_dir = {});

/// Reads a vehicle from TOML text (tests; `source` names it in messages).
VehicleConfig parse_vehicle(const std::string& toml_text, const std::string& source,
                            const std::vector<std::string>& overrides = {});

/// The fully resolved configuration as TOML, every key written in its external unit.
std::string to_toml(const VehicleConfig& config);

/// Sets one numeric key of the TOML file ("hpa.gas_volume_L", "engine.cylinders") to `value` in
/// the key's unit: converted to SI as load_vehicle converts it and checked against the rule the
/// reader checks (an integer key takes only whole values). The ranges of the keys whose component
/// validates them (engine, hpm, hpa, lpa, braking) and the rules between keys are check_vehicle()'s,
/// to be called once every key is set.
/// @throws InputError naming the key: unknown for this vehicle (a csv engine map has no physics
///         keys, an 'original' vehicle no hpm/hpa/lpa), not a single number, or outside its rule.
void set_numeric(VehicleConfig& config, std::string_view key, double value);

/// Checks that set_numeric() takes `key` for this vehicle (whatever the value's own rule).
/// @throws InputError naming the key, as set_numeric() does.
void require_numeric_key(const VehicleConfig& config, std::string_view key);

/// The keys set_numeric() accepts for this vehicle, in file order.
std::vector<std::string> numeric_keys(const VehicleConfig& config);

/// The component models' own rules, which load_vehicle also checks after reading: the ranges of
/// their keys and the rules between keys (e.g. hpa.pressure_max_MPa > hpa.pressure_min_MPa).
/// @throws ParameterError naming the key (InputError for a rule on list lengths).
void check_vehicle(const VehicleConfig& config);

}  // namespace hhv
