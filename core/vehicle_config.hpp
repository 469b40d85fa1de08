// A whole vehicle as configuration (issue 2 §3): every parameter of the plant models in one TOML
// file, units in the key names where not SI. Presets live in data/vehicles/ (phhv.toml, the
// thesis's PHHV; original.toml, the truck it was refitted from); a name resolves along the data
// path like a cycle does, a path is read as is. `--set section.key=value` overrides any key.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/accumulator.hpp"
#include "core/braking.hpp"
#include "core/engine.hpp"
#include "core/hpm.hpp"
#include "core/vehicle.hpp"

namespace hhv {

enum class VehicleKind { Phhv, Original };

struct VehicleConfig {
  std::string name = "phhv";          // vehicle.name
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
/// @throws InputError naming file:line (or the --set override) and the key.
VehicleConfig load_vehicle(const std::string& name_or_file, const std::vector<std::string>& overrides = {},
                           const std::filesystem::path& data_dir = {});

/// Reads a vehicle from TOML text (tests; `source` names it in messages).
VehicleConfig parse_vehicle(const std::string& toml_text, const std::string& source,
                            const std::vector<std::string>& overrides = {});

/// The fully resolved configuration as TOML, every key written in its external unit.
std::string to_toml(const VehicleConfig& config);

}  // namespace hhv
