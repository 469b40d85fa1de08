// A design study (thesis §2.3, Fig. 2.8): one vehicle, one or more (cycle, mass) cases, parameter
// axes (a sweep) or design variables (an optimization) over any numeric key of the vehicle TOML,
// an objective and design constraints, read from a study TOML file (data/studies/*.toml).
//
//   [study]        name, vehicle (preset or file), set = ["key=value", …] fixed overrides,
//                  objective = "dp" | "rule" | "both", threads (cores to use, 0 = all), data_dir.
//                  "dp": the DP's fuel (the optimum, §3.2); "rule": the rule-based EMS's (§3.3);
//                  "both": the DP's is the objective, the rule's is reported beside it. Fuel is
//                  corrected to the initial pressure by eq (3.17) in both cases (the rule ends
//                  wherever it ends; the DP within its final window).
//   [[case]]       cycle, mass_kg, weight (objective = Σ w·fuel_L_per_100km / Σ w)
//   [dp]           grid_pressure, grid_displacement (odd), final_tolerance_MPa, p0_MPa, cap_demand
//   [rule]         schedule = "dp" | "economic" | "dynamic" | CSV file, hysteresis_kmh,
//                  pressure_reserve_MPa: the rule-based EMS of objective "rule"/"both", with the
//                  defaults of `hhv simulate` (controllers/ems_case.hpp)
//   [[axis]]       key + values = […] or from/to/points (sweeps; the last axis varies fastest)
//   [[variable]]   key, lower, upper, start (optimizations)
//   [constraints]  braking_intensity z (§2.3.2: at P_min the HPM alone brakes at z), braking_speed_kmh,
//                  gas_volume_max_L, accumulator_mass_max_kg
//   [optimize]     method = "nlopt" | "ipopt" | "pareto", algorithm, max_evaluations, xtol_rel,
//                  penalty, surrogate_rounds, trust_radius, front_gas_volume_max_L = […]
//
// Every value is checked where it is read; a bad file is an InputError naming file:line and key
// (exit 2). Every axis/variable key is checked against the vehicle at load time (each axis value,
// and both bounds of each variable, must make a valid vehicle), so that no point fails late.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "controllers/ems_case.hpp"
#include "core/units.hpp"
#include "dp/problems/vehicle_problem.hpp"

namespace hhv::design {

enum class ObjectiveKind { Dp, Rule, Both };
const char* to_string(ObjectiveKind k);

struct StudyCase {
  std::string cycle;  ///< name on the data path or CSV file
  double mass_kg = 7000;
  double weight = 1;
  std::string label;  ///< "<cycle>_<mass>kg", prefix of the case's columns
};

struct StudyAxis {
  std::string key;             ///< vehicle TOML key in its external unit, e.g. hpa.pressure_min_MPa
  std::vector<double> values;  ///< in the key's unit
};

struct StudyVariable {
  std::string key;
  double lower = 0, upper = 0, start = 0;
};

// The defaults are the libraries' own (dp::VehicleProblemOptions, ctl::RuleOptions).
struct DpSettings {
  std::size_t grid_pressure = dp::VehicleProblemOptions{}.pressure_points;
  std::size_t grid_displacement = dp::VehicleProblemOptions{}.displacement_points;
  double final_tolerance_MPa = units::Pa_to_MPa(dp::VehicleProblemOptions{}.final_tolerance);
  std::optional<double> p0_MPa;  ///< default hpa.pressure_initial_MPa of each point's vehicle
  bool cap_demand = false;
};

struct RuleSettings {
  std::string schedule = ctl::RuleOptions{}.schedule;  ///< dp (from a DP run) | economic | dynamic | CSV file
  std::size_t schedule_gears = 0;                      ///< CSV: the gears it schedules (checked against the vehicle)
  std::string schedule_hash;                           ///< CSV: FNV-1a of its contents (in the fingerprint)
  double hysteresis_kmh = ctl::RuleOptions{}.hysteresis_kmh;
  double pressure_reserve_MPa = units::Pa_to_MPa(ctl::RuleParameters{}.pressure_reserve);
};

struct DesignConstraints {
  double braking_intensity = 0;   ///< z; 0 = no braking requirement
  double braking_speed_kmh = 30;  ///< vehicle speed at which the HPM's braking torque is evaluated
  double gas_volume_max_L = std::numeric_limits<double>::infinity();
  double accumulator_mass_max_kg = std::numeric_limits<double>::infinity();
};

struct OptimizeSettings {
  std::string method = "nlopt";                ///< nlopt | ipopt | pareto
  std::string algorithm = "LN_COBYLA";         ///< NLopt algorithm (nlopt, pareto)
  int max_evaluations = 60;                    ///< DP evaluations per optimizer run
  double xtol_rel = 1e-3;                      ///< relative step tolerance on the scaled variables
  double penalty = 100;                        ///< exact-penalty weight (objective units per unit violation)
  int surrogate_rounds = 8;                    ///< ipopt: trust-region rounds of the quadratic surrogate
  double trust_radius = 0.25;                  ///< ipopt: initial half-width, fraction of each variable's range
  std::vector<double> front_gas_volume_max_L;  ///< pareto: ε values of the volume constraint
};

struct Study {
  std::string source;  ///< file name, for messages
  std::string name = "study";
  std::string vehicle = "phhv";
  std::vector<std::string> set;
  std::string data_dir;
  ObjectiveKind objective = ObjectiveKind::Dp;
  int threads = 0;
  std::vector<StudyCase> cases;
  DpSettings dp;
  RuleSettings rule;
  std::vector<StudyAxis> axes;
  std::vector<StudyVariable> variables;
  DesignConstraints constraints;
  OptimizeSettings optimize;
  std::string text;  ///< the study file as read (stored in result files)
  /// The content of every input the study reads outside itself, as read by parse_study, one
  /// "what = hash" line each: the resolved vehicle (every key, overrides applied), each case's
  /// cycle samples, a CSV engine map's two files and a CSV schedule's bytes. Names do not count:
  /// a cycle file edited under the same name is another study.
  std::string inputs;

  /// Number of sweep points (product of the axis sizes; 1 with no axis).
  std::size_t num_points() const;
  /// Axis values of sweep point i (last axis fastest).
  std::vector<double> point(std::size_t i) const;
  /// Keys of the design vector: the axes' (sweeps) or the variables' (optimizations).
  std::vector<std::string> design_keys() const;
  /// 16 hex digits over the whole resolved study (to_toml) less what cannot change a point's
  /// results (name, threads; the rule's settings while only the DP runs), the content of its
  /// inputs (`inputs`) and the hhv build's git commit: a checkpoint of another study is refused.
  std::string fingerprint() const;
};

/// Reads and checks a study file. `kind` = "sweep" needs [[axis]], "optimize" needs [[variable]].
/// @throws InputError naming file:line and key.
Study load_study(const std::filesystem::path& file, const std::string& kind);
/// The same from text (`source` names it in messages).
Study parse_study(const std::string& text, const std::string& source, const std::string& kind);

/// The resolved study as a study file: every key with its value, defaults included (but a limit of
/// none and an empty list, absent), axes as values lists; parse_study reads it back to the same study.
std::string to_toml(const Study& study);

/// 64-bit FNV-1a of a text, as 16 hex digits.
std::string fnv1a_hex(const std::string& text);

}  // namespace hhv::design
