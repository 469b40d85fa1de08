#include "dp/problems/dpm_hev.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/csv.hpp"
#include "core/data_path.hpp"
#include "core/error.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace hhv::dp {
namespace {

// hev.m's constants.
constexpr double kWheelRadius_m = 0.3;
constexpr double kRollingForce_N = 144.0;    // constant road load
constexpr double kAeroCoeff_N_s2_m2 = 0.48;  // × v²
constexpr double kMass_kg = 1800.0;
constexpr std::array<double, 6> kGearRatio = {17.0, 9.6, 6.3, 4.6, 3.7, 3.5};
constexpr double kGearboxEfficiency = 0.95;
constexpr double kEngineInertia_kg_m2 = 0.14;
constexpr double kMotorInertia_kg_m2 = 0.03;
constexpr double kEngineMinSpeed_rad_s = 100.0;  // engine torque needs at least this speed
constexpr double kFuelHeatingValue_J_kg = 42.5e6;
constexpr double kBatteryCapacity_C = 6.0 * 3600.0;  // 6 Ah
constexpr double kChargeEfficiency = 0.9;            // coulombic, when charging
constexpr double kMaxDischargeCurrent_A = 100.0;
constexpr double kMaxChargeCurrent_A = 125.0;
constexpr double kStep_s = 1.0;

std::string fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

Table1 column_table(const CsvTable& csv, const std::string& x, const std::string& y, Extrapolate policy) {
  return Table1(csv.source() + ":" + y, {Axis(x, csv.numeric_column(x))}, csv.numeric_column(y), policy);
}

// The motor map is stored long (one row per (ω, |T|) point, ω-major); rebuild its grid and check
// that the rows are the full product in that order.
Table2 motor_map(const CsvTable& csv) {
  const std::vector<double> w = csv.numeric_column("speed_rad_s");
  const std::vector<double> t = csv.numeric_column("torque_abs_Nm");
  const std::vector<double> e = csv.numeric_column("efficiency");
  std::vector<double> ws, ts;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (ws.empty() || w[i] != ws.back()) ws.push_back(w[i]);
    if (ws.size() == 1) ts.push_back(t[i]);
  }
  HHV_THROW_UNLESS(!ws.empty() && ws.size() * ts.size() == w.size(),
                   csv.source() + ": the rows must be the full (speed_rad_s × torque_abs_Nm) grid, speed-major");
  for (std::size_t i = 0; i < w.size(); ++i) {
    HHV_THROW_UNLESS(w[i] == ws[i / ts.size()] && t[i] == ts[i % ts.size()],
                     csv.where(i) + ": expected speed_rad_s = " + fmt(ws[i / ts.size()]) +
                         ", torque_abs_Nm = " + fmt(ts[i % ts.size()]) + " (full grid, speed-major)");
    HHV_THROW_UNLESS(e[i] > 0.0 && e[i] <= 1.0, csv.where(i) + ": efficiency = " + fmt(e[i]) + " must be in (0, 1]");
  }
  return Table2(csv.source(), {Axis("speed_rad_s", ws), Axis("torque_abs_Nm", ts)}, e, Extrapolate::Clamp);
}

// One control row of the hot loop: I = e (V − √(V² − 4 R P)) / (2 R) = 2 e P / (V + √(V² − 4 R P))
// (no cancellation, no 1/R), SoC⁺ = SoC − I Ts / Q, infeasible where V² < 4 R P or |I| > imax.
// Branch-free over contiguous arrays. GCC does not vectorize std::sqrt without -fno-math-errno
// (errno), which this file cannot set for the whole build, so the SSE2 path is written out (two
// points per instruction; the same IEEE operations as the scalar tail, so results are identical).
void battery_row(std::size_t S, const double* x, const double* v, const double* v2, const double* r4, double p,
                 double num, double imax, double fuel, double* cost, double* next) {
  constexpr double dsoc = kStep_s / kBatteryCapacity_C;
  std::size_t s = 0;
#if defined(__SSE2__)
  const __m128d vp = _mm_set1_pd(p), vnum = _mm_set1_pd(num), vmax = _mm_set1_pd(imax), vmin = _mm_set1_pd(-imax);
  const __m128d vfuel = _mm_set1_pd(fuel), vinf = _mm_set1_pd(dp::kInf), zero = _mm_setzero_pd();
  const __m128d vdsoc = _mm_set1_pd(dsoc);
  for (; s + 2 <= S; s += 2) {
    const __m128d disc = _mm_sub_pd(_mm_loadu_pd(v2 + s), _mm_mul_pd(_mm_loadu_pd(r4 + s), vp));
    const __m128d root = _mm_sqrt_pd(_mm_max_pd(disc, zero));
    const __m128d current = _mm_div_pd(vnum, _mm_add_pd(_mm_loadu_pd(v + s), root));
    const __m128d ok =
        _mm_and_pd(_mm_cmpge_pd(disc, zero), _mm_and_pd(_mm_cmple_pd(current, vmax), _mm_cmpge_pd(current, vmin)));
    _mm_storeu_pd(cost + s, _mm_or_pd(_mm_and_pd(ok, vfuel), _mm_andnot_pd(ok, vinf)));
    _mm_storeu_pd(next + s, _mm_sub_pd(_mm_loadu_pd(x + s), _mm_mul_pd(current, vdsoc)));
  }
#endif
  for (; s < S; ++s) {
    const double disc = v2[s] - r4[s] * p;
    const double current = num / (v[s] + std::sqrt(disc > 0.0 ? disc : 0.0));
    const bool ok = disc >= 0.0 && current <= imax && current >= -imax;
    cost[s] = ok ? fuel : dp::kInf;
    next[s] = x[s] - current * dsoc;
  }
}

}  // namespace

std::filesystem::path find_dpm_hev_folder(const std::filesystem::path& data_dir) {
  DataLookup lookup;
  lookup.kind = "DPM HEV example table";
  lookup.subfolders = {"dpm_hev_example"};
  lookup.data_dir = data_dir;
  return find_data_file("jn1015_stages", lookup).parent_path();
}

DpmHevData load_dpm_hev_data(const std::filesystem::path& folder) {
  DpmHevData d;
  d.folder = folder;
  {
    const CsvTable csv = CsvTable::read(folder / "jn1015_stages.csv");
    d.speed_mps = csv.numeric_column("speed_mps");
    d.accel_mps2 = csv.numeric_column("accel_mps2");
    const std::vector<double> gear = csv.numeric_column("gear");
    HHV_THROW_UNLESS(csv.rows() >= 1, csv.source() + ": no stage");
    d.gear.resize(gear.size());
    for (std::size_t k = 0; k < gear.size(); ++k) {
      HHV_THROW_UNLESS(gear[k] == std::round(gear[k]) && gear[k] >= 0 && gear[k] <= 6,
                       csv.where(k) + ": gear = " + fmt(gear[k]) + " must be an integer in 0..6");
      HHV_THROW_UNLESS(d.speed_mps[k] >= 0, csv.where(k) + ": speed_mps = " + fmt(d.speed_mps[k]) + " must be >= 0");
      d.gear[k] = static_cast<int>(gear[k]);
    }
  }
  {
    const CsvTable csv = CsvTable::read(folder / "engine.csv");
    d.engine_drag_torque_Nm = column_table(csv, "speed_rad_s", "drag_torque_Nm", Extrapolate::Clamp);
    d.engine_efficiency = column_table(csv, "speed_rad_s", "efficiency", Extrapolate::Linear);
    d.engine_max_torque_Nm = column_table(csv, "speed_rad_s", "max_torque_Nm", Extrapolate::Linear);
    for (double e : d.engine_efficiency.values())
      HHV_THROW_UNLESS(e > 0.0 && e <= 1.0, csv.source() + ": efficiency = " + fmt(e) + " must be in (0, 1]");
  }
  d.motor_efficiency = motor_map(CsvTable::read(folder / "motor_efficiency.csv"));
  {
    const CsvTable csv = CsvTable::read(folder / "motor_torque_limit.csv");
    d.motor_max_torque_Nm = column_table(csv, "speed_rad_s", "max_abs_torque_Nm", Extrapolate::Linear);
  }
  {
    const CsvTable csv = CsvTable::read(folder / "battery.csv");
    d.battery_r_discharge_ohm = column_table(csv, "soc", "r_discharge_ohm", Extrapolate::Linear);
    d.battery_r_charge_ohm = column_table(csv, "soc", "r_charge_ohm", Extrapolate::Linear);
    d.battery_v_oc_V = column_table(csv, "soc", "v_oc_V", Extrapolate::Linear);
    for (std::size_t i = 0; i < csv.rows(); ++i) {
      HHV_THROW_UNLESS(d.battery_r_discharge_ohm.values()[i] > 0 && d.battery_r_charge_ohm.values()[i] > 0 &&
                           d.battery_v_oc_V.values()[i] > 0,
                       csv.where(i) + ": resistances and voltage must be > 0");
    }
  }
  return d;
}

void DpmHevSetup::validate() const {
  HHV_THROW_UNLESS(soc_points >= 2 && soc_points <= 100000,
                   "grid-soc = " + std::to_string(soc_points) + " must be in [2, 100000]");
  HHV_THROW_UNLESS(u_points >= 2 && u_points <= 100000,
                   "grid-u = " + std::to_string(u_points) + " must be in [2, 100000]");
  HHV_THROW_UNLESS(soc_min < soc_max, "soc_min must be < soc_max");
  HHV_THROW_UNLESS(soc_initial >= soc_min && soc_initial <= soc_max, "soc_initial must lie on the SoC grid");
  HHV_THROW_UNLESS(soc_final_min <= soc_final_max, "soc_final_min must be <= soc_final_max");
}

DpmHevProblem::DpmHevProblem(const DpmHevData& data, const DpmHevSetup& setup) : data_(data), setup_(setup) {
  setup_.validate();
  states_ = dp::StateGrid({Axis::uniform(setup_.soc_min, setup_.soc_max, setup_.soc_points)});
  std::vector<double> u(setup_.u_points);
  for (std::size_t j = 0; j < u.size(); ++j)
    u[j] = -1.0 + 2.0 * static_cast<double>(j) / static_cast<double>(u.size() - 1);
  u.back() = 1.0;  // exactly: u = 1 switches the engine drag off
  for (std::size_t j = 0; j < u.size(); ++j)
    if (std::abs(u[j]) < std::abs(u[zero_control_])) zero_control_ = j;
  controls_ = dp::ControlGrid({u}, {"torque_split"});
  const std::size_t n = states_.size();
  v_.resize(n);
  v2_.resize(n);
  r4_dis_.resize(n);
  r4_chg_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double soc = states_.axis(0)[i];
    v_[i] = data_.battery_v_oc_V(soc);
    v2_[i] = v_[i] * v_[i];
    r4_dis_[i] = 4.0 * data_.battery_r_discharge_ohm(soc);
    r4_chg_[i] = 4.0 * data_.battery_r_charge_ohm(soc);
  }
}

DpmHevProblem::Drive DpmHevProblem::drive(std::size_t k, double u) const {
  Drive r;
  const double v = data_.speed_mps[k], a = data_.accel_mps2[k];
  const int gear = data_.gear[k];
  const double wheel_torque = kWheelRadius_m * (kRollingForce_N + kAeroCoeff_N_s2_m2 * v * v + kMass_kg * a);
  if (gear == 0) return r;  // neutral: ω = 0
  const double ratio = kGearRatio[static_cast<std::size_t>(gear - 1)];
  const double w = ratio * v / kWheelRadius_m, dw = ratio * a / kWheelRadius_m;
  r.speed_rad_s = w;
  if (!(w > 0.0)) return r;  // standstill: nothing moves, nothing is spent
  const double tg =
      wheel_torque > 0 ? wheel_torque / (kGearboxEfficiency * ratio) : kGearboxEfficiency * wheel_torque / ratio;
  const double te0 = kEngineInertia_kg_m2 * dw + data_.engine_drag_torque_Nm(w);
  const double tm0 = kMotorInertia_kg_m2 * dw;
  const double ttot = (u != 1.0 ? te0 : 0.0) + tm0 + tg;
  r.engine_torque_Nm = ttot > 0 ? (1.0 - u) * ttot : 0.0;
  r.brake_torque_Nm = ttot <= 0 ? (1.0 - u) * ttot : 0.0;
  r.motor_torque_Nm = u * ttot;
  const double te = r.engine_torque_Nm, tm = r.motor_torque_Nm;
  if ((te > 0 && w < kEngineMinSpeed_rad_s) || (ttot < 0 && tm > 0)) r.feasible = false;
  if (te > data_.engine_max_torque_Nm(w)) r.feasible = false;
  r.fuel_rate_kg_s = te * w / (data_.engine_efficiency(w) * kFuelHeatingValue_J_kg);
  const Axis& mw = data_.motor_efficiency.axis(0);
  const Axis& mt = data_.motor_efficiency.axis(1);
  const double ta = std::abs(tm);
  double eta = 1.0;
  if (w < mw.lo() || w > mw.hi() || ta < mt.lo() || ta > mt.hi())
    r.feasible = false;  // off the map
  else
    eta = data_.motor_efficiency(w, ta);
  if (ta > data_.motor_max_torque_Nm(w)) r.feasible = false;
  r.motor_power_W = tm < 0 ? w * tm * eta : w * tm / eta;
  return r;
}

void DpmHevProblem::prepare_step(std::size_t k, StepCache& cache) const {
  const std::size_t nc = controls_.size();
  cache.fuel_kg.resize(nc);
  cache.power_W.resize(nc);
  cache.current_num.resize(nc);
  const double* u = controls_.combo_values(0);
  cache.standstill = false;
  for (std::size_t c = 0; c < nc; ++c) {
    const Drive d = drive(k, u[c]);
    if (c == 0) cache.standstill = !(d.speed_rad_s > 0.0);
    cache.fuel_kg[c] = d.feasible ? d.fuel_rate_kg_s * kStep_s : dp::kInf;
    cache.power_W[c] = d.motor_power_W;
    cache.current_num[c] = 2.0 * (d.motor_power_W > 0 ? 1.0 : kChargeEfficiency) * d.motor_power_W;
  }
  if (cache.standstill)  // all controls are equal: keep one
    for (std::size_t c = 0; c < nc; ++c)
      if (c != zero_control_) cache.fuel_kg[c] = dp::kInf;
}

void DpmHevProblem::evaluate(std::size_t, const StepCache& cache, const dp::SlabView& slab) const {
  const std::size_t S = slab.num_states;
  const double* x = slab.x[0];
  const double *v, *v2, *r4d, *r4c;
  if (slab.on_grid) {
    v = v_.data() + slab.first_node;
    v2 = v2_.data() + slab.first_node;
    r4d = r4_dis_.data() + slab.first_node;
    r4c = r4_chg_.data() + slab.first_node;
  } else {  // off-grid points (forward pass, boundary lines): tabulate them in the scratch
    double* s = slab.scratch.data();
    for (std::size_t i = 0; i < S; ++i) {
      s[i] = data_.battery_v_oc_V(x[i]);
      s[S + i] = s[i] * s[i];
      s[2 * S + i] = 4.0 * data_.battery_r_discharge_ohm(x[i]);
      s[3 * S + i] = 4.0 * data_.battery_r_charge_ohm(x[i]);
    }
    v = s;
    v2 = s + S;
    r4d = s + 2 * S;
    r4c = s + 3 * S;
  }
  for (std::size_t c = 0; c < slab.num_controls; ++c) {
    double* cost = slab.cost_row(c);
    double* next = slab.next_row(0, c);
    const double fuel = cache.fuel_kg[c];
    if (!(fuel < dp::kInf)) {
      std::fill(cost, cost + S, dp::kInf);  // next may stay unwritten where the cost is +inf
      continue;
    }
    const double p = cache.power_W[c];
    if (p == 0.0) {
      std::fill(cost, cost + S, fuel);
      std::copy(x, x + S, next);
      continue;
    }
    const double* r4 = p > 0 ? r4d : r4c;
    const double num = cache.current_num[c];
    const double imax = p > 0 ? kMaxDischargeCurrent_A : kMaxChargeCurrent_A;
    battery_row(S, x, v, v2, r4, p, num, imax, fuel, cost, next);
  }
}

std::vector<std::string> DpmHevProblem::signal_names() const {
  return {"engine_speed_rad_s", "engine_torque_Nm", "motor_torque_Nm",  "brake_torque_Nm",
          "fuel_rate_kg_s",     "motor_power_W",    "battery_current_A"};
}

void DpmHevProblem::signals(std::size_t k, const StepCache&, std::span<const double> x, std::size_t control,
                            std::span<double> out) const {
  const Drive d = drive(k, controls_.combo_values(0)[control]);
  const double soc = x[0], p = d.motor_power_W;
  const double v = data_.battery_v_oc_V(soc);
  const double r = p > 0 ? data_.battery_r_discharge_ohm(soc) : data_.battery_r_charge_ohm(soc);
  const double e = p > 0 ? 1.0 : kChargeEfficiency;
  const double current = 2.0 * e * p / (v + std::sqrt(std::max(v * v - 4.0 * r * p, 0.0)));
  const double vals[] = {d.speed_rad_s, d.engine_torque_Nm, d.motor_torque_Nm, d.brake_torque_Nm, d.fuel_rate_kg_s, p,
                         current};
  std::copy(std::begin(vals), std::end(vals), out.begin());
}

DpmHevFinalState parse_dpm_hev_final_state(const std::string& name) {
  if (name == "line") return DpmHevFinalState::kLine;
  if (name == "window") return DpmHevFinalState::kWindow;
  if (name == "myinf") return DpmHevFinalState::kMyInf;
  if (name == "none") return DpmHevFinalState::kNone;
  throw InputError("final-state = '" + name + "' must be one of line, window, myinf, none");
}

const char* to_string(DpmHevFinalState mode) {
  switch (mode) {
    case DpmHevFinalState::kLine: return "line";
    case DpmHevFinalState::kWindow: return "window";
    case DpmHevFinalState::kMyInf: return "myinf";
    case DpmHevFinalState::kNone: return "none";
  }
  return "?";
}

dp::DpOptions dpm_hev_options(const DpmHevSetup& setup, DpmHevFinalState mode, int threads) {
  dp::DpOptions o;
  o.threads = threads;
  if (mode == DpmHevFinalState::kMyInf) {
    const double lo = setup.soc_final_min, hi = setup.soc_final_max;
    o.final_state.cost = [lo, hi](std::span<const double> x) { return x[0] >= lo && x[0] <= hi ? 0.0 : kDpmMyInf; };
  } else if (mode != DpmHevFinalState::kNone) {
    o.final_state.window_lo = {setup.soc_final_min};
    o.final_state.window_hi = {setup.soc_final_max};
  }
  if (mode == DpmHevFinalState::kLine) o.boundary = dp::BoundaryMethod::kLine;
  return o;
}

DpmHevRun solve_dpm_hev(const DpmHevProblem& problem, DpmHevFinalState mode, int threads) {
  dp::DpSolver<DpmHevProblem> solver(problem, dpm_hev_options(problem.setup(), mode, threads));
  const double x0 = problem.setup().soc_initial;
  const dp::DpResult& r = solver.solve(std::span<const double>(&x0, 1));
  if (!r.ok()) throw InfeasibleError("dpm-hev: " + r.message);
  DpmHevRun run;
  run.result = r;
  for (double g : r.trajectory.stage_cost) run.fuel_kg += g;
  run.soc_final = r.trajectory.x(r.trajectory.steps);
  run.solve_seconds = r.backward_seconds + r.forward_seconds;
  return run;
}

}  // namespace hhv::dp
