#include "design/evaluate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "controllers/ems_case.hpp"
#include "core/accumulator.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/hpm.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"
#include "dp/problems/vehicle_problem.hpp"

namespace hhv::design {
namespace {

constexpr double kSteelDensity = 7850.0;         // kg/m³
constexpr double kShellAllowableStress = 300e6;  // Pa, our choice (see evaluate.hpp)

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The per-strategy columns of a case, their units and values.
constexpr const char* kStrategyColumns[] = {"feasible",         "fuel_g",      "fuel_corrected_g",
                                            "fuel_L_per_100km", "p_final_MPa", "recovery_rate"};
constexpr const char* kStrategyUnits[] = {"1", "g", "g", "L/100km", "MPa", "1"};

std::vector<double> strategy_values(const StrategyMetrics& m) {
  return {m.feasible ? 1.0 : 0.0, m.fuel_g, m.fuel_corrected_g, m.fuel_L_per_100km, m.p_final_MPa, m.recovery_rate};
}

StrategyMetrics metrics_of(const ctl::EvaluatedRun& r, const plant::VehiclePlant& plant, double distance_m) {
  const ctl::RunMetrics& m = r.metrics;
  StrategyMetrics s;
  s.feasible = true;
  s.fuel_g = m.fuel * 1e3;
  s.fuel_corrected_g = m.fuel_corrected * 1e3;
  s.fuel_L_per_100km = units::fuel_L_per_100km(m.fuel_corrected, distance_m);
  s.p_final_MPa = plant.has_hydraulics() ? m.p_final / 1e6 : NAN;
  s.recovery_rate = m.recovery_rate;
  s.seconds = r.solve_seconds;
  return s;
}

ctl::EmsOptions ems_options(const Study& st, int threads) {
  ctl::EmsOptions o;
  o.problem.pressure_points = st.dp.grid_pressure;
  o.problem.displacement_points = st.dp.grid_displacement;
  o.problem.final_tolerance = units::MPa_to_Pa(st.dp.final_tolerance_MPa);
  o.threads = threads;
  o.plant.cap_demand = st.dp.cap_demand;
  if (st.dp.p0_MPa) o.p0 = units::MPa_to_Pa(*st.dp.p0_MPa);
  o.rule.schedule = st.rule.schedule;
  o.rule.hysteresis_kmh = st.rule.hysteresis_kmh;
  o.rule.parameters.pressure_reserve = units::MPa_to_Pa(st.rule.pressure_reserve_MPa);
  return o;
}

}  // namespace

const std::vector<std::string>& constraint_names() {
  static const std::vector<std::string> n{"braking", "gas_volume", "accumulator_mass"};
  return n;
}

bool DesignMetrics::meets_constraints(double tol) const {
  for (double g : constraints)
    if (!(g <= tol)) return false;
  return true;
}

Evaluator::Evaluator(const Study& study)
    : study_(study),
      keys_(study.design_keys()),
      base_(load_vehicle(study.vehicle, study.set, study.data_dir)),
      tables_(study.cases.size()) {
  for (const auto& k : keys_) {
    try {
      require_numeric_key(base_, k);
    } catch (const InputError& e) {
      throw InputError(study_.source + ": design key " + k + ": " + e.what());
    }
  }
  // Tables are shared only when every design key is an accumulator's (what their key leaves out);
  // otherwise each point would build one that no other point uses.
  share_tables_ = std::all_of(keys_.begin(), keys_.end(),
                              [](const std::string& k) { return k.starts_with("hpa.") || k.starts_with("lpa."); });
  for (const auto& c : study_.cases) {
    DriveCycle cyc = load_drive_cycle(c.cycle, study_.data_dir);
    const auto& t = cyc.time_s();
    bool uniform = true;
    for (std::size_t k = 1; k < t.size() && uniform; ++k) uniform = std::abs(t[k] - t[k - 1] - 1.0) < 1e-9;
    cycles_.push_back(uniform ? cyc : cyc.resampled(1.0));
  }
}

std::shared_ptr<const plant::VehiclePlant::StepTable> Evaluator::shared_table(std::size_t c) const {
  const std::lock_guard<std::mutex> lock(tables_mutex_);
  return tables_[c];
}

void Evaluator::keep_table(std::size_t c, std::shared_ptr<const StepTable> table) const {
  const std::lock_guard<std::mutex> lock(tables_mutex_);
  if (!tables_[c]) tables_[c] = std::move(table);  // else another thread built the same one meanwhile
}

CaseMetrics Evaluator::solve_case(std::size_t c, const VehicleConfig& v, int threads) const {
  CaseMetrics m;
  const DriveCycle& cycle = cycles_[c];
  const ctl::EmsOptions o = ems_options(study_, threads);
  const double p0 = o.p0.value_or(v.hpa.pressure_initial);
  if (v.has_hydraulics() && !(p0 >= v.hpa.pressure_min && p0 <= v.hpa.pressure_max))
    return m;  // the start pressure lies outside [P0, P_max] of this design: infeasible
  const auto t0 = std::chrono::steady_clock::now();
  auto table = share_tables_ ? shared_table(c) : nullptr;
  const bool fresh = table == nullptr;
  ctl::EmsCase ec(v, cycle, o, std::move(table));
  if (share_tables_ && fresh) {
    keep_table(c, ec.plant.step_table());
    ++tables_built_;
  }
  m.setup_seconds = seconds_since(t0);
  // A cycle beyond the powertrain's capability, or one the HPA of this design cannot support, makes
  // the run infeasible: so is the design.
  const double distance = cycle.statistics().distance_m;
  std::optional<ctl::EvaluatedRun> dp_run;
  if (runs_dp() || (runs_rule() && ctl::schedule_needs_dp(o))) {
    dp_run = ctl::solve_dp(ec, o);
    if (runs_dp() && dp_run->ok()) m.dp = metrics_of(*dp_run, ec.plant, distance);
    m.dp.seconds = dp_run->solve_seconds;  // also when the DP only gives the rule its schedule
  }
  if (runs_rule() && (!ctl::schedule_needs_dp(o) || dp_run->ok())) {
    const ctl::ShiftSchedule schedule = ctl::make_schedule(ec, o, dp_run ? &*dp_run : nullptr);
    const ctl::EvaluatedRun rule = ctl::simulate_rule(ec, o, schedule);
    if (rule.ok()) m.rule = metrics_of(rule, ec.plant, distance);
  }
  return m;
}

VehicleConfig Evaluator::vehicle(std::span<const double> x, double mass_kg) const {
  VehicleConfig v = base_;
  try {
    for (std::size_t i = 0; i < keys_.size(); ++i) set_numeric(v, keys_[i], x[i]);
    set_numeric(v, "vehicle.mass_kg", mass_kg);
    check_vehicle(v);
  } catch (const InputError& e) {
    std::string point;
    for (std::size_t i = 0; i < keys_.size(); ++i) point += (i ? ", " : "") + keys_[i] + " = " + format_number(x[i]);
    throw InputError(study_.source + ": design point " + point + " (vehicle.mass_kg = " + format_number(mass_kg) +
                     "): " + e.what());
  }
  return v;
}

DesignMetrics Evaluator::design_metrics(std::span<const double> x) const {
  const auto& cons = study_.constraints;
  DesignMetrics d;
  // The braking requirement is for the heaviest case (the largest z·M·g).
  double mass = 0;
  for (const auto& c : study_.cases) mass = std::max(mass, c.mass_kg);
  const VehicleConfig v = vehicle(x, mass);
  const Accumulator hpa(v.hpa);
  d.gas_volume_L = v.hpa.gas_volume / units::kLitre;
  d.pressure_min_MPa = v.hpa.pressure_min / 1e6;
  d.pressure_max_MPa = v.hpa.pressure_max / 1e6;
  d.usable_oil_L = hpa.usable_oil_volume() / units::kLitre;
  d.capacity_kJ = hpa.capacity() / 1e3;
  d.shell_volume_L = d.gas_volume_L;
  d.mass_proxy_kg = 2.0 * kSteelDensity * v.hpa.pressure_max * v.hpa.gas_volume / kShellAllowableStress;
  d.brake_torque_required_Nm = cons.braking_intensity * mass * units::kGravity * v.vehicle.wheel_radius;
  if (v.has_hydraulics()) {
    const Hpm hpm(v.hpm);
    const LowPressureAccumulator lpa(v.lpa);
    const double dp = pressure_difference(hpa, lpa, v.hpa.pressure_min);
    const double w_d =
        v.driveline.final_drive_ratio * units::kmh_to_mps(cons.braking_speed_kmh) / v.vehicle.wheel_radius;
    const double w_h = hpm.speed_from_driveshaft(w_d);
    const double t_shaft = hpm.clutch_engaged(w_h) ? hpm.evaluate(-1.0, dp, w_h).torque_shaft : 0.0;
    d.brake_torque_available_Nm =
        std::abs(machine_to_wheel_torque(t_shaft, v.hpm.gear_ratio * v.driveline.final_drive_ratio,
                                         v.hpm.gear_efficiency * v.driveline.final_drive_efficiency));
  }
  d.brake_margin = d.brake_torque_required_Nm > 0 ? d.brake_torque_available_Nm / d.brake_torque_required_Nm - 1.0
                                                  : std::numeric_limits<double>::infinity();
  d.constraints = {
      cons.braking_intensity > 0 ? -d.brake_margin : 0.0,
      std::isfinite(cons.gas_volume_max_L) ? d.gas_volume_L / cons.gas_volume_max_L - 1.0 : 0.0,
      std::isfinite(cons.accumulator_mass_max_kg) ? d.mass_proxy_kg / cons.accumulator_mass_max_kg - 1.0 : 0.0,
  };
  return d;
}

PointMetrics Evaluator::evaluate(std::span<const double> x, int threads) const {
  PointMetrics p;
  p.x.assign(x.begin(), x.end());
  p.design = design_metrics(x);
  double wsum = 0, obj = 0, fuel = 0, robj = 0, rfuel = 0;
  bool rule_ok = true;
  p.feasible = true;
  for (std::size_t c = 0; c < study_.cases.size(); ++c) {
    const auto& sc = study_.cases[c];
    p.cases.push_back(solve_case(c, vehicle(x, sc.mass_kg), threads));
    const CaseMetrics& m = p.cases.back();
    const StrategyMetrics& s = runs_dp() ? m.dp : m.rule;
    p.feasible = p.feasible && s.feasible;
    rule_ok = rule_ok && m.rule.feasible;
    wsum += sc.weight;
    obj += sc.weight * s.fuel_L_per_100km;
    fuel += sc.weight * s.fuel_corrected_g;
    robj += sc.weight * m.rule.fuel_L_per_100km;
    rfuel += sc.weight * m.rule.fuel_corrected_g;
  }
  p.objective = p.feasible ? obj / wsum : NAN;
  p.fuel_g = p.feasible ? fuel / wsum : NAN;
  if (study_.objective == ObjectiveKind::Both && rule_ok) {
    p.rule_objective = robj / wsum;
    p.rule_fuel_g = rfuel / wsum;
  }
  return p;
}

std::vector<std::string> Evaluator::columns() const {
  std::vector<std::string> c = keys_;
  c.emplace_back("objective_L_per_100km");
  c.emplace_back("fuel_g");
  c.emplace_back("feasible");
  if (study_.objective == ObjectiveKind::Both) {
    c.emplace_back("rule_objective_L_per_100km");
    c.emplace_back("rule_fuel_g");
  }
  for (const char* n :
       {"gas_volume_L", "usable_oil_L", "capacity_kJ", "shell_volume_L", "accumulator_mass_kg",
        "brake_torque_available_Nm", "brake_torque_required_Nm", "brake_margin", "meets_braking", "meets_constraints"})
    c.emplace_back(n);
  for (const auto& sc : study_.cases) {
    if (runs_dp())
      for (const char* n : kStrategyColumns) c.push_back(sc.label + "." + n);
    if (runs_rule())
      for (const char* n : kStrategyColumns) c.push_back(sc.label + ".rule_" + n);
  }
  return c;
}

std::vector<std::string> Evaluator::column_units() const {
  std::vector<std::string> u;
  for (const auto& k : keys_) {
    const auto us = k.rfind('_');
    u.push_back(us == std::string::npos ? "1" : k.substr(us + 1));  // hpa.gas_volume_L → L
  }
  for (const char* n : {"L/100km", "g", "1"}) u.emplace_back(n);
  if (study_.objective == ObjectiveKind::Both)
    for (const char* n : {"L/100km", "g"}) u.emplace_back(n);
  for (const char* n : {"L", "L", "kJ", "L", "kg", "N*m", "N*m", "1", "1", "1"}) u.emplace_back(n);
  for (std::size_t i = 0; i < study_.cases.size(); ++i)
    for (int s = 0; s < int(runs_dp()) + int(runs_rule()); ++s)
      for (const char* n : kStrategyUnits) u.emplace_back(n);
  return u;
}

std::vector<double> Evaluator::row(const PointMetrics& p) const {
  std::vector<double> r = p.x;
  const DesignMetrics& d = p.design;
  const bool braking_ok = !(study_.constraints.braking_intensity > 0) || d.brake_margin >= 0;
  for (double v : {p.objective, p.fuel_g, p.feasible ? 1.0 : 0.0}) r.push_back(v);
  if (study_.objective == ObjectiveKind::Both) {
    r.push_back(p.rule_objective);
    r.push_back(p.rule_fuel_g);
  }
  for (double v :
       {d.gas_volume_L, d.usable_oil_L, d.capacity_kJ, d.shell_volume_L, d.mass_proxy_kg, d.brake_torque_available_Nm,
        d.brake_torque_required_Nm, d.brake_margin, braking_ok ? 1.0 : 0.0, d.meets_constraints() ? 1.0 : 0.0})
    r.push_back(v);
  for (const auto& m : p.cases) {
    if (runs_dp())
      for (double v : strategy_values(m.dp)) r.push_back(v);
    if (runs_rule())
      for (double v : strategy_values(m.rule)) r.push_back(v);
  }
  return r;
}

std::vector<std::string> Evaluator::timing_columns() const {
  std::vector<std::string> c;
  for (const auto& sc : study_.cases)
    for (const char* n : {".setup_s", ".dp_s", ".rule_s"}) c.push_back(sc.label + n);
  return c;
}

std::vector<double> Evaluator::timing_row(const PointMetrics& p) const {
  std::vector<double> r;
  for (const auto& m : p.cases) {
    r.push_back(m.setup_seconds);
    r.push_back(m.dp.seconds);
    r.push_back(m.rule.seconds);
  }
  return r;
}

}  // namespace hhv::design
