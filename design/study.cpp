#include "design/study.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>

#include "controllers/shift_schedule.hpp"
#include "core/limits.hpp"
#include "core/config.hpp"
#include "core/drive_cycle.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/vehicle_config.hpp"
#include "core/version.hpp"
#include "design/nlopt_minimize.hpp"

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

// Checks that the base vehicle with `key` set to each of `values` (in the key's unit) is a valid
// vehicle, on one copy of it: an axis may have 10^5 points.
void check_vehicle_key(const VehicleConfig& base, const std::string& key, const std::vector<double>& values,
                       const std::string& where) {
  VehicleConfig v = base;
  for (const double value : values) {
    try {
      set_numeric(v, key, value);
      check_vehicle(v);
    } catch (const InputError& e) {
      throw InputError(where + ": " + key + " = " + format_number(value) + " does not make a valid vehicle: " +
                       e.what());
    }
  }
}

// The samples of a cycle as text (exact: hex floats), for its content hash.
std::string cycle_content(const DriveCycle& cycle) {
  std::string text;
  char b[64];
  for (std::size_t i = 0; i < cycle.time_s().size(); ++i) {
    std::snprintf(b, sizeof b, "%a %a\n", cycle.time_s()[i], cycle.speed_mps()[i]);
    text += b;
  }
  return text;
}

std::string file_content(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every key of a study file, listed once: parse_study reads them and to_toml writes them (and so
// the fingerprint hashes them) by the same lines. Not listed: what parse_study derives or resolves
// (a case's label, an axis's from/to/points as its values, a CSV schedule's gears and hash, the
// content of the inputs) and where the study came from (source, text).
template <class V>
void bind(V& v, DpSettings& d) {
  int grid_pressure = static_cast<int>(d.grid_pressure), grid_displacement = static_cast<int>(d.grid_displacement);
  v.integer("dp.grid_pressure", grid_pressure, 2, static_cast<int>(kMaxGridPoints));
  v.integer("dp.grid_displacement", grid_displacement, 2, static_cast<int>(kMaxGridPoints));
  d.grid_pressure = static_cast<std::size_t>(grid_pressure);
  d.grid_displacement = static_cast<std::size_t>(grid_displacement);
  v.number("dp.final_tolerance_MPa", d.final_tolerance_MPa, 1.0, config::positive());
  v.optional_number("dp.p0_MPa", d.p0_MPa, 1.0, config::positive());
  v.flag("dp.cap_demand", d.cap_demand);
}

template <class V>
void bind(V& v, RuleSettings& r) {
  v.text("rule.schedule", r.schedule);
  v.number("rule.hysteresis_kmh", r.hysteresis_kmh, 1.0, config::non_negative());
  v.number("rule.pressure_reserve_MPa", r.pressure_reserve_MPa, 1.0, config::non_negative());
}

// An upper limit whose default, +inf, is none: a key present only when finite.
template <class V>
void limit(V& v, std::string_view key, double& value) {
  std::optional<double> given;
  if (std::isfinite(value)) given = value;
  v.optional_number(key, given, 1.0, config::positive());
  value = given.value_or(std::numeric_limits<double>::infinity());
}

template <class V>
void bind(V& v, DesignConstraints& c) {
  v.number("constraints.braking_intensity", c.braking_intensity, 1.0, Rule{0.0, 1.0, false, false});
  v.number("constraints.braking_speed_kmh", c.braking_speed_kmh, 1.0, config::positive());
  limit(v, "constraints.gas_volume_max_L", c.gas_volume_max_L);
  limit(v, "constraints.accumulator_mass_max_kg", c.accumulator_mass_max_kg);
}

template <class V>
void bind(V& v, OptimizeSettings& o) {
  v.text("optimize.method", o.method, {"nlopt", "ipopt", "pareto"});
  v.text("optimize.algorithm", o.algorithm, nlopt_algorithm_names());
  v.integer("optimize.max_evaluations", o.max_evaluations, 1, 100000);
  v.number("optimize.xtol_rel", o.xtol_rel, 1.0, config::positive());
  v.number("optimize.penalty", o.penalty, 1.0, config::positive());
  v.integer("optimize.surrogate_rounds", o.surrogate_rounds, 1, 100);
  v.number("optimize.trust_radius", o.trust_radius, 1.0, Rule{0.0, 1.0, true, false});
  v.numbers("optimize.front_gas_volume_max_L", o.front_gas_volume_max_L, 1.0, config::positive());
}

// The sections of the study's root table ([[case]], [[axis]] and [[variable]] are read one table each).
template <class V>
void bind(V& v, Study& s) {
  v.text("study.name", s.name);
  v.text("study.vehicle", s.vehicle);
  v.texts("study.set", s.set);
  v.text("study.data_dir", s.data_dir);
  std::string objective = to_string(s.objective);
  v.text("study.objective", objective, {"dp", "rule", "both"});
  s.objective = objective == "rule"   ? ObjectiveKind::Rule
                : objective == "both" ? ObjectiveKind::Both
                                      : ObjectiveKind::Dp;
  v.integer("study.threads", s.threads, 0, kMaxThreads);
  bind(v, s.dp);
  bind(v, s.rule);
  bind(v, s.constraints);
  bind(v, s.optimize);
}

template <class V>
void bind(V& v, StudyCase& c) {
  v.text("cycle", c.cycle);
  v.number("mass_kg", c.mass_kg, 1.0, config::positive());
  v.number("weight", c.weight, 1.0, config::positive());
}

template <class V>
void bind(V& v, StudyAxis& a) {
  v.text("key", a.key);
  v.numbers("values", a.values, 1.0, config::any_finite());
}

template <class V>
void bind(V& v, StudyVariable& x) {
  v.text("key", x.key);
  v.number("lower", x.lower, 1.0, config::any_finite());
  v.number("upper", x.upper, 1.0, config::any_finite());
  if (!v.has("start")) x.start = 0.5 * (x.lower + x.upper);  // (TomlWriter has every key: start stays)
  v.number("start", x.start, 1.0, config::any_finite());
}

// Each field is in a bind() above or in its note of what is left out: a new one stops the build here
// until it is listed (and so fingerprinted) or noted.
using config::field_count;
static_assert(field_count<Study>() == 16, "a Study field is neither bound nor noted as left out");
static_assert(field_count<DpSettings>() == 5, "a DpSettings field is not bound");
static_assert(field_count<RuleSettings>() == 5, "a RuleSettings field is neither bound nor noted as left out");
static_assert(field_count<DesignConstraints>() == 4, "a DesignConstraints field is not bound");
static_assert(field_count<OptimizeSettings>() == 8, "an OptimizeSettings field is not bound");
static_assert(field_count<StudyCase>() == 4, "a StudyCase field is neither bound nor noted as left out");
static_assert(field_count<StudyAxis>() == 2, "a StudyAxis field is not bound");
static_assert(field_count<StudyVariable>() == 4, "a StudyVariable field is not bound");

// One [[name]] table of to_toml.
template <class T>
std::string array_table(const char* name, T item) {
  config::TomlWriter w;
  bind(w, item);
  return std::string("\n[[").append(name).append("]]\n").append(w.str());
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
  // The whole resolved study but what cannot change a point's results: its name, the thread count,
  // and the rule's settings while only the DP runs.
  Study s = *this;
  s.name = Study{}.name;
  s.threads = Study{}.threads;
  if (objective == ObjectiveKind::Dp) s.rule = RuleSettings{};
  std::ostringstream f;
  // With it the content of what it reads outside itself, and the build (results of another hhv,
  // other physics perhaps, are never mixed into a sweep).
  f << "build=" << git_commit() << "\n";
  f << "inputs=" << inputs << "\n";
  f << "schedule_hash=" << s.rule.schedule_hash << "\n";
  f << "study=" << to_toml(s);
  return fnv1a_hex(f.str());
}

std::string to_toml(const Study& study) {
  config::TomlWriter w;
  Study s = study;
  bind(w, s);
  std::string out = w.str();
  for (const auto& c : s.cases) out += array_table("case", c);
  for (const auto& a : s.axes) out += array_table("axis", a);
  for (const auto& v : s.variables) out += array_table("variable", v);
  return out;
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
  config::TomlReader r(std::move(root), source);
  bind(r, s);
  HHV_THROW_UNLESS(s.dp.grid_displacement % 2 == 1,
                   r.where("dp.grid_displacement") +
                       ": dp.grid_displacement = " + std::to_string(s.dp.grid_displacement) +
                       " must be odd, so that the grid holds x = 0 (HPM valve closed)");
  if (s.rule.schedule != "dp" && s.rule.schedule != "economic" && s.rule.schedule != "dynamic") {
    HHV_THROW_UNLESS(std::filesystem::is_regular_file(s.rule.schedule),
                     r.where("rule.schedule") + ": rule.schedule = '" + s.rule.schedule +
                         "': not dp, economic, dynamic or an existing CSV file");
    try {  // read once here, so that a bad file stops the study before its first point
      s.rule.schedule_gears = ctl::ShiftSchedule::read_csv(s.rule.schedule).gears();
    } catch (const InputError& e) {
      throw InputError(r.where("rule.schedule") + ": rule.schedule = '" + s.rule.schedule + "': " + e.what());
    }
    s.rule.schedule_hash = fnv1a_hex(file_content(s.rule.schedule));
  }
  r.finish();

  // The base vehicle must load (fixed overrides included); every design key is checked against it.
  VehicleConfig base;
  try {
    base = load_vehicle(s.vehicle, s.set, s.data_dir);
  } catch (const InputError& e) {
    throw InputError(r.where("study.vehicle") + ": study.vehicle = '" + s.vehicle + "' with study.set: " + e.what());
  }
  s.inputs = "vehicle = " + fnv1a_hex(to_toml(base)) + "\n";
  if (base.engine.map_source == EngineMapSource::Csv)
    s.inputs += "engine.fuel_map_csv = " + fnv1a_hex(file_content(base.engine.fuel_map_csv)) +
                "\nengine.max_torque_csv = " + fnv1a_hex(file_content(base.engine.max_torque_csv)) + "\n";
  const std::size_t gears = base.driveline.gear_count();
  HHV_THROW_UNLESS(s.rule.schedule_gears == 0 || s.rule.schedule_gears == gears,
                   r.where("rule.schedule") + ": rule.schedule = '" + s.rule.schedule + "' schedules " +
                       std::to_string(s.rule.schedule_gears) + " gears, the vehicle has " + std::to_string(gears));

  for (auto& [t, where] : cases) {
    config::TomlReader cr(std::move(t), source);
    StudyCase c;
    bind(cr, c);
    cr.finish();
    HHV_THROW_UNLESS(!c.cycle.empty(), where + ": [[case]] needs cycle = \"NAME\"");
    try {
      s.inputs += "cycle " + c.cycle + " = " + fnv1a_hex(cycle_content(load_drive_cycle(c.cycle, s.data_dir))) + "\n";
    } catch (const InputError& e) {
      throw InputError(cr.where("cycle") + ": case.cycle = '" + c.cycle + "': " + e.what());
    }
    check_vehicle_key(base, "vehicle.mass_kg", {c.mass_kg}, cr.where("mass_kg"));
    char label[256];
    std::snprintf(label, sizeof label, "%s_%gkg", std::filesystem::path(c.cycle).stem().string().c_str(), c.mass_kg);
    c.label = label;
    for (const auto& o : s.cases)
      HHV_THROW_UNLESS(o.label != c.label, where + ": case " + c.label + " is listed twice");
    s.cases.push_back(std::move(c));
  }
  HHV_THROW_UNLESS(!s.cases.empty(), source + ": a study needs at least one [[case]] (cycle, mass_kg)");

  double points_product = 1;
  for (auto& [t, where] : axes) {
    config::TomlReader ar(std::move(t), source);
    StudyAxis a;
    bind(ar, a);
    HHV_THROW_UNLESS(!a.key.empty(), where + ": [[axis]] needs key = \"section.key\"");
    if (ar.has("values")) {
      HHV_THROW_UNLESS(!ar.has("from") && !ar.has("to") && !ar.has("points"),
                       where + ": axis " + a.key + ": give values = [...] or from/to/points, not both");
    } else {  // resolved into values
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
    // The product of the axes so far, as a double (a size_t product could wrap), before any point's check.
    points_product *= static_cast<double>(a.values.size());
    HHV_THROW_UNLESS(points_product <= static_cast<double>(kMaxSweepPoints),
                     where + ": the axes up to " + a.key + " make " + format_number(points_product, 4) +
                         " sweep points, more than the " + std::to_string(kMaxSweepPoints) + " a study may have");
    check_vehicle_key(base, a.key, a.values, ar.where("key"));
    s.axes.push_back(std::move(a));
  }

  for (auto& [t, where] : vars) {
    config::TomlReader vr(std::move(t), source);
    StudyVariable v;
    bind(vr, v);
    HHV_THROW_UNLESS(!v.key.empty() && vr.has("lower") && vr.has("upper"),
                     where + ": [[variable]] needs key, lower and upper");
    vr.finish();
    HHV_THROW_UNLESS(v.lower < v.upper, vr.where("upper") + ": variable " + v.key + ": upper = " +
                                            format_number(v.upper) + " must be > lower = " + format_number(v.lower));
    HHV_THROW_UNLESS(v.start >= v.lower && v.start <= v.upper,
                     vr.where("start") + ": variable " + v.key + ": start = " + format_number(v.start) +
                         " must be in [" + format_number(v.lower) + ", " + format_number(v.upper) + "]");
    for (const auto& o : s.variables)
      HHV_THROW_UNLESS(o.key != v.key, vr.where("key") + ": variable " + v.key + " is listed twice");
    check_vehicle_key(base, v.key, {v.lower, v.upper, v.start}, vr.where("key"));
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
