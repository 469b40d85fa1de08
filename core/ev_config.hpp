// The electric vehicles of the thesis's chapter 7 case study as configuration: the centralized-motor
// EV (CEV, the benchmark SUV with one motor per axle), the in-wheel-motor EV (IEV, four IEMs of
// Table 7.2) and the in-wheel hydraulic hybrid (IHV, Table 7.3: four in-wheel HPMs (IHM), one central
// HPM (CHM) driven by one central electric motor (CEM), HPA and LPA). Presets in data/vehicles/
// (suv_cev.toml, suv_iev.toml, suv_ihv.toml) resolve along the data path like load_vehicle()'s;
// overrides ("section.key=value") replace any key before it is read. Units in the key names where
// not SI, SI inside.
//
// Sections per kind (a section of another kind is refused, naming file:line and the section):
//   cev: [vehicle] [front] [rear] [battery]
//   iev: [vehicle] [front] [rear] [iem] [battery]
//   ihv: [vehicle] [ihm] [chm] [cem] [hpa] [lpa] [battery]
// Rules between keys: for the IHV, cem.reduction_ratio (CEM speed / CHM speed) × chm.gear_ratio
// (CHM speed / CEM shaft speed) = 1, the one coupling said twice; the LPA below the HPA minimum
// (validate_accumulator_pair).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/accumulator.hpp"
#include "core/battery.hpp"
#include "core/electric_machine.hpp"
#include "core/hpm.hpp"
#include "core/in_wheel_motor.hpp"
#include "core/vehicle.hpp"

namespace hhv {

enum class EvKind { Cev, Iev, Ihv };

/// One axle's electric drive (TOML [front] / [rear], or [cem] for the IHV). SI inside.
struct ElectricDriveParams {
  std::string machine = "advisor_MC_PM100_UQM";  // <section>.machine: a map name (find_electric_machine) or "in_wheel"
  double power_peak = 0;                         // <section>.power_peak_kW (W inside), per machine; 0 = unscaled
  double reduction_ratio = 1;      // <section>.reduction_ratio: machine speed / wheel speed (CEM / CHM speed for [cem])
  double reduction_efficiency = 1;  // <section>.reduction_efficiency: single-speed reducer (core/vehicle.hpp convention)
  int machines = 1;                 // <section>.machines: per axle, 1 (CEV) or 2 (IEV, one per wheel)

  /// @throws ParameterError naming "<section>.<key>", its value and the rule.
  void validate(const std::string& section) const;
  bool operator==(const ElectricDriveParams&) const = default;
};

struct EvConfig {
  std::string name = "suv_cev";        // vehicle.name
  EvKind kind = EvKind::Cev;           // vehicle.kind = "cev" | "iev" | "ihv"
  VehicleParams vehicle;               // [vehicle]: the keys of core/vehicle_config.hpp's [vehicle]
  double front_axle_load_share = 0.5;  // vehicle.front_axle_load_share: static share of the weight on the front axle, (0, 1);
                                       // for the traction and braking limits a problem may apply (none applied here)
  double auxiliary_power = 0;          // vehicle.auxiliary_power_kW (W inside): constant electric load on the battery
  ElectricDriveParams front, rear;     // CEV and IEV
  InWheelMotorParams iem;              // IEV ([iem])
  BatteryPackParams battery;           // all
  // IHV (Table 7.3)
  HpmParams ihm;                       // [ihm]: one in-wheel HPM; gear_ratio = IHM speed / wheel speed
  int ihm_per_axle = 2;                // ihm.units_per_axle
  HpmParams chm;                       // [chm]: the central HPM; gear_ratio = CHM speed / CEM speed
  ElectricDriveParams cem;             // [cem]: the central electric motor driving the CHM
  AccumulatorParams hpa;               // [hpa]
  LpaParams lpa;                       // [lpa]

  bool operator==(const EvConfig&) const = default;
};

/// "cev", "iev" or "ihv".
const char* to_string(EvKind kind);

/// Loads a preset name (data/vehicles/NAME.toml along the data path) or a TOML file, applies the
/// overrides, checks every value and the rules between them.
/// @throws InputError naming file:line (or "override key=value") and the key.
EvConfig load_ev_config(const std::string& name_or_path, const std::vector<std::string>& overrides = {},
                        const std::filesystem::path& data_dir = {});

/// Reads an EV from TOML text (tests; `source` names it in messages).
EvConfig parse_ev_config(const std::string& toml_text, const std::string& source,
                         const std::vector<std::string>& overrides = {});

/// The fully resolved configuration as TOML, every key of its kind in its external unit.
std::string to_toml(const EvConfig& config);

/// The components' own rules and those between keys (see the header comment).
/// @throws ParameterError naming the key.
void check_ev_config(const EvConfig& config);

/// The drive's machine: "in_wheel" is in_wheel_motor_data(config.iem), any other name an ADVISOR
/// map found by find_electric_machine(); scaled to drive.power_peak (0: as the data is).
ElectricMachine make_electric_machine(const ElectricDriveParams& drive, const EvConfig& config,
                                      const std::filesystem::path& data_dir = {});

// make_battery_pack(const BatteryPackParams&, data_dir) is declared in core/battery.hpp.

}  // namespace hhv
