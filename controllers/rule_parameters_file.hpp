// The frozen thresholds of `rule-opt` (controllers/rule_based.hpp, RuleParameters) as a TOML file,
// with how they were made: `hhv calibrate-rule` (design/rule_calibration.hpp) writes it, `hhv
// simulate --strategy rule-opt` and `hhv compare --strategies rule-opt` read it (data/ems/rule_opt.toml
// by default, through the data path).
//
//   [rule]          pressure_reserve_MPa, assist_margin_MPa, hpm_only_speed_max_kmh (absent: no limit),
//                   hpm_only_displacement_max, engine_hold_s, engine_load_min, upshift_offset_kmh,
//                   downshift_offset_kmh, regen_share: every key but the speed limit is required;
//   [calibration]   command, cycles, mass_kg, braking, cap_demand, date, algorithm, evaluations,
//                   objective_thesis, objective_calibrated (mean gap to the DP over the cycles):
//                   a record, read and checked for type but not used.
// Bad values are InputErrors naming file:line and the key (exit 2).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "controllers/rule_based.hpp"

namespace hhv::ctl {

/// How a set of rule parameters was calibrated.
struct RuleCalibrationRecord {
  std::string command, braking, date, algorithm;
  std::vector<std::string> cycles;
  double mass_kg = 0;
  bool cap_demand = false;
  int evaluations = 0;
  double objective_thesis = 0, objective_calibrated = 0;  ///< mean gap to the DP, fraction
};

struct RuleParametersFile {
  RuleParameters parameters;
  RuleCalibrationRecord calibration;
};

/// The file a name or path gives: NAME.toml along the data path (sub-folder ems), or the path.
/// @throws InputError as find_data_file does.
std::filesystem::path find_rule_parameters(const std::string& name_or_file);
/// @throws InputError naming file:line and the key.
RuleParametersFile read_rule_parameters(const std::filesystem::path& file);
RuleParametersFile parse_rule_parameters(const std::string& text, const std::string& source);
/// The TOML text, after `header` (comment lines, each written as "# line").
std::string to_toml(const RuleParametersFile& f, const std::vector<std::string>& header = {});

}  // namespace hhv::ctl
