// Engine model: the physics default map, CSV maps and the operating rules (thesis §2.2.4, eq 2.17).
//
// ---- The default map (make_physics_engine) --------------------------------------------------
// Per cycle and per unit displaced volume V_d (4-stroke: one cycle per 4π rad), brake work is
// indicated work minus friction work (Heywood 1988, Internal Combustion Engine Fundamentals, ch. 2,
// the mean-effective-pressure bookkeeping bmep = imep − fmep):
//     bmep = 4π T / V_d,      imep = η_i · p_mf,      bmep = imep − fmep(ω)
//     p_mf = 4π ṁ_f Q_LHV / (V_d ω)          (fuel mean effective pressure)
// so for a brake torque T we solve η_i(ω, p_mf) · p_mf = bmep + fmep for p_mf and get ṁ_f.
// This is the Willans-line structure with a load- and speed-dependent efficiency (Guzzella & Onder,
// Introduction to Modeling and Control of IC Engine Systems, 2nd ed. 2010, ch. 2, the Willans
// approximation p_me = e(ω, p_mφ)·p_mφ − p_me0(ω)); here e and p_me0 come from physics:
//
//  η_i = η_rel(c_m) · η_Diesel(r_c, β, γ)
//    η_Diesel = 1 − r_c^(1−γ) (β^γ − 1) / (γ (β − 1))    air-standard Diesel cycle (Heywood ch. 5)
//    β − 1 = q / (c_p T_2): heat added at constant pressure per unit charge mass. With charge mass
//      m_a = η_v ρ_im V_d, T_2 = T_im r_c^(γ−1) and ρ_im c_p T_im = p_im γ/(γ−1):
//          β = 1 + p_mf (γ − 1) / (γ η_v p_im r_c^(γ−1))
//      so η_i falls as fuel per cycle rises — the physical reason BSFC rises again near full load.
//      p_im is a constant mean boost pressure (a simplification: real boost rises with load).
//    η_rel(c_m) = η_rel,peak − k (c_m − c_m*)²: the real-to-ideal ratio, lowered at low piston speed
//      by heat transfer (more time per cycle) and at high speed by the longer combustion in crank
//      angle (the trends of Heywood chs. 10 and 12; the quadratic in c_m is Guzzella & Onder's
//      form for the speed dependence of the Willans efficiency e0).
//  fmep(ω) = s · [6.895 (r_c − 4) + 47.5 N/1000 + 0.41 c_m²] kPa, N in rpm, c_m in m/s:
//      Millington & Hartles, "Frictional losses in diesel engines", SAE 680590 (1968), the motored
//      fmep of DI diesels as quoted in Heywood 1988 ch. 13 (engine friction) ((r_c − 4)/14.5 + 0.475 N/1000 +
//      0.0041 c_m² in bar). Motored fmep includes pumping, so it is also the drag with fuel cut.
//      s = friction_scale = 0.80 for a 2000s-era design (roller followers, low-tension rings):
//      our calibration, checked against the VECTO 6.9 L motoring curve (−43 N·m at 800 rpm, 6.9 L;
//      ours −45 N·m at 5.2 L, so ours is the more conservative).
//  T_max(n) = bmep_peak f(n) V_d / 4π with f = 1 − (1 − f_idle)((n1 − n)/(n1 − n_idle))² below n1
//      (turbocharger boost builds up), 1 on [n1, n2], n2/n (constant power) on [n2, n_rated],
//      linear to 0 at n_max (governor). The usual turbo-diesel full-load shape (compare the VECTO
//      and Cat 3126E curves in ../shared/data/engines).
//
// Calibration (stated, not hidden): relative_efficiency_peak, _piston_speed, _curvature and
// friction_scale were chosen by us so that the minimum BSFC (≈200.5 g/kWh) lies at mid speed and
// 60–90 % load, and the BSFC rise toward low load lies between the Cat 3126E and VECTO maps; the
// tests check all of that against the real maps. Resulting figures (defaults):
//   V_d = 5.202 L; T_peak = 765.8 N·m on 1200–1700 rpm; 136.3 kW from 1700 to 2300 rpm;
//   min BSFC ≈ 200.5 g/kWh near 1500 rpm, ~67 % load; idle fuel ≈ 0.185 g/s (666 g/h);
//   drag −45 N·m at 800 rpm, −84 N·m at 2400 rpm.
//
// ---- Point 'a' of §3.3.3 ---------------------------------------------------------------------
// 5.05 km/h in 1st gear: ω_e = v/R_w · i_g i_f = (1.4028/0.439)·6.62·4.55 = 96.25 rad/s (919 rpm).
// 25 000 N at the wheel: T_e = F R_w / (i_g i_f η) = 10 975 N·m / (30.121 · 0.9216) = 395.4 N·m with
// η = 0.96 (1st gear) × 0.96 (final drive), the driveline efficiencies of core/vehicle.hpp.
// At 60 % throttle, eq (2.17): T_max(919 rpm) = 395.4 / 0.6 = 659 N·m, which idle_bmep_fraction =
// 0.72 gives (660 N·m → 25 040 N).
#include "core/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"
#include "core/range.hpp"

namespace hhv {
namespace {

using units::rad_per_s_to_rpm;
using units::rpm_to_rad_per_s;

constexpr double kFourPi = 4.0 * units::kPi;  // rad per 4-stroke cycle

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Rules that involve other keys: "engine.<key> = <value> must be <rule>" unless ok.
void require(bool ok, const char* key, double value_in_key_units, const std::string& rule) {
  if (!ok) {
    const std::string k = std::string("engine.") + key;
    throw ParameterError(k, k + " = " + num(value_in_key_units) + " must be " + rule);
  }
}
void require_finite(const char* key, double v) {
  if (!std::isfinite(v)) {
    const std::string k = std::string("engine.") + key;
    throw ParameterError(k, k + " = " + num(v) + " must be finite");
  }
}

// Full-load bmep shape f(n) of the physics map (comment above), n in rpm.
double bmep_shape(const EngineParams& p, double w) {
  const double n = w;
  const double idle = p.idle_speed, n1 = p.peak_torque_speed_low, n2 = p.peak_torque_speed_high;
  const double nr = p.rated_speed, nmax = p.max_speed;
  if (n >= nmax) return 0.0;
  if (n < n1) {
    const double x = (n1 - std::max(n, idle)) / (n1 - idle);
    return 1.0 - (1.0 - p.idle_bmep_fraction) * x * x;
  }
  if (n <= n2) return 1.0;
  if (n <= nr) return n2 / n;
  return n2 / nr * (nmax - n) / (nmax - nr);
}

double relative_efficiency(const EngineParams& p, double w) {
  const double d = p.mean_piston_speed(w) - p.relative_efficiency_piston_speed;
  return p.relative_efficiency_peak - p.relative_efficiency_curvature * d * d;
}

// Indicated mean effective pressure (Pa) produced by fuel mean effective pressure p_mf (Pa) at w.
double indicated_mep(const EngineParams& p, double w, double p_mf) {
  const double g = p.cycle_gamma;
  const double beta =
      1.0 +
      p_mf * (g - 1.0) / (g * p.volumetric_efficiency * p.intake_pressure * std::pow(p.compression_ratio, g - 1.0));
  return relative_efficiency(p, w) * diesel_cycle_efficiency(p.compression_ratio, beta, g) * p_mf;
}

// Fuel rate (kg/s) for brake torque T ≥ 0 at w: solves indicated_mep(p_mf) = bmep + fmep.
double physics_fuel_rate(const EngineParams& p, double w, double torque) {
  const double vd = p.displacement();
  const double target = kFourPi * torque / vd + motored_fmep(p, w);
  // Bracket: step up until the indicated mep reaches the target; it rises with p_mf over the whole
  // useful range, but has a maximum (β → large), so a target above it is a parameter error.
  const double step = 0.25e6;
  double lo = 0.0, hi = step, w_prev = 0.0;
  for (;;) {
    const double wi = indicated_mep(p, w, hi);
    if (wi >= target) break;
    if (wi <= w_prev || hi > 100e6) {
      throw InputError("engine: the physics map cannot produce " + num(torque) + " N·m at " + num(rad_per_s_to_rpm(w)) +
                       " rpm (indicated efficiency too low: check engine.relative_efficiency_* "
                       "and engine.cycle_gamma)");
    }
    w_prev = wi;
    lo = hi;
    hi += step;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-6; ++it) {  // bisection to 1e-6 Pa
    const double mid = 0.5 * (lo + hi);
    (indicated_mep(p, w, mid) < target ? lo : hi) = mid;
  }
  const double p_mf = 0.5 * (lo + hi);
  return p_mf * vd * w / (kFourPi * p.fuel_lhv);
}

// Sorted unique union of a and b (exact values).
std::vector<double> merge_points(std::vector<double> a, const std::vector<double>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end(),
                      [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(y)); }),
          a.end());
  return a;
}

}  // namespace

// ---- parameters ------------------------------------------------------------------------------

double EngineParams::displacement() const { return cylinders * units::kPi / 4.0 * bore * bore * stroke; }

double EngineParams::mean_piston_speed(double w) const { return 2.0 * stroke * w / (2.0 * units::kPi); }

void EngineParams::validate() const {
  using units::kRpmToRadPerS;
  const double idle_rpm = rad_per_s_to_rpm(idle_speed), max_rpm = rad_per_s_to_rpm(max_speed);
  // A diesel idles at 500–1000 rpm.
  require_in_range("engine.idle_speed_rpm", idle_speed, Range::closed(300.0, 2000.0), kRpmToRadPerS);
  require_in_range("engine.start_fuel_g", start_fuel, Range::closed(0.0, 50.0), 1e-3);
  if (map_source == EngineMapSource::Csv) {
    if (fuel_map_csv.empty()) throw InputError("engine.fuel_map_csv must be set when engine.map = \"csv\"");
    if (max_torque_csv.empty()) throw InputError("engine.max_torque_csv must be set when engine.map = \"csv\"");
    return;  // the physics parameters below are only used for the drag fallback; checked if used
  }
  require_in_range("engine.max_speed_rpm", max_speed, Range::closed(1000.0, 8000.0), kRpmToRadPerS);
  require(max_speed > idle_speed, "max_speed_rpm", max_rpm, "> engine.idle_speed_rpm = " + num(idle_rpm));
  require_in_range("engine.cylinders", cylinders, Range::closed(1.0, 16.0));
  require_in_range("engine.bore_mm", bore, Range::closed(50.0, 300.0), units::kMillimetre);
  require_in_range("engine.stroke_mm", stroke, Range::closed(50.0, 400.0), units::kMillimetre);
  // Spark- to compression-ignition engines; the friction correlation (r_c − 4) needs r_c > 4.
  require_in_range("engine.compression_ratio", compression_ratio, Range::closed(8.0, 25.0));
  require_in_range("engine.bmep_peak_MPa", bmep_peak, Range::closed(0.5, 3.5), units::kMPa);
  require_in_range("engine.idle_bmep_fraction", idle_bmep_fraction, Range::open_closed(0.0, 1.0));
  const double n1 = rad_per_s_to_rpm(peak_torque_speed_low), n2 = rad_per_s_to_rpm(peak_torque_speed_high);
  const double nr = rad_per_s_to_rpm(rated_speed);
  require_finite("peak_torque_speed_low_rpm", n1);
  require_finite("peak_torque_speed_high_rpm", n2);
  require_finite("rated_speed_rpm", nr);
  require(peak_torque_speed_low > idle_speed, "peak_torque_speed_low_rpm", n1,
          "> engine.idle_speed_rpm = " + num(idle_rpm));
  require(peak_torque_speed_high >= peak_torque_speed_low, "peak_torque_speed_high_rpm", n2,
          ">= engine.peak_torque_speed_low_rpm = " + num(n1));
  require(rated_speed >= peak_torque_speed_high, "rated_speed_rpm", nr,
          ">= engine.peak_torque_speed_high_rpm = " + num(n2));
  require(rated_speed < max_speed, "rated_speed_rpm", nr, "< engine.max_speed_rpm = " + num(max_rpm));
  require_in_range("engine.cycle_gamma", cycle_gamma, Range::closed(1.1, 1.67));
  require_in_range("engine.intake_pressure_kPa", intake_pressure, Range::closed(50.0, 500.0), units::kKPa);
  require_in_range("engine.volumetric_efficiency", volumetric_efficiency, Range::open_closed(0.0, 1.0));
  require_in_range("engine.relative_efficiency_peak", relative_efficiency_peak, Range::open_closed(0.0, 1.0));
  require_in_range("engine.relative_efficiency_piston_speed_m_per_s", relative_efficiency_piston_speed,
                   Range::above(0.0));
  require_in_range("engine.relative_efficiency_curvature_s2_per_m2", relative_efficiency_curvature,
                   Range::at_least(0.0));
  const double worst = std::min(relative_efficiency(*this, idle_speed), relative_efficiency(*this, max_speed));
  require(worst > 0.05, "relative_efficiency_curvature_s2_per_m2", relative_efficiency_curvature,
          "small enough that the relative efficiency stays > 0.05 from idle to max speed (it is " + num(worst) + ")");
  require_in_range("engine.friction_scale", friction_scale, Range::closed(0.1, 3.0));
  require_in_range("engine.fuel_lhv_MJ_per_kg", fuel_lhv, Range::closed(30.0, 50.0), units::kMJPerKg);
  require_in_range("engine.grid_speeds", grid_speeds, Range::closed(5.0, 1000.0));
  require_in_range("engine.grid_torques", grid_torques, Range::closed(5.0, 1000.0));
}

double motored_fmep(const EngineParams& p, double w) {
  const double n = rad_per_s_to_rpm(w), cm = p.mean_piston_speed(w);
  return p.friction_scale * 1e3 * (6.895 * (p.compression_ratio - 4.0) + 47.5 * n / 1000.0 + 0.41 * cm * cm);
}

double diesel_cycle_efficiency(double r, double beta, double gamma) {
  const double ideal = 1.0 - std::pow(r, 1.0 - gamma);  // β → 1: the Otto-cycle limit
  if (beta - 1.0 < 1e-9) return ideal;
  return 1.0 - std::pow(r, 1.0 - gamma) * (std::pow(beta, gamma) - 1.0) / (gamma * (beta - 1.0));
}

// ---- the model -------------------------------------------------------------------------------

namespace {

// The physics map is a pure function of the parameters and takes ~50 M instructions (a third of a
// 12 s mode-switch simulation's own work): the last few are kept, for the runs of a sweep or a
// benchmark that build one plant after another. Thread-safe; a copy is handed out.
EngineModel cached_physics_engine(const EngineParams& params) {
  static std::mutex mutex;
  static std::vector<std::pair<EngineParams, EngineModel>> cache;
  {
    const std::lock_guard lock(mutex);
    for (const auto& [p, model] : cache)
      if (p == params) return model;
  }
  EngineModel model = make_physics_engine(params);
  const std::lock_guard lock(mutex);
  if (cache.size() >= 8) cache.erase(cache.begin());
  cache.emplace_back(params, model);
  return model;
}

}  // namespace

EngineModel::EngineModel(const EngineParams& params) {
  params.validate();
  *this = params.map_source == EngineMapSource::Physics
              ? cached_physics_engine(params)
              : load_engine_csv(params.fuel_map_csv, params.max_torque_csv, params);
}

EngineModel::EngineModel(std::string name, double idle_speed, double max_speed, Table1 max_torque_table,
                         Table1 drag_torque_table, Table2 fuel_rate_table)
    : name_(std::move(name)),
      idle_speed_(idle_speed),
      max_speed_(max_speed),
      max_torque_(std::move(max_torque_table)),
      drag_torque_(std::move(drag_torque_table)),
      fuel_(std::move(fuel_rate_table)) {
  HHV_THROW_UNLESS(idle_speed_ > 0.0 && max_speed_ > idle_speed_,
                   name_ + ": need 0 < idle speed (" + num(rad_per_s_to_rpm(idle_speed_)) + " rpm) < max speed (" +
                       num(rad_per_s_to_rpm(max_speed_)) + " rpm)");
  for (double v : fuel_.values()) HHV_THROW_UNLESS(v >= 0.0, name_ + ": negative fuel rate in the fuel table");
  for (double v : drag_torque_.values()) HHV_THROW_UNLESS(v <= 0.0, name_ + ": positive drag torque");
  for (double v : max_torque_.values()) HHV_THROW_UNLESS(v >= 0.0, name_ + ": negative full-load torque");
  HHV_THROW_UNLESS(fuel_.axis(1).lo() <= 0.0, name_ + ": fuel table torque axis must start at 0 N·m or below");
  idle_fuel_rate_ = fuel_(idle_speed_, 0.0);
  // Peak torque and rated power over [idle, max] on a 1 rpm scan (T_max is piecewise linear).
  // The rated speed is the highest speed within 0.1 % of the maximum power (a constant-power
  // stretch has no single maximum; the governed end of it is the conventional rated point).
  const double dw = rpm_to_rad_per_s(1.0);
  for (double w = idle_speed_; w <= max_speed_ + 1e-12; w += dw) {
    const double t = max_torque(w);
    if (t > peak_torque_ + 1e-9) {
      peak_torque_ = t;
      peak_torque_speed_ = w;
    }
    rated_power_ = std::max(rated_power_, t * w);
  }
  for (double w = idle_speed_; w <= max_speed_ + 1e-12; w += dw) {
    if (max_torque(w) * w >= (1.0 - 1e-3) * rated_power_) rated_power_speed_ = w;
  }
}

double EngineModel::max_torque(double w) const { return w > max_speed_ ? 0.0 : max_torque_(w); }

double EngineModel::drag_torque(double w) const { return drag_torque_(w); }

double EngineModel::throttle(double w, double torque) const {
  const double tmax = max_torque(w);
  return tmax > 0.0 ? torque / tmax : 0.0;
}

bool EngineModel::feasible(double w, double torque) const {
  return w >= idle_speed_ && w <= max_speed_ && torque <= max_torque(w) && torque >= drag_torque(w);
}

void EngineModel::fuel_rate(std::span<const double> w, std::span<const double> torque, std::span<double> out) const {
  HHV_ASSERT(w.size() == out.size() && torque.size() == out.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = fuel_rate(w[i], torque[i]);
}

double EngineModel::bsfc(double w, double torque) const {
  if (torque <= 0.0 || w <= 0.0) return std::numeric_limits<double>::infinity();
  return fuel_rate(w, torque) / (torque * w);
}

// ---- physics map -----------------------------------------------------------------------------

EngineModel make_physics_engine(const EngineParams& p) {
  EngineParams q = p;
  q.map_source = EngineMapSource::Physics;
  q.validate();
  const double vd = q.displacement();
  const double t_peak = q.bmep_peak * vd / kFourPi;

  // Full-load and drag curves: ~25 rpm nodes plus the shape's break points.
  const int n_curve = std::max(2, static_cast<int>(std::ceil(rad_per_s_to_rpm(q.max_speed - q.idle_speed) / 25.0)) + 1);
  const std::vector<double> curve_w = merge_points(linspace(q.idle_speed, q.max_speed, n_curve),
                                                   {q.peak_torque_speed_low, q.peak_torque_speed_high, q.rated_speed});
  std::vector<double> tmax, tdrag;
  for (double w : curve_w) {
    tmax.push_back(bmep_shape(q, w) * t_peak);
    tdrag.push_back(-motored_fmep(q, w) * vd / kFourPi);
  }

  const std::vector<double> ws = linspace(q.idle_speed, q.max_speed, q.grid_speeds);
  const std::vector<double> ts = linspace(0.0, t_peak, q.grid_torques);
  std::vector<double> fuel;
  fuel.reserve(ws.size() * ts.size());
  for (double w : ws)
    for (double t : ts) fuel.push_back(physics_fuel_rate(q, w, t));

  return EngineModel(
      "hhv default diesel (physics map)", q.idle_speed, q.max_speed,
      Table1("engine max torque", {Axis("speed_rad_per_s", curve_w)}, tmax, Extrapolate::Clamp),
      Table1("engine drag torque", {Axis("speed_rad_per_s", curve_w)}, tdrag, Extrapolate::Clamp),
      Table2("engine fuel rate", {Axis("speed_rad_per_s", ws), Axis("torque_Nm", ts)}, fuel, Extrapolate::Clamp));
}

// ---- CSV maps --------------------------------------------------------------------------------

namespace {

struct MapPoint {
  double torque;
  double fuel;  // kg/s
  std::size_t row;
};

// Fuel at torque t on one speed row (sorted by torque, ≥ 2 points): linear inside, edge slope
// outside, floored at 0.
double row_value(const std::vector<MapPoint>& row, double t) {
  std::size_t i = 0;
  if (t >= row.back().torque) {
    i = row.size() - 2;
  } else if (t > row.front().torque) {
    while (row[i + 1].torque < t) ++i;
  }
  const MapPoint& a = row[i];
  const MapPoint& b = row[i + 1];
  const double v = a.fuel + (b.fuel - a.fuel) * (t - a.torque) / (b.torque - a.torque);
  return std::max(0.0, v);
}

}  // namespace

EngineModel load_engine_csv(const std::filesystem::path& fuel_map_csv, const std::filesystem::path& max_torque_csv,
                            const EngineParams& params) {
  HHV_THROW_UNLESS(params.idle_speed > 0.0 && std::isfinite(params.idle_speed),
                   "engine.idle_speed_rpm = " + num(rad_per_s_to_rpm(params.idle_speed)) + " must be > 0");
  // Full-load (and drag) curve.
  const CsvTable mt = CsvTable::read(max_torque_csv);
  const std::vector<double> mt_n = mt.numeric_column("speed_rpm");
  const std::vector<double> mt_t = mt.numeric_column("max_torque_Nm");
  const char* drag_col = mt.has_column("closed_throttle_torque_Nm") ? "closed_throttle_torque_Nm"
                         : mt.has_column("motoring_torque_Nm")      ? "motoring_torque_Nm"
                                                                    : nullptr;
  const std::vector<double> mt_d = drag_col ? mt.numeric_column(drag_col) : std::vector<double>{};
  HHV_THROW_UNLESS(mt.rows() >= 2, mt.source() + ": needs at least 2 speed rows, has " + std::to_string(mt.rows()));
  std::vector<double> curve_w, tmax, tdrag;
  for (std::size_t r = 0; r < mt.rows(); ++r) {
    HHV_THROW_UNLESS(mt_n[r] > 0.0, mt.where(r) + ": speed_rpm = " + num(mt_n[r]) + " must be > 0");
    HHV_THROW_UNLESS(r == 0 || mt_n[r] > mt_n[r - 1], mt.where(r) + ": speed_rpm = " + num(mt_n[r]) +
                                                          " must be greater than the previous row's " +
                                                          num(mt_n[r - 1]) + " (strictly increasing)");
    HHV_THROW_UNLESS(mt_t[r] >= 0.0, mt.where(r) + ": max_torque_Nm = " + num(mt_t[r]) + " must be >= 0");
    curve_w.push_back(rpm_to_rad_per_s(mt_n[r]));
    tmax.push_back(mt_t[r]);
    if (drag_col) {
      HHV_THROW_UNLESS(mt_d[r] <= 0.0, mt.where(r) + ": " + drag_col + " = " + num(mt_d[r]) + " must be <= 0");
      tdrag.push_back(mt_d[r]);
    } else {
      tdrag.push_back(-motored_fmep(params, curve_w.back()) * params.displacement() / kFourPi);
    }
  }
  const Table1 full_load("full load", {Axis("speed_rad_per_s", curve_w)}, tmax, Extrapolate::Clamp);
  const double idle_rpm = rad_per_s_to_rpm(params.idle_speed);
  HHV_THROW_UNLESS(idle_rpm >= mt_n.front() - 1e-9 && idle_rpm < mt_n.back(),
                   "engine.idle_speed_rpm = " + num(idle_rpm) + " must lie in the speed range [" + num(mt_n.front()) +
                       ", " + num(mt_n.back()) + ") rpm of " + mt.source());

  // Fuel map: group the points by speed row.
  const CsvTable fm = CsvTable::read(fuel_map_csv);
  const std::vector<double> fn = fm.numeric_column("speed_rpm");
  const std::vector<double> ft = fm.numeric_column("torque_Nm");
  const std::vector<double> ff = fm.numeric_column("fuel_g_per_s");
  std::map<double, std::vector<MapPoint>> rows;
  std::map<double, std::size_t> first_row_of_speed;
  for (std::size_t r = 0; r < fm.rows(); ++r) {
    HHV_THROW_UNLESS(fn[r] > 0.0, fm.where(r) + ": speed_rpm = " + num(fn[r]) + " must be > 0");
    HHV_THROW_UNLESS(ff[r] >= 0.0, fm.where(r) + ": fuel_g_per_s = " + num(ff[r]) + " must be >= 0");
    first_row_of_speed.emplace(fn[r], r);
    if (ft[r] < 0.0) continue;  // motoring point: fuel cut is EngineModel's rule
    rows[fn[r]].push_back({ft[r], ff[r] * 1e-3, r});
  }
  std::vector<double> torque_axis;
  for (auto& [n, row] : rows) {
    std::sort(row.begin(), row.end(), [](const MapPoint& a, const MapPoint& b) { return a.torque < b.torque; });
    for (std::size_t i = 1; i < row.size(); ++i) {
      HHV_THROW_UNLESS(row[i].torque != row[i - 1].torque, fm.where(std::max(row[i].row, row[i - 1].row)) +
                                                               ": duplicate point (speed_rpm = " + num(n) +
                                                               ", torque_Nm = " + num(row[i].torque) + "), also at " +
                                                               fm.where(std::min(row[i].row, row[i - 1].row)));
    }
    // One point is enough only where it already reaches the full-load torque (the governor end of
    // a VECTO map, where T_max = 0 and the point is the 0 N·m fuel): nothing feasible is left to grid.
    HHV_THROW_UNLESS(row.size() >= 2 || row.front().torque >= full_load(rpm_to_rad_per_s(n)) - 1e-9,
                     fm.where(row.front().row) + ": speed_rpm = " + num(n) + " has " + std::to_string(row.size()) +
                         " point with torque_Nm >= 0 below its full-load torque " +
                         num(full_load(rpm_to_rad_per_s(n))) +
                         " N·m; the map is gridded by speed rows and each row needs at least 2 (scattered maps are "
                         "not supported: regrid them first)");
    for (const MapPoint& pnt : row) torque_axis.push_back(pnt.torque);
  }
  // Single-point rows take the fuel-vs-torque slope of the nearest row with ≥ 2 points (only used
  // above their full-load torque, i.e. for infeasible cells that the rectilinear table must fill).
  for (auto it = rows.begin(); it != rows.end(); ++it) {
    if (it->second.size() >= 2) continue;
    const std::vector<MapPoint>* nearest = nullptr;
    double distance = std::numeric_limits<double>::infinity();
    for (const auto& [n2, row2] : rows) {
      if (row2.size() >= 2 && std::abs(n2 - it->first) < distance) distance = std::abs(n2 - it->first), nearest = &row2;
    }
    HHV_THROW_UNLESS(nearest, fm.source() + ": no speed row has 2 or more points (scattered maps are not supported)");
    const MapPoint p0 = it->second.front();
    std::size_t i = 0;
    while (i + 2 < nearest->size() && (*nearest)[i + 1].torque < p0.torque) ++i;
    const double slope =
        ((*nearest)[i + 1].fuel - (*nearest)[i].fuel) / ((*nearest)[i + 1].torque - (*nearest)[i].torque);
    it->second.push_back({p0.torque + 1.0, p0.fuel + slope, p0.row});
  }
  for (const auto& [n, r] : first_row_of_speed) {
    HHV_THROW_UNLESS(rows.count(n), fm.where(r) + ": speed_rpm = " + num(n) +
                                        " has no point with torque_Nm >= 0 (each speed row needs at least 2)");
  }
  HHV_THROW_UNLESS(rows.size() >= 2, fm.source() + ": needs at least 2 speed rows, has " + std::to_string(rows.size()));
  torque_axis = merge_points(torque_axis, {0.0});
  std::vector<double> speed_axis, fuel;
  for (const auto& [n, row] : rows) {
    speed_axis.push_back(rpm_to_rad_per_s(n));
    for (double t : torque_axis) fuel.push_back(row_value(row, t));
  }
  HHV_THROW_UNLESS(params.idle_speed >= speed_axis.front() * (1.0 - 1e-9),
                   "engine.idle_speed_rpm = " + num(idle_rpm) + " is below the lowest speed " +
                       num(rad_per_s_to_rpm(speed_axis.front())) + " rpm of " + fm.source());

  const std::string name = fuel_map_csv.filename().string();
  return EngineModel(name, params.idle_speed, curve_w.back(),
                     Table1(name + " max torque", {Axis("speed_rad_per_s", curve_w)}, tmax, Extrapolate::Clamp),
                     Table1(name + " drag torque", {Axis("speed_rad_per_s", curve_w)}, tdrag, Extrapolate::Clamp),
                     Table2(name + " fuel rate", {Axis("speed_rad_per_s", speed_axis), Axis("torque_Nm", torque_axis)},
                            fuel, Extrapolate::Clamp));
}

void write_engine_csv(const EngineModel& model, const std::filesystem::path& fuel_map_csv,
                      const std::filesystem::path& max_torque_csv) {
  check_output_path(fuel_map_csv);
  check_output_path(max_torque_csv);
  char buf[256];
  std::string fuel_text = "# " + model.name() + ": fuel rate at every node of the rectilinear fuel table " +
                          "(written by hhv::write_engine_csv; bsfc empty at 0 N·m)\n" +
                          "speed_rpm,torque_Nm,fuel_g_per_s,bsfc_g_per_kWh,within_max_torque\n";
  const Table2& f = model.fuel_table();
  const auto& ws = f.axis(0).points();
  const auto& ts = f.axis(1).points();
  for (std::size_t i = 0; i < ws.size(); ++i) {
    for (std::size_t j = 0; j < ts.size(); ++j) {
      const double fuel = f.values()[i * ts.size() + j];
      const bool within = ts[j] <= model.max_torque(ws[i]) + 1e-9;
      if (ts[j] > 0.0) {
        std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.6g,%d\n", rad_per_s_to_rpm(ws[i]), ts[j], fuel * 1e3,
                      fuel / (ts[j] * ws[i]) / units::kGramPerKWhToKgPerJ, within ? 1 : 0);
      } else {
        std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,,%d\n", rad_per_s_to_rpm(ws[i]), ts[j], fuel * 1e3,
                      within ? 1 : 0);
      }
      fuel_text += buf;
    }
  }
  std::string torque_text = "# " + model.name() + ": full-load and motoring (fuel cut) torque\n" +
                            "speed_rpm,max_torque_Nm,motoring_torque_Nm\n";
  const Table1& m = model.max_torque_table();
  const Table1& d = model.drag_torque_table();
  const auto& speeds = m.axis(0).points();
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g\n", rad_per_s_to_rpm(speeds[i]), m.values()[i], d(speeds[i]));
    torque_text += buf;
  }
  write_file_atomically(fuel_map_csv, fuel_text);
  write_file_atomically(max_torque_csv, torque_text);
}

}  // namespace hhv
