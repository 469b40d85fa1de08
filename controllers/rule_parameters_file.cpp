#include "controllers/rule_parameters_file.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include "core/config.hpp"
#include "core/data_path.hpp"
#include "core/error.hpp"

namespace hhv::ctl {
namespace {

constexpr double kKmh = 1.0 / 3.6;  // km/h → m/s

// Every key of the file, listed once: read_rule_parameters reads them, to_toml writes them.
template <class V>
void bind(V& v, RuleParameters& p) {
  v.number("rule.pressure_reserve_MPa", p.pressure_reserve, 1e6, config::non_negative());
  v.number("rule.assist_margin_MPa", p.assist_margin, 1e6, config::non_negative());
  std::optional<double> speed;
  if (std::isfinite(p.hpm_only_speed_max)) speed = p.hpm_only_speed_max;
  v.optional_number("rule.hpm_only_speed_max_kmh", speed, kKmh, config::positive());
  p.hpm_only_speed_max = speed.value_or(std::numeric_limits<double>::infinity());
  v.number("rule.hpm_only_displacement_max", p.hpm_only_displacement_max, 1.0, config::efficiency());
  v.number("rule.engine_hold_s", p.engine_hold_s, 1.0, config::non_negative());
  v.number("rule.engine_load_min", p.engine_load_min, 1.0, config::fraction());
  v.number("rule.upshift_offset_kmh", p.upshift_offset, kKmh);
  v.number("rule.downshift_offset_kmh", p.downshift_offset, kKmh);
  v.number("rule.regen_share", p.regen_share, 1.0, config::fraction());
}
static_assert(config::field_count<RuleParameters>() == 9, "a RuleParameters field bind() does not list");

template <class V>
void bind(V& v, RuleCalibrationRecord& c) {
  v.text("calibration.command", c.command);
  v.texts("calibration.cycles", c.cycles);
  v.number("calibration.mass_kg", c.mass_kg, 1.0, config::positive());
  v.text("calibration.braking", c.braking, {"ideal", "ibeta", "bd"});
  v.flag("calibration.cap_demand", c.cap_demand);
  v.text("calibration.date", c.date);
  v.text("calibration.algorithm", c.algorithm);
  v.integer("calibration.evaluations", c.evaluations, 0);
  v.number("calibration.objective_thesis", c.objective_thesis, 1.0);
  v.number("calibration.objective_calibrated", c.objective_calibrated, 1.0);
}
static_assert(config::field_count<RuleCalibrationRecord>() == 10, "a record field bind() does not list");

}  // namespace

std::filesystem::path find_rule_parameters(const std::string& name_or_file) {
  DataLookup lookup;
  lookup.kind = "rule parameters";
  lookup.subfolders = {"ems"};
  lookup.extension = ".toml";
  return find_data_file(name_or_file, lookup);
}

namespace {
RuleParametersFile from_table(toml::table root, const std::string& source) {
  config::TomlReader r(std::move(root), source);
  RuleParametersFile f;
  config::KeyLister keys;
  bind(keys, f.parameters);
  bind(keys, f.calibration);
  for (const std::string& key : keys.keys)
    HHV_THROW_UNLESS(key == "rule.hpm_only_speed_max_kmh" || r.has(key),
                     source + ": " + key + " not given (every key but rule.hpm_only_speed_max_kmh is required)");
  bind(r, f.parameters);
  bind(r, f.calibration);
  r.finish();
  try {
    f.parameters.validate();
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return f;
}
}  // namespace

RuleParametersFile parse_rule_parameters(const std::string& text, const std::string& source) {
  return from_table(config::parse_toml(text, source), source);
}

RuleParametersFile read_rule_parameters(const std::filesystem::path& file) {
  return from_table(config::parse_toml_file(file.string()), file.string());
}

std::string to_toml(const RuleParametersFile& f, const std::vector<std::string>& header) {
  config::TomlWriter w;
  RuleParametersFile copy = f;
  bind(w, copy.parameters);
  bind(w, copy.calibration);
  std::string text;
  for (const std::string& line : header) text += "# " + line + "\n";
  if (!header.empty()) text += "\n";
  return text + w.str();
}

}  // namespace hhv::ctl
