#include "design/evaluate.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/accumulator.hpp"
#include "core/error.hpp"
#include "core/hpm.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"
#include "dp/problems/vehicle_problem.hpp"
#include "dp/solver.hpp"

namespace hhv::design {
namespace {

constexpr double kSteelDensity = 7850.0;     // kg/m³
constexpr double kShellAllowableStress = 300e6;  // Pa, our choice (see evaluate.hpp)

std::string number_text(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

CaseMetrics solve_case(const Study& st, const VehicleConfig& v, const DriveCycle& cycle, int threads) {
  CaseMetrics m;
  const auto t0 = std::chrono::steady_clock::now();
  dp::VehicleProblemOptions po;
  po.pressure_points = st.dp.grid_pressure;
  po.displacement_points = st.dp.grid_displacement;
  po.cap_demand = st.dp.cap_demand;
  po.validate();
  dp::VehicleProblem problem(v, cycle, po);
  if (problem.capability_check()) {
    m.setup_seconds = seconds_since(t0);
    return m;  // infeasible: the powertrain cannot follow the cycle
  }
  const double p0 = st.dp.p0_MPa ? units::MPa_to_Pa(*st.dp.p0_MPa) : v.hpa.pressure_initial;
  const auto& ax = problem.state_grid().axis(0);
  if (problem.has_hydraulics() && !(p0 >= ax.lo() && p0 <= ax.hi())) {
    m.setup_seconds = seconds_since(t0);
    return m;  // the start pressure lies outside [P0, P_max] of this design
  }
  dp::DpOptions opt;
  opt.threads = threads;
  if (problem.has_hydraulics()) {
    opt.boundary = dp::BoundaryMethod::kLine;
    opt.final_state.window_lo = {p0};
    // The engine needs a grid node inside the final window (else every final state is
    // infeasible): on coarse grids the window is widened to one node spacing.
    const double spacing = (ax.hi() - ax.lo()) / static_cast<double>(ax.size() - 1);
    const double tol = std::max(units::MPa_to_Pa(st.dp.final_tolerance_MPa), 1.001 * spacing);
    opt.final_state.window_hi = {std::min(p0 + tol, ax.hi())};
  }
  dp::DpSolver<dp::VehicleProblem> solver(problem, opt);
  m.setup_seconds = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  const std::vector<double> x0{problem.has_hydraulics() ? p0 : ax.lo()};
  const dp::DpResult& r = solver.solve(x0);
  m.solve_seconds = seconds_since(t1);
  if (!r.ok()) return m;
  const dp::DpTrajectory& tr = r.trajectory;
  const auto& names = tr.signal_names;
  const std::size_t ns = names.size();
  auto col = [&](const char* name) {
    for (std::size_t i = 0; i < ns; ++i)
      if (names[i] == name) return i;
    throw std::logic_error(std::string("design: DP signal missing: ") + name);
  };
  const std::size_t i_th = col("hpm_torque_Nm"), i_wh = col("hpm_speed_rpm"), i_brake = col("brake_torque_Nm"),
                    i_speed = col("speed_kmh");
  double fuel_kg = 0, e_hpm_in = 0, e_brake = 0;
  const auto& steps = problem.steps();
  for (std::size_t k = 0; k < tr.steps; ++k) {
    const double* s = tr.signals.data() + k * ns;
    const double dt = steps[k].dt_s;
    fuel_kg += tr.stage_cost[k];
    const double ph = s[i_th] * units::rpm_to_rad_per_s(s[i_wh]);
    if (ph < 0) e_hpm_in -= ph * dt;
    e_brake += s[i_brake] * units::kmh_to_mps(s[i_speed]) / v.vehicle.wheel_radius * dt;
  }
  m.feasible = true;
  m.fuel_g = fuel_kg * 1e3;
  m.fuel_L_per_100km = units::fuel_L_per_100km(fuel_kg, cycle.statistics().distance_m);
  m.p_final_MPa = problem.has_hydraulics() ? tr.x(tr.steps) / 1e6 : NAN;
  // Share of the braking energy the HPM takes (its shaft input vs the mechanical brakes).
  m.recovery_rate = e_hpm_in + e_brake > 0 ? e_hpm_in / (e_hpm_in + e_brake) : 0.0;
  return m;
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

Evaluator::Evaluator(const Study& study) : study_(study), keys_(study.design_keys()) {
  for (const auto& c : study_.cases) {
    DriveCycle cyc = load_drive_cycle(c.cycle, study_.data_dir);
    const auto& t = cyc.time_s();
    bool uniform = true;
    for (std::size_t k = 1; k < t.size() && uniform; ++k) uniform = std::abs(t[k] - t[k - 1] - 1.0) < 1e-9;
    cycles_.push_back(uniform ? cyc : cyc.resampled(1.0));
  }
}

VehicleConfig Evaluator::vehicle(std::span<const double> x, double mass_kg) const {
  std::vector<std::string> ov = study_.set;
  for (std::size_t i = 0; i < keys_.size(); ++i) ov.push_back(keys_[i] + "=" + number_text(x[i]));
  ov.push_back("vehicle.mass_kg=" + number_text(mass_kg));
  return load_vehicle(study_.vehicle, ov, study_.data_dir);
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
    const double w_d = v.driveline.final_drive_ratio * units::kmh_to_mps(cons.braking_speed_kmh) / v.vehicle.wheel_radius;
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
  double wsum = 0, obj = 0, fuel = 0;
  p.feasible = true;
  for (std::size_t c = 0; c < study_.cases.size(); ++c) {
    const auto& sc = study_.cases[c];
    p.cases.push_back(solve_case(study_, vehicle(x, sc.mass_kg), cycles_[c], threads));
    const CaseMetrics& m = p.cases.back();
    p.feasible = p.feasible && m.feasible;
    wsum += sc.weight;
    obj += sc.weight * m.fuel_L_per_100km;
    fuel += sc.weight * m.fuel_g;
  }
  p.objective = p.feasible ? obj / wsum : NAN;
  p.fuel_g = p.feasible ? fuel / wsum : NAN;
  return p;
}

std::vector<std::string> Evaluator::columns() const {
  std::vector<std::string> c = keys_;
  for (const char* n : {"objective_L_per_100km", "fuel_g", "feasible", "gas_volume_L", "usable_oil_L", "capacity_kJ",
                        "shell_volume_L", "accumulator_mass_kg", "brake_torque_available_Nm",
                        "brake_torque_required_Nm", "brake_margin", "meets_braking", "meets_constraints"})
    c.emplace_back(n);
  for (const auto& sc : study_.cases)
    for (const char* n : {"feasible", "fuel_g", "fuel_L_per_100km", "p_final_MPa", "recovery_rate"})
      c.push_back(sc.label + "." + n);
  return c;
}

std::vector<std::string> Evaluator::column_units() const {
  std::vector<std::string> u;
  for (const auto& k : keys_) {
    const auto us = k.rfind('_');
    u.push_back(us == std::string::npos ? "1" : k.substr(us + 1));  // hpa.gas_volume_L → L
  }
  for (const char* n : {"L/100km", "g", "1", "L", "L", "kJ", "L", "kg", "N*m", "N*m", "1", "1", "1"}) u.emplace_back(n);
  for (std::size_t i = 0; i < study_.cases.size(); ++i)
    for (const char* n : {"1", "g", "L/100km", "MPa", "1"}) u.emplace_back(n);
  return u;
}

std::vector<double> Evaluator::row(const PointMetrics& p) const {
  std::vector<double> r = p.x;
  const DesignMetrics& d = p.design;
  const bool braking_ok = !(study_.constraints.braking_intensity > 0) || d.brake_margin >= 0;
  for (double v : {p.objective, p.fuel_g, p.feasible ? 1.0 : 0.0, d.gas_volume_L, d.usable_oil_L, d.capacity_kJ,
                   d.shell_volume_L, d.mass_proxy_kg, d.brake_torque_available_Nm, d.brake_torque_required_Nm,
                   d.brake_margin, braking_ok ? 1.0 : 0.0, d.meets_constraints() ? 1.0 : 0.0})
    r.push_back(v);
  for (const auto& m : p.cases)
    for (double v : {m.feasible ? 1.0 : 0.0, m.fuel_g, m.fuel_L_per_100km, m.p_final_MPa, m.recovery_rate}) r.push_back(v);
  return r;
}

std::vector<std::string> Evaluator::timing_columns() const {
  std::vector<std::string> c;
  for (const auto& sc : study_.cases) {
    c.push_back(sc.label + ".setup_s");
    c.push_back(sc.label + ".solve_s");
  }
  return c;
}

std::vector<double> Evaluator::timing_row(const PointMetrics& p) const {
  std::vector<double> r;
  for (const auto& m : p.cases) {
    r.push_back(m.setup_seconds);
    r.push_back(m.solve_seconds);
  }
  return r;
}

}  // namespace hhv::design
