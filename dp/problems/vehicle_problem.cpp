#include "dp/problems/vehicle_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>

#include "core/error.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"

namespace hhv::dp {
namespace {

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

}  // namespace

const char* to_string(DriveMode m) {
  switch (m) {
    case DriveMode::Standstill: return "standstill";
    case DriveMode::HpmOnly: return "hpm_only";
    case DriveMode::EngineOnly: return "engine_only";
    case DriveMode::Hybrid: return "hybrid";
    case DriveMode::EngineCharging: return "engine_charging";
    case DriveMode::RegenerativeBraking: return "regenerative_braking";
    case DriveMode::MechanicalBraking: return "mechanical_braking";
  }
  return "?";
}

void VehicleProblemOptions::validate() const {
  HHV_THROW_UNLESS(pressure_points >= 2, "--grid-pressure = " + std::to_string(pressure_points) + " must be >= 2");
  HHV_THROW_UNLESS(displacement_points >= 2,
                   "--grid-displacement = " + std::to_string(displacement_points) + " must be >= 2");
  HHV_THROW_UNLESS(pressure_table_points >= 16, "pressure_table_points must be >= 16");
  HHV_THROW_UNLESS(std::isfinite(shift_penalty) && shift_penalty >= 0,
                   "--shift-penalty-g = " + fmt("%g", shift_penalty * 1e3) + " must be finite and >= 0");
  if (pressure_min && pressure_max)
    HHV_THROW_UNLESS(*pressure_min < *pressure_max, "P_min = " + fmt("%g", *pressure_min / 1e6) +
                                                        " MPa must be < P_max = " + fmt("%g", *pressure_max / 1e6) +
                                                        " MPa");
}

std::string VehicleProblem::step_table_key(const VehicleConfig& vehicle, const VehicleProblemOptions& o) {
  VehicleConfig v = vehicle;
  v.name.clear();
  v.hpa = AccumulatorParams{};
  v.lpa = LpaParams{};
  const EngineStopPolicy stop =
      o.engine_stop.value_or(vehicle.has_hydraulics() ? EngineStopPolicy::StartStop : EngineStopPolicy::Idle);
  return to_toml(v) + "\n# cap_demand=" + (o.cap_demand ? "1" : "0") +
         " engine_stop=" + (stop == EngineStopPolicy::Idle ? "idle" : "start_stop") + "\n";
}

VehicleProblem::VehicleProblem(const VehicleConfig& vehicle, const DriveCycle& cycle, VehicleProblemOptions opt,
                               std::shared_ptr<const StepTable> table)
    : cfg_(vehicle),
      hyd_(vehicle.has_hydraulics()),
      engine_(vehicle.engine),
      hpm_(vehicle.hpm),
      hpa_(vehicle.hpa),
      lpa_(vehicle.lpa),
      steps_(cycle.steps()) {
  opt.validate();
  stop_ = opt.engine_stop.value_or(hyd_ ? EngineStopPolicy::StartStop : EngineStopPolicy::Idle);
  HHV_THROW_UNLESS(!steps_.empty(), "cycle " + cycle.name() + " has no step");
  ng_ = cfg_.driveline.gear_count();
  HHV_THROW_UNLESS(ng_ >= 1 && ng_ <= kMaxGears, "driveline.gear_ratios: 1 to 8 gears supported");
  std::vector<double> gears(ng_);
  for (std::size_t g = 0; g < ng_; ++g) gears[g] = static_cast<double>(g + 1);
  HHV_THROW_UNLESS(!(opt.gear_state && hyd_),
                   "--gear-state is for a vehicle without hydraulics (the original); the PHHV's gear is a control");
  if (hyd_) {
    p_lo_ = opt.pressure_min.value_or(cfg_.hpa.pressure_min);
    p_hi_ = opt.pressure_max.value_or(cfg_.hpa.pressure_max);
    HHV_THROW_UNLESS(p_lo_ > 0 && p_lo_ < p_hi_, "P_min = " + fmt("%g", p_lo_ / 1e6) + " MPa must be > 0 and < P_max = " +
                                                     fmt("%g", p_hi_ / 1e6) + " MPa");
    grid_ = StateGrid({Axis::uniform(p_lo_, p_hi_, opt.pressure_points)});
    nd_ = opt.displacement_points;
    // Standstill and an open HPM clutch allow x = 0 only: the grid must hold it.
    HHV_THROW_UNLESS(nd_ % 2 == 1, "--grid-displacement = " + std::to_string(nd_) +
                                       " must be odd, so that the grid holds x = 0 (HPM valve closed)");
    controls_ = ControlGrid({Axis::uniform(-1.0, 1.0, nd_).points(), gears}, {"hpm_displacement", "gear"});
  } else if (opt.gear_state) {
    HHV_THROW_UNLESS(ng_ >= 2, "--gear-state needs at least 2 gears");
    gear_state_ = true;
    shift_penalty_ = opt.shift_penalty;
    grid_ = StateGrid({Axis::uniform(1.0, static_cast<double>(ng_), ng_)});  // node g-1 = gear g
    nd_ = 1;
    controls_ = ControlGrid({{0.0}, gears}, {"hpm_displacement", "gear"});
  } else {
    grid_ = StateGrid({Axis::uniform(0.0, 1.0, 2)});  // dummy: the original vehicle has no state
    nd_ = 1;
    controls_ = ControlGrid({{0.0}, gears}, {"hpm_displacement", "gear"});
  }
  const std::size_t ns = grid_.size();
  node_voil_.resize(ns);
  node_dp_.resize(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    const double p = grid_.node_coordinates(0)[i];
    node_voil_[i] = hyd_ ? hpa_.oil_volume(p) : 0.0;
    node_dp_[i] = hyd_ ? pressure_difference(hpa_, lpa_, p) : 0.0;
  }
  if (hyd_) {
    // P(V_oil) on a uniform oil-volume grid 1 % wider than the state range on each side.
    const double v0 = hpa_.oil_volume(p_lo_), v1 = hpa_.oil_volume(p_hi_);
    const double m = 0.01 * (v1 - v0);
    const std::size_t n = opt.pressure_table_points;
    vtab_lo_ = v0 - m;
    const double h = (v1 - v0 + 2 * m) / static_cast<double>(n - 1);
    vtab_inv_ = 1.0 / h;
    ptab_.resize(n);
    for (std::size_t i = 0; i < n; ++i) ptab_[i] = hpa_.pressure_from_oil_volume(vtab_lo_ + h * static_cast<double>(i));
  }
  // Fuel rows: on the map's torque axis when uniform (lookup = the map's bilinear value), else on
  // kMaxFuelPoints uniform points from 0 to the axis top.
  const auto& ta = engine_.fuel_table().axis(1).points;
  bool uniform = ta.size() <= kMaxFuelPoints && ta.front() == 0.0;
  const double dT = (ta.back() - ta.front()) / static_cast<double>(ta.size() - 1);
  for (std::size_t j = 0; uniform && j < ta.size(); ++j)
    uniform = std::abs(ta[j] - dT * static_cast<double>(j)) <= 1e-9 * ta.back();
  if (uniform) {
    fuel_torques_ = ta;
  } else {
    fuel_torques_.resize(kMaxFuelPoints);
    for (std::size_t j = 0; j < kMaxFuelPoints; ++j)
      fuel_torques_[j] = ta.back() * static_cast<double>(j) / static_cast<double>(kMaxFuelPoints - 1);
  }
  fuel_dT_ = fuel_torques_[1] - fuel_torques_[0];
  table_key_ = step_table_key(vehicle, opt);
  if (table) {
    if (table->key != table_key_ || table->steps != steps_ || table->caches.size() != steps_.size())
      throw std::invalid_argument("VehicleProblem: the step table was built for another vehicle, cycle or options");
    accel_ = table->accel;
    capped_ = table->capped;
    table_ = std::move(table);
    return;
  }
  accel_.resize(steps_.size());
  for (std::size_t k = 0; k < steps_.size(); ++k) accel_[k] = steps_[k].accel_mps2;
  if (opt.cap_demand) {
    StepCache c;
    const DrivelineParams& dl = cfg_.driveline;
    const VehicleParams& vp = cfg_.vehicle;
    for (std::size_t k = 0; k < steps_.size(); ++k) {
      compute_step(k, c);
      if (c.standstill) continue;
      const double thw = 0.0;  // engine alone: the PHHV and the original get the same trace
      double a_best = -kInf;
      bool ok = false;
      const double fl = road_load_force(vp, vp.mass, c.v);
      for (std::size_t g = 0; g < ng_; ++g) {
        if (!c.gear_ok[g]) continue;
        const double cap = machine_to_wheel_torque(c.tmax[g], dl.gear_ratios[g] * dl.final_drive_ratio,
                                                   dl.gear_efficiencies[g] * dl.final_drive_efficiency) + thw;
        if (c.tw_closed_x0[g] <= cap) ok = true;
        // engine alone: the HPM clutch is open (x = 0), its inertia not in δ
        const double dc = rotational_inertia_factor(vp, dl, vp.mass, g, true, 0.0);
        a_best = std::max(a_best, (cap / vp.wheel_radius - fl) / (dc * vp.mass));
      }
      if (ok || !(a_best > -kInf)) continue;
      accel_[k] = a_best - 1e-9;  // may be < 0: beyond top speed the vehicle slows at full load
      capped_.push_back(k);
    }
  }
}

std::shared_ptr<const VehicleProblem::StepTable> VehicleProblem::make_step_table() const {
  if (table_) return table_;
  auto t = std::make_shared<StepTable>();
  t->key = table_key_;
  t->steps = steps_;
  t->accel = accel_;
  t->capped = capped_;
  t->caches.resize(steps_.size());
  for (std::size_t k = 0; k < steps_.size(); ++k) compute_step(k, t->caches[k]);
  return t;
}

double VehicleProblem::table_pressure_after(double p, double dv) const {
  const double t = (hpa_.oil_volume(p) + dv - vtab_lo_) * vtab_inv_;
  const double last = static_cast<double>(ptab_.size() - 1);
  if (!(t >= 0.0 && t <= last)) return t < 0.0 ? p_lo_ - 1e6 : p_hi_ + 1e6;
  const std::size_t i = std::min(static_cast<std::size_t>(t), ptab_.size() - 2);
  const double f = t - static_cast<double>(i);
  return ptab_[i] + f * (ptab_[i + 1] - ptab_[i]);
}

void VehicleProblem::prepare_step(std::size_t k, StepCache& c) const {
  if (table_)
    c = table_->caches[k];
  else
    compute_step(k, c);
  if (progress_) progress_(++progress_calls_);
}

void VehicleProblem::compute_step(std::size_t k, StepCache& c) const {
  const CycleStep& st = steps_[k];
  const VehicleParams& vp = cfg_.vehicle;
  const DrivelineParams& dl = cfg_.driveline;
  const double M = vp.mass;
  c.dt = st.dt_s;
  c.v = st.mean_speed_mps;
  c.a = accel_.empty() ? st.accel_mps2 : accel_[k];
  c.standstill = st.v0_mps < kStandstillSpeedMps && st.v1_mps < kStandstillSpeedMps;
  c.w_d = dl.final_drive_ratio * c.v / vp.wheel_radius;
  c.w_h = hyd_ ? hpm_.speed_from_driveshaft(c.w_d) : 0.0;
  c.hpm_engaged = hyd_ && !c.standstill && hpm_.clutch_engaged(c.w_h);
  const double hr = c.hpm_engaged ? cfg_.hpm.gear_ratio : 0.0;
  const double fl = road_load_force(vp, M, c.v);
  const double idle = engine_.idle_speed();
  c.idle_fuel_cost = engine_.idle_fuel_rate() * c.dt;
  c.off_cost = stop_ == EngineStopPolicy::Idle ? c.idle_fuel_cost : 0.0;
  const Table2& fuel = engine_.fuel_table();
  for (std::size_t g = 0; g < ng_; ++g) {
    const auto demand = [&](bool engine, double hpm_ratio) {
      return c.standstill ? 0.0 : wheel_torque_demand(vp, dl, M, g, engine, hpm_ratio, c.a, fl);
    };
    c.tw_closed[g] = demand(true, hr);
    c.tw_open[g] = demand(false, hr);
    c.tw_closed_x0[g] = demand(true, 0.0);
    c.tw_open_x0[g] = demand(false, 0.0);
    const double r = dl.gear_ratios[g] * dl.final_drive_ratio;
    const double eta = dl.gear_efficiencies[g] * dl.final_drive_efficiency;
    c.to_engine_pos[g] = 1.0 / (r * eta);
    c.to_engine_neg[g] = eta / r;
    const double we = c.w_d * dl.gear_ratios[g];
    c.gear_ok[g] = we <= engine_.max_speed();
    c.slip[g] = we < idle;
    c.we[g] = std::max(we, idle);
    c.tmax[g] = engine_.max_torque(c.we[g]);
    c.tdrag[g] = c.slip[g] ? 0.0 : engine_.drag_torque(c.we[g]);
    for (std::size_t j = 0; j < fuel_torques_.size(); ++j) c.fuel_row[g][j] = fuel(c.we[g], fuel_torques_[j]) * c.dt;
    c.fuel_inv_dT[g] = 1.0 / fuel_dT_;
  }
  const double rh = cfg_.hpm.gear_ratio * dl.final_drive_ratio;
  const double eh = cfg_.hpm.gear_efficiency * dl.final_drive_efficiency;
  c.hpm_to_wheel_pos = rh * eh;
  c.hpm_to_wheel_neg = rh / eh;
}

// Per state: HPM shaft torque and HPA flow as a + b·x for x > 0 and for x < 0 (exact: the loss
// model is linear in |x| at fixed Δp and ω > 0). At x = 0 the HPM is declutched: no torque, no flow.
// coef layout (arrays of S): tpa tpb tna tnb qpa qpb qna qnb.
void VehicleProblem::step_hpm(const StepCache& c, std::size_t S, const double* /*voil*/, const double* dp,
                              double* coef) const {
  double* tpa = coef;
  double* tpb = coef + S;
  double* tna = coef + 2 * S;
  double* tnb = coef + 3 * S;
  double* qpa = coef + 4 * S;
  double* qpb = coef + 5 * S;
  double* qna = coef + 6 * S;
  double* qnb = coef + 7 * S;
  for (std::size_t s = 0; s < S; ++s) {
    const HpmPoint p1 = hpm_.evaluate(1.0, dp[s], c.w_h), ph = hpm_.evaluate(0.5, dp[s], c.w_h);
    const HpmPoint n1 = hpm_.evaluate(-1.0, dp[s], c.w_h), nh = hpm_.evaluate(-0.5, dp[s], c.w_h);
    tpb[s] = 2.0 * (p1.torque_shaft - ph.torque_shaft);
    tpa[s] = p1.torque_shaft - tpb[s];
    qpb[s] = 2.0 * (p1.flow_from_hpa - ph.flow_from_hpa);
    qpa[s] = p1.flow_from_hpa - qpb[s];
    tnb[s] = -2.0 * (n1.torque_shaft - nh.torque_shaft);  // T(x) = a + b x, b from x = −1, −½
    tna[s] = n1.torque_shaft + tnb[s];
    qnb[s] = -2.0 * (n1.flow_from_hpa - nh.flow_from_hpa);
    qna[s] = n1.flow_from_hpa + qnb[s];
  }
}

void VehicleProblem::evaluate(std::size_t /*k*/, const StepCache& c, const SlabView& v) const {
  const std::size_t S = v.num_states;
  const double* P = v.x[0];
  double* scr = v.scratch.data();
  double* coef = scr;         // 8 S
  double* thw = scr + 8 * S;  // S
  double* vloc = scr + 9 * S; // S (off-grid oil volumes)
  const double* voil;
  if (v.on_grid) {
    voil = node_voil_.data() + v.first_node;
    if (c.hpm_engaged) step_hpm(c, S, voil, node_dp_.data() + v.first_node, coef);
  } else {
    // off-grid points: Δp goes through thw's slot temporarily (overwritten below)
    for (std::size_t s = 0; s < S; ++s) {
      vloc[s] = hyd_ ? hpa_.oil_volume(P[s]) : 0.0;
      thw[s] = hyd_ ? pressure_difference(hpa_, lpa_, P[s]) : 0.0;
    }
    voil = vloc;
    if (c.hpm_engaged) step_hpm(c, S, voil, thw, coef);
  }
  const double* xs = controls_.values(0).data();
  const std::size_t nt = fuel_torques_.size();
  const double tpos = c.hpm_to_wheel_pos, tneg = c.hpm_to_wheel_neg, dt = c.dt;
  const double* ptab = ptab_.data();
  const double vlo = vtab_lo_, vinv = vtab_inv_, tlast = static_cast<double>(ptab_.size()) - 1.0;
  const std::size_t ilast = ptab_.size() >= 2 ? ptab_.size() - 2 : 0;
  const double below = p_lo_ - 1e6, above = p_hi_ + 1e6;
  for (std::size_t i = 0; i < nd_; ++i) {
    const double x = xs[i];
    double* next = v.next[0] + i * v.stride;
    const bool row_ok = x == 0.0 || c.hpm_engaged;
    std::size_t off_grid = 0;
    if (gear_state_) {  // next state = the gear of the combination (rows not shared)
      for (std::size_t g = 0; g < ng_; ++g) std::fill_n(v.next[0] + (i + nd_ * g) * v.stride, S, static_cast<double>(g + 1));
      std::fill_n(thw, S, 0.0);
    } else if (!hyd_ || !c.hpm_engaged || x == 0.0) {  // HPM declutched, valve closed
      for (std::size_t s = 0; s < S; ++s) {
        thw[s] = 0.0;
        next[s] = P[s];
      }
    } else {
      const bool pos = x > 0.0;
      const double* ta = pos ? coef : coef + 2 * S;
      const double* tb = pos ? coef + S : coef + 3 * S;
      const double* qa = pos ? coef + 4 * S : coef + 6 * S;
      const double* qb = pos ? coef + 5 * S : coef + 7 * S;
      for (std::size_t s = 0; s < S; ++s) {
        const double T = ta[s] + tb[s] * x;
        const double q = qa[s] + qb[s] * x;
        thw[s] = T * (T >= 0.0 ? tpos : tneg);
        const double t = (voil[s] - q * dt - vlo) * vinv;
        double pn;
        if (t >= 0.0 && t <= tlast) {
          std::size_t j = static_cast<std::size_t>(t);
          j = j < ilast ? j : ilast;
          const double f = t - static_cast<double>(j);
          pn = ptab[j] + f * (ptab[j + 1] - ptab[j]);
        } else {
          pn = t < 0.0 ? below : above;
        }
        next[s] = pn;
        off_grid += !(pn >= p_lo_ && pn <= p_hi_);
      }
    }
    if (off_grid == S) {  // every next state leaves the grid: the whole row is infeasible
      for (std::size_t g = 0; g < ng_; ++g) std::fill_n(v.cost + (i + nd_ * g) * v.stride, S, kInf);
      continue;
    }
    for (std::size_t g = 0; g < ng_; ++g) {
      double* cost = v.cost + (i + nd_ * g) * v.stride;
      if (!row_ok || !c.gear_ok[g]) {
        for (std::size_t s = 0; s < S; ++s) cost[s] = kInf;
        continue;
      }
      const double twc = x == 0.0 ? c.tw_closed_x0[g] : c.tw_closed[g];
      const double two = x == 0.0 ? c.tw_open_x0[g] : c.tw_open[g];
      const double pe = c.to_engine_pos[g], ne = c.to_engine_neg[g], tmax = c.tmax[g];
      const double nonpos = (c.slip[g] || c.we[g] <= engine_.idle_speed()) ? c.idle_fuel_cost : 0.0;
      const double off = c.off_cost;
      const double inv = c.fuel_inv_dT[g];
      const double* row = c.fuel_row[g];
      for (std::size_t s = 0; s < S; ++s) {
        const double rem = twc - thw[s];
        const double te = rem * (rem >= 0.0 ? pe : ne);
        double on;
        if (te > tmax) {
          on = kInf;
        } else if (te <= 0.0) {
          on = nonpos;
        } else {
          const double t = te * inv;
          std::size_t j = static_cast<std::size_t>(t);
          j = j < nt - 2 ? j : nt - 2;
          const double f = t - static_cast<double>(j);
          on = row[j] + f * (row[j + 1] - row[j]);
        }
        const double offc = two - thw[s] <= 0.0 ? off : kInf;
        cost[s] = offc <= on ? offc : on;
      }
      if (gear_state_)  // P[s] is the gear engaged before the step
        for (std::size_t s = 0; s < S; ++s) cost[s] += P[s] == static_cast<double>(g + 1) ? 0.0 : shift_penalty_;
    }
  }
}

OperatingPoint VehicleProblem::operating_point(std::size_t k, double pressure, double x, int gear) const {
  OperatingPoint o;
  const CycleStep& st = steps_[k];
  const VehicleParams& vp = cfg_.vehicle;
  const DrivelineParams& dl = cfg_.driveline;
  const double M = vp.mass;
  o.speed = st.mean_speed_mps;
  o.accel = accel_[k];
  o.pressure = pressure;
  o.pressure_next = pressure;
  o.gear = gear;
  o.hpm_displacement = x;
  const bool standstill = st.v0_mps < kStandstillSpeedMps && st.v1_mps < kStandstillSpeedMps;
  const double w_d = dl.final_drive_ratio * o.speed / vp.wheel_radius;
  const double w_h = hyd_ ? cfg_.hpm.gear_ratio * w_d : 0.0;
  o.hpm_speed = w_h;
  const bool can_engage = hyd_ && !standstill && hpm_.clutch_engaged(w_h);
  o.hpm_engaged = can_engage && x != 0.0;  // declutched at x = 0 (Table 4.1, engine driving mode)
  if (x != 0.0 && !can_engage) {
    o.reason = !hyd_ ? "no HPM" : (standstill ? "standstill: HPM valve closed" : "HPM clutch open above its maximum speed");
    return o;
  }
  const std::size_t g = static_cast<std::size_t>(gear - 1);
  if (hyd_) {
    o.pressure_difference = pressure_difference(hpa_, lpa_, pressure);
    if (o.hpm_engaged) {
      const HpmPoint hp = hpm_.evaluate(x, o.pressure_difference, w_h);
      o.hpm_torque = hp.torque_shaft;
      o.hpm_flow = hp.flow_from_hpa;
      o.hpm_efficiency = hp.eta;
      o.pressure_next = hpa_.pressure_after_oil_flow(pressure, -hp.flow_from_hpa * st.dt_s);
    }
    o.hpm_wheel_torque = machine_to_wheel_torque(o.hpm_torque, cfg_.hpm.gear_ratio * dl.final_drive_ratio,
                                                 cfg_.hpm.gear_efficiency * dl.final_drive_efficiency);
  }
  const double hr = o.hpm_engaged ? cfg_.hpm.gear_ratio : 0.0;
  const double fl = road_load_force(vp, M, o.speed);
  const double dc = rotational_inertia_factor(vp, dl, M, g, true, hr);
  const double dop = rotational_inertia_factor(vp, dl, M, g, false, hr);
  const double twc = standstill ? 0.0 : (dc * M * o.accel + fl) * vp.wheel_radius;
  const double two = standstill ? 0.0 : (dop * M * o.accel + fl) * vp.wheel_radius;
  const double r = dl.gear_ratios[g] * dl.final_drive_ratio;
  const double eta = dl.gear_efficiencies[g] * dl.final_drive_efficiency;
  const double idle = engine_.idle_speed();
  const double we_raw = w_d * dl.gear_ratios[g];
  const bool slip = we_raw < idle;
  const double we = std::max(we_raw, idle);
  if (we_raw > engine_.max_speed()) {  // the AMT input would overspeed, clutch open or not
    o.reason = "engine above its maximum speed in this gear";
    o.wheel_torque = twc;
    return o;
  }
  // (a) engine coupled
  double on = kInf, te_eff = 0.0;
  const char* why_on = "";
  if (we_raw > engine_.max_speed()) {
    why_on = "engine above its maximum speed in this gear";
  } else {
    const double te = wheel_to_machine_torque(twc - o.hpm_wheel_torque, r, eta);
    if (te > engine_.max_torque(we)) {
      why_on = hyd_ ? "demand above engine + HPM capability at this speed" : "demand above the engine's capability at this speed";
    } else {
      te_eff = slip ? std::max(te, 0.0) : std::max(te, engine_.drag_torque(we));
      on = engine_.fuel_rate(we, te_eff) * st.dt_s;
    }
  }
  // (b) engine declutched
  const bool off_ok = two - o.hpm_wheel_torque <= 0.0;
  const double idle_rate = engine_.idle_fuel_rate();
  const double off = off_ok ? (stop_ == EngineStopPolicy::Idle ? idle_rate * st.dt_s : 0.0) : kInf;
  if (!(off < kInf) && !(on < kInf)) {
    o.reason = why_on;
    o.wheel_torque = twc;
    o.delta = dc;
    return o;
  }
  o.feasible = true;
  if (off <= on) {
    o.cost = off;
    o.delta = dop;
    o.wheel_torque = two;
    o.engine_running = stop_ == EngineStopPolicy::Idle;
    o.engine_speed = o.engine_running ? idle : 0.0;
    o.fuel_rate = o.engine_running ? idle_rate : 0.0;
    o.brake_torque = o.hpm_wheel_torque - two;
  } else {
    o.cost = on;
    o.delta = dc;
    o.wheel_torque = twc;
    o.engine_running = o.engine_coupled = true;
    o.engine_speed = we;
    o.engine_torque = te_eff;
    o.fuel_rate = on / st.dt_s;
    o.engine_wheel_torque = machine_to_wheel_torque(te_eff, r, eta);
    o.brake_torque = std::max(0.0, o.engine_wheel_torque + o.hpm_wheel_torque - twc);
  }
  // Fig. 3.2 modes
  const bool eng = o.engine_coupled && o.engine_torque > 0.0;
  const bool motor = o.hpm_engaged && x * w_h > 0.0;
  const bool pump = o.hpm_engaged && x * w_h < 0.0;
  if (standstill) o.mode = DriveMode::Standstill;
  else if (eng && pump) o.mode = DriveMode::EngineCharging;
  else if (eng && motor) o.mode = DriveMode::Hybrid;
  else if (eng) o.mode = DriveMode::EngineOnly;
  else if (motor && o.wheel_torque > 0.0) o.mode = DriveMode::HpmOnly;
  else if (pump) o.mode = DriveMode::RegenerativeBraking;
  else o.mode = DriveMode::MechanicalBraking;
  return o;
}

std::vector<std::string> VehicleProblem::signal_names() const {
  return {"speed_kmh",         "accel_mps2",          "wheel_torque_Nm",     "engine_speed_rpm",
          "engine_torque_Nm",  "engine_on",           "fuel_rate_g_per_s",   "fuel_g",
          "hpm_torque_Nm",     "hpm_speed_rpm",       "hpm_displacement",    "hpm_efficiency",
          "hpm_flow_L_per_s",  "hpm_wheel_torque_Nm", "engine_wheel_torque_Nm", "brake_torque_Nm",
          "pressure_MPa",      "pressure_next_MPa",   "gear",                "mode"};
}

std::vector<std::string> VehicleProblem::signal_units() const {
  return {"km/h", "m/s^2", "N*m", "rpm", "N*m", "1", "g/s", "g", "N*m", "rpm", "1", "1",
          "L/s",  "N*m",   "N*m", "N*m", "MPa", "MPa", "1", "1"};
}

void VehicleProblem::signals(std::size_t k, const StepCache& /*cache*/, std::span<const double> x,
                             std::size_t control, std::span<double> out) const {
  const double disp = controls_.values(0)[controls_.index(0, control)];
  const int gear = static_cast<int>(controls_.index(1, control)) + 1;
  signals_of(operating_point(k, x[0], disp, gear), out);
}

void VehicleProblem::signals_of(const OperatingPoint& o, std::span<double> out) const {
  const double vals[] = {units::mps_to_kmh(o.speed),
                         o.accel,
                         o.wheel_torque,
                         units::rad_per_s_to_rpm(o.engine_speed),
                         o.engine_torque,
                         o.engine_running ? 1.0 : 0.0,
                         o.fuel_rate * 1e3,
                         o.cost * 1e3,
                         o.hpm_torque,
                         units::rad_per_s_to_rpm(o.hpm_speed),
                         o.hpm_displacement,
                         o.hpm_efficiency,
                         o.hpm_flow * 1e3,
                         o.hpm_wheel_torque,
                         o.engine_wheel_torque,
                         o.brake_torque,
                         hyd_ ? o.pressure / 1e6 : 0.0,
                         hyd_ ? o.pressure_next / 1e6 : 0.0,
                         static_cast<double>(o.gear),
                         static_cast<double>(static_cast<int>(o.mode))};
  for (std::size_t i = 0; i < out.size() && i < std::size(vals); ++i) out[i] = vals[i];
}

std::string VehicleProblem::describe_step(std::size_t k) const {
  const CycleStep& st = steps_[k];
  char b[256];
  std::snprintf(b, sizeof b, "step %zu (t = %.0f s, %.1f -> %.1f km/h, a = %.2f m/s^2)", k, st.t_s,
                units::mps_to_kmh(st.v0_mps), units::mps_to_kmh(st.v1_mps), st.accel_mps2);
  return b;
}

std::optional<std::string> VehicleProblem::capability_check() const {
  StepCache c;
  const DrivelineParams& dl = cfg_.driveline;
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    prepare_step(k, c);
    if (c.standstill) continue;
    double thw = 0.0;  // best HPM wheel torque: full displacement at the highest pressure
    if (c.hpm_engaged) {
      const double dp = pressure_difference(hpa_, lpa_, p_hi_);
      thw = machine_to_wheel_torque(hpm_.evaluate(1.0, dp, c.w_h).torque_shaft,
                                    cfg_.hpm.gear_ratio * dl.final_drive_ratio,
                                    cfg_.hpm.gear_efficiency * dl.final_drive_efficiency);
    }
    bool ok = false, any_gear = false;
    double best = -kInf, demand = 0.0;
    for (std::size_t g = 0; g < ng_ && !ok; ++g) {
      if (!c.gear_ok[g]) continue;  // the AMT input would overspeed, engine clutch open or not
      any_gear = true;
      if (c.tw_open[g] - thw <= 0.0 || c.tw_open_x0[g] <= 0.0) ok = true;  // engine declutched
      const double engine = machine_to_wheel_torque(c.tmax[g], dl.gear_ratios[g] * dl.final_drive_ratio,
                                                    dl.gear_efficiencies[g] * dl.final_drive_efficiency);
      const double cap = engine + thw;
      if (c.tw_closed[g] <= cap || c.tw_closed_x0[g] <= engine) ok = true;  // with the HPM, or alone
      if (cap - c.tw_closed[g] > best - demand) {
        best = cap;
        demand = c.tw_closed[g];
      }
    }
    if (ok) continue;
    if (!any_gear)
      return describe_step(k) + ": the engine exceeds its maximum speed in every gear";
    char b[200];
    std::snprintf(b, sizeof b, ": wheel torque demand %.0f N*m above the %s capability %.0f N*m at %.1f km/h", demand,
                  hyd_ ? "engine + HPM" : "engine's", best, units::mps_to_kmh(c.v));
    return describe_step(k) + b;
  }
  return std::nullopt;
}

}  // namespace hhv::dp
