#include "design/study.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "controllers/shift_schedule.hpp"
#include "core/limits.hpp"
#include "core/config.hpp"
#include "core/drive_cycle.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/vehicle_config.hpp"
#include "core/version.hpp"

namespace hhv::design {
namespace {

using config::Rule;

std::string line_of(const toml::node& n, const std::string& source) {
  return source + ":" + std::to_string(n.source().begin.line);
}

// Takes an array of tables out of the root (so the section reader does not see it as unknown).
std::vector<std::pair<toml::table, std::string>> take_tables(toml::table& root, const char* name,
                                                             const std::string& source) {
  std::vector<std::pair<toml::table, std::string>> out;
  auto* node = root.get(name);
  if (node == nullptr) return out;
  auto* arr = node->as_array();
  HHV_THROW_UNLESS(arr != nullptr && arr->is_array_of_tables(),
                   line_of(*node, source) + ": " + name + " must be an array of tables ([[" + name + "]])");
  // Moved, not copied: a copied toml++ node loses its source position (the line in messages).
  for (auto& el : *arr) {
    const std::string where = line_of(el, source);
    out.emplace_back(std::move(*el.as_table()), where);
  }
  root.erase(name);
  return out;
}

// Checks that the base vehicle with `key` set to `value` (in the key's unit) is a valid vehicle.
void check_vehicle_key(const VehicleConfig& base, const std::string& key, double value, const std::string& where) {
  VehicleConfig v = base;
  try {
    set_numeric(v, key, value);
    check_vehicle(v);
  } catch (const InputError& e) {
    throw InputError(where + ": " + key + " = " + format_number(value) + " does not make a valid vehicle: " + e.what());
  }
}

}  // namespace

const char* to_string(ObjectiveKind k) {
  switch (k) {
    case ObjectiveKind::Dp: return "dp";
    case ObjectiveKind::Rule: return "rule";
    case ObjectiveKind::Both: return "both";
  }
  return "?";
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::size_t Study::num_points() const {
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.values.size();
  return n;
}

std::vector<double> Study::point(std::size_t i) const {
  std::vector<double> x(axes.size());
  for (std::size_t d = axes.size(); d-- > 0;) {
    const std::size_t n = axes[d].values.size();
    x[d] = axes[d].values[i % n];
    i /= n;
  }
  return x;
}

std::vector<std::string> Study::design_keys() const {
  std::vector<std::string> k;
  for (const auto& a : axes) k.push_back(a.key);
  for (const auto& v : variables) k.push_back(v.key);
  return k;
}

std::string Study::fingerprint() const {
  std::ostringstream s;
  // The build too: results of another hhv (other physics, perhaps) are never mixed into a sweep.
  s << "build=" << git_commit() << "\n";
  s << "vehicle=" << to_toml(load_vehicle(vehicle, set, data_dir)) << "\nobjective=" << to_string(objective) << "\n";
  for (const auto& c : cases)
    s << "case " << c.cycle << " " << format_number(c.mass_kg) << " " << format_number(c.weight) << "\n";
  s << "dp " << dp.grid_pressure << " " << dp.grid_displacement << " " << format_number(dp.final_tolerance_MPa) << " "
    << (dp.p0_MPa ? format_number(*dp.p0_MPa) : "-") << " " << dp.cap_demand << "\n";
  if (objective != ObjectiveKind::Dp)
    s << "rule " << rule.schedule << " " << rule.schedule_hash << " " << format_number(rule.hysteresis_kmh) << " "
      << format_number(rule.pressure_reserve_MPa) << "\n";
  for (const auto& a : axes) {
    s << "axis " << a.key;
    for (double v : a.values) s << " " << format_number(v);
    s << "\n";
  }
  s << "constraints " << format_number(constraints.braking_intensity) << " "
    << format_number(constraints.braking_speed_kmh) << " " << format_number(constraints.gas_volume_max_L) << " "
    << format_number(constraints.accumulator_mass_max_kg) << "\n";
  return fnv1a_hex(s.str());
}

Study load_study(const std::filesystem::path& file, const std::string& kind) {
  toml::table root = config::parse_toml_file(file.string());  // checks existence, size, syntax
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return parse_study(text.str(), file.string(), kind);
}

Study parse_study(const std::string& text, const std::string& source, const std::string& kind) {
  toml::table root = config::parse_toml(text, source);
  Study s;
  s.source = source;
  s.text = text;
  auto cases = take_tables(root, "case", source);
  auto axes = take_tables(root, "axis", source);
  auto vars = take_tables(root, "variable", source);
  // study.set: an array of strings, read here (the reader has no string arrays).
  if (auto* st = root.get("study"); st && st->is_table()) {
    if (auto* set = st->as_table()->get("set")) {
      const auto* arr = set->as_array();
      HHV_THROW_UNLESS(arr != nullptr, line_of(*set, source) + ": study.set must be an array of \"key=value\" strings");
      for (const auto& el : *arr) {
        HHV_THROW_UNLESS(el.is_string(),
                         line_of(*set, source) + ": study.set must be an array of \"key=value\" strings");
        s.set.push_back(*el.value<std::string>());
      }
      st->as_table()->erase("set");
    }
  }

  config::TomlReader r(std::move(root), source);
  r.text("study.name", s.name);
  r.text("study.vehicle", s.vehicle);
  r.text("study.data_dir", s.data_dir);
  std::string objective = "dp";
  r.text("study.objective", objective, {"dp", "rule", "both"});
  s.objective = objective == "rule"   ? ObjectiveKind::Rule
                : objective == "both" ? ObjectiveKind::Both
                                      : ObjectiveKind::Dp;
  r.integer("study.threads", s.threads, 0, kMaxThreads);
  int gp = static_cast<int>(s.dp.grid_pressure), gd = static_cast<int>(s.dp.grid_displacement);
  r.integer("dp.grid_pressure", gp, 2, static_cast<int>(kMaxGridPoints));
  r.integer("dp.grid_displacement", gd, 2, static_cast<int>(kMaxGridPoints));
  s.dp.grid_pressure = static_cast<std::size_t>(gp);
  s.dp.grid_displacement = static_cast<std::size_t>(gd);
  r.number("dp.final_tolerance_MPa", s.dp.final_tolerance_MPa, 1.0, config::positive());
  if (r.has("dp.p0_MPa")) {
    double p0 = 0;
    r.number("dp.p0_MPa", p0, 1.0, config::positive());
    s.dp.p0_MPa = p0;
  }
  r.flag("dp.cap_demand", s.dp.cap_demand);
  HHV_THROW_UNLESS(s.dp.grid_displacement % 2 == 1,
                   r.where("dp.grid_displacement") + ": dp.grid_displacement = " + std::to_string(gd) +
                       " must be odd, so that the grid holds x = 0 (HPM valve closed)");
  r.text("rule.schedule", s.rule.schedule);
  if (s.rule.schedule != "dp" && s.rule.schedule != "economic" && s.rule.schedule != "dynamic") {
    HHV_THROW_UNLESS(std::filesystem::is_regular_file(s.rule.schedule),
                     r.where("rule.schedule") + ": rule.schedule = '" + s.rule.schedule +
                         "': not dp, economic, dynamic or an existing CSV file");
    try {  // read once here, so that a bad file stops the study before its first point
      s.rule.schedule_gears = ctl::ShiftSchedule::read_csv(s.rule.schedule).gears();
    } catch (const InputError& e) {
      throw InputError(r.where("rule.schedule") + ": rule.schedule = '" + s.rule.schedule + "': " + e.what());
    }
    std::ifstream in(s.rule.schedule, std::ios::binary);
    std::ostringstream csv;
    csv << in.rdbuf();
    s.rule.schedule_hash = fnv1a_hex(csv.str());
  }
  r.number("rule.hysteresis_kmh", s.rule.hysteresis_kmh, 1.0, config::non_negative());
  r.number("rule.pressure_reserve_MPa", s.rule.pressure_reserve_MPa, 1.0, config::non_negative());
  r.number("constraints.braking_intensity", s.constraints.braking_intensity, 1.0, Rule{0.0, 1.0, false, false});
  r.number("constraints.braking_speed_kmh", s.constraints.braking_speed_kmh, 1.0, config::positive());
  r.number("constraints.gas_volume_max_L", s.constraints.gas_volume_max_L, 1.0, config::positive());
  r.number("constraints.accumulator_mass_max_kg", s.constraints.accumulator_mass_max_kg, 1.0, config::positive());
  r.text("optimize.method", s.optimize.method, {"nlopt", "ipopt", "pareto"});
  r.text("optimize.algorithm", s.optimize.algorithm,
         {"LN_COBYLA", "LN_BOBYQA", "LN_SBPLX", "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES"});
  r.integer("optimize.max_evaluations", s.optimize.max_evaluations, 1, 100000);
  r.number("optimize.xtol_rel", s.optimize.xtol_rel, 1.0, config::positive());
  r.number("optimize.penalty", s.optimize.penalty, 1.0, config::positive());
  r.integer("optimize.surrogate_rounds", s.optimize.surrogate_rounds, 1, 100);
  r.number("optimize.trust_radius", s.optimize.trust_radius, 1.0, Rule{0.0, 1.0, true, false});
  r.numbers("optimize.front_gas_volume_max_L", s.optimize.front_gas_volume_max_L, 1.0, config::positive());
  r.finish();

  // The base vehicle must load (fixed overrides included); every design key is checked against it.
  VehicleConfig base;
  try {
    base = load_vehicle(s.vehicle, s.set, s.data_dir);
  } catch (const InputError& e) {
    throw InputError(r.where("study.vehicle") + ": study.vehicle = '" + s.vehicle + "' with study.set: " + e.what());
  }
  const std::size_t gears = base.driveline.gear_count();
  HHV_THROW_UNLESS(s.rule.schedule_gears == 0 || s.rule.schedule_gears == gears,
                   r.where("rule.schedule") + ": rule.schedule = '" + s.rule.schedule + "' schedules " +
                       std::to_string(s.rule.schedule_gears) + " gears, the vehicle has " + std::to_string(gears));

  for (auto& [t, where] : cases) {
    config::TomlReader cr(std::move(t), source);
    StudyCase c;
    cr.text("cycle", c.cycle);
    cr.number("mass_kg", c.mass_kg, 1.0, config::positive());
    cr.number("weight", c.weight, 1.0, config::positive());
    cr.finish();
    HHV_THROW_UNLESS(!c.cycle.empty(), where + ": [[case]] needs cycle = \"NAME\"");
    try {
      (void)load_drive_cycle(c.cycle, s.data_dir);
    } catch (const InputError& e) {
      throw InputError(cr.where("cycle") + ": case.cycle = '" + c.cycle + "': " + e.what());
    }
    check_vehicle_key(base, "vehicle.mass_kg", c.mass_kg, cr.where("mass_kg"));
    char label[256];
    std::snprintf(label, sizeof label, "%s_%gkg", std::filesystem::path(c.cycle).stem().string().c_str(), c.mass_kg);
    c.label = label;
    for (const auto& o : s.cases)
      HHV_THROW_UNLESS(o.label != c.label, where + ": case " + c.label + " is listed twice");
    s.cases.push_back(std::move(c));
  }
  HHV_THROW_UNLESS(!s.cases.empty(), source + ": a study needs at least one [[case]] (cycle, mass_kg)");

  for (auto& [t, where] : axes) {
    config::TomlReader ar(std::move(t), source);
    StudyAxis a;
    ar.text("key", a.key);
    HHV_THROW_UNLESS(!a.key.empty(), where + ": [[axis]] needs key = \"section.key\"");
    if (ar.has("values")) {
      HHV_THROW_UNLESS(!ar.has("from") && !ar.has("to") && !ar.has("points"),
                       where + ": axis " + a.key + ": give values = [...] or from/to/points, not both");
      ar.numbers("values", a.values, 1.0, config::any_finite());
    } else {
      double from = NAN, to = NAN;
      int points = 0;
      HHV_THROW_UNLESS(ar.has("from") && ar.has("to") && ar.has("points"),
                       where + ": axis " + a.key + " needs values = [...] or from, to and points");
      ar.number("from", from, 1.0, config::any_finite());
      ar.number("to", to, 1.0, config::any_finite());
      ar.integer("points", points, 1, static_cast<int>(kMaxGridPoints));
      for (int i = 0; i < points; ++i) a.values.push_back(points == 1 ? from : from + (to - from) * i / (points - 1));
    }
    ar.finish();
    HHV_THROW_UNLESS(a.key != "vehicle.mass_kg",
                     ar.where("key") + ": axis key vehicle.mass_kg: sweep mass with [[case]] mass_kg");
    for (const auto& o : s.axes)
      HHV_THROW_UNLESS(o.key != a.key, ar.where("key") + ": axis " + a.key + " is listed twice");
    for (double v : a.values) check_vehicle_key(base, a.key, v, ar.where("key"));
    s.axes.push_back(std::move(a));
  }

  for (auto& [t, where] : vars) {
    config::TomlReader vr(std::move(t), source);
    StudyVariable v;
    vr.text("key", v.key);
    HHV_THROW_UNLESS(!v.key.empty() && vr.has("lower") && vr.has("upper"),
                     where + ": [[variable]] needs key, lower and upper");
    vr.number("lower", v.lower, 1.0, config::any_finite());
    vr.number("upper", v.upper, 1.0, config::any_finite());
    v.start = 0.5 * (v.lower + v.upper);
    vr.number("start", v.start, 1.0, config::any_finite());
    vr.finish();
    HHV_THROW_UNLESS(v.lower < v.upper, vr.where("upper") + ": variable " + v.key + ": upper = " +
                                            format_number(v.upper) + " must be > lower = " + format_number(v.lower));
    HHV_THROW_UNLESS(v.start >= v.lower && v.start <= v.upper,
                     vr.where("start") + ": variable " + v.key + ": start = " + format_number(v.start) +
                         " must be in [" + format_number(v.lower) + ", " + format_number(v.upper) + "]");
    for (const auto& o : s.variables)
      HHV_THROW_UNLESS(o.key != v.key, vr.where("key") + ": variable " + v.key + " is listed twice");
    for (double x : {v.lower, v.upper, v.start}) check_vehicle_key(base, v.key, x, vr.where("key"));
    s.variables.push_back(std::move(v));
  }

  if (kind == "sweep") {
    HHV_THROW_UNLESS(!s.axes.empty(), source + ": a sweep needs at least one [[axis]] (key, values or from/to/points)");
    HHV_THROW_UNLESS(s.variables.empty(), source + ": [[variable]] belongs to optimization studies, not sweeps");
  } else if (kind == "optimize") {
    HHV_THROW_UNLESS(!s.variables.empty(),
                     source + ": an optimization needs at least one [[variable]] (key, lower, upper)");
    HHV_THROW_UNLESS(s.axes.empty(), source + ": [[axis]] belongs to sweep studies, not optimizations");
    if (s.optimize.method == "pareto") {
      HHV_THROW_UNLESS(!s.optimize.front_gas_volume_max_L.empty(),
                       source + ": optimize.method = 'pareto' needs optimize.front_gas_volume_max_L = [...]");
    }
  }
  return s;
}

}  // namespace hhv::design
