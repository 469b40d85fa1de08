// EvPlant: the CEV/IEV/IHV step physics of core/plant/ev_plant.hpp.
#include "core/plant/ev_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/vehicle.hpp"

namespace hhv::plant {
namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// CHM speeds of the inner minimization: this many points from the lowest speed that can deliver
// the flow (full displacement) to the CHM's maximum speed, plus that lowest speed itself.
constexpr std::size_t kChmSpeeds = 16;
}  // namespace

EvPlant::EvPlant(const EvConfig& config, const DriveCycle& cycle, const std::filesystem::path& data_dir)
    : config_(config),
      battery_(make_battery_pack(config.battery, data_dir)),
      ihm_(config.ihm),
      chm_(config.chm),
      hpa_(config.hpa),
      lpa_(config.lpa) {
  const VehicleParams& v = config_.vehicle;
  effective_mass_ = v.mass + v.wheels_inertia / (v.wheel_radius * v.wheel_radius);
  speeds_ = cycle.speed_mps();
  for (const CycleStep& c : cycle.steps()) {
    EvStep s;
    s.dt = c.dt_s;
    s.speed_start = c.v0_mps;
    s.speed_end = c.v1_mps;
    s.speed_mean = c.mean_speed_mps;
    s.accel = c.accel_mps2;
    s.standstill = c.v0_mps < kStandstillSpeedMps && c.v1_mps < kStandstillSpeedMps;
    if (!s.standstill) {
      s.wheel_speed = s.speed_mean / v.wheel_radius;
      const double force = effective_mass_ * s.accel + road_load_force(v, v.mass, s.speed_mean);
      s.wheel_torque = force * v.wheel_radius;
      s.kinetic_work = effective_mass_ * s.accel * s.speed_mean * s.dt;
      s.road_load_work = road_load_force(v, v.mass, s.speed_mean) * s.speed_mean * s.dt;
    } else {
      s.kinetic_work = 0.5 * effective_mass_ * (c.v1_mps * c.v1_mps - c.v0_mps * c.v0_mps);
    }
    steps_.push_back(s);
  }
  if (config_.kind == EvKind::Ihv) {
    validate_accumulator_pair(config_.hpa, config_.lpa);
    cem_.push_back(make_electric_machine(config_.cem, config_, data_dir));
    const double w_max = std::min(config_.chm.speed_max, cem_.front().speed_max() / config_.cem.reduction_ratio);
    const double w_min = 0.05 * w_max;
    for (std::size_t i = 0; i < kChmSpeeds; ++i)
      chm_speeds_.push_back(w_min + (w_max - w_min) * static_cast<double>(i) / static_cast<double>(kChmSpeeds - 1));
  } else {
    front_.push_back(make_electric_machine(config_.front, config_, data_dir));
    rear_.push_back(make_electric_machine(config_.rear, config_, data_dir));
  }
}

std::vector<double> EvPlant::split_grid(std::size_t points) {
  HHV_THROW_UNLESS(points >= 1, "split_points = 0 must be >= 1");
  std::vector<double> s;
  if (points == 1) return {1.0};
  // rear first: the axles' drives are alike, and on a tie the lowest index wins, so the rear axle
  // drives alone where one axle suffices (as the thesis's CEV and IEV mostly do, §7.4)
  for (std::size_t i = points; i-- > 0;) s.push_back(static_cast<double>(i) / static_cast<double>(points - 1));
  return s;
}

AxlePoint EvPlant::axle(const ElectricMachine& m, const ElectricDriveParams& d, double wheel_speed,
                        double wheel_torque, bool allow_friction) const {
  AxlePoint a;
  const double n = static_cast<double>(d.machines);
  a.machine_speed = d.reduction_ratio * wheel_speed;
  if (a.machine_speed > m.speed_max()) return a;
  double t = wheel_to_machine_torque(wheel_torque / n, d.reduction_ratio, d.reduction_efficiency);
  if (t > m.max_torque(a.machine_speed)) return a;
  if (t < m.min_torque(a.machine_speed)) {
    if (!allow_friction) return a;
    t = m.min_torque(a.machine_speed);
  }
  a.machine_torque = t;
  const double p = m.electric_power(a.machine_speed, t);
  if (!(p < kInfinity)) return a;
  a.feasible = true;
  const double tw = machine_to_wheel_torque(t, d.reduction_ratio, d.reduction_efficiency);
  a.wheel_torque = n * tw;
  a.electric_power = n * p;
  a.machine_loss = n * m.loss_power(a.machine_speed, t);
  a.reducer_loss = n * (t * a.machine_speed - tw * wheel_speed);
  return a;
}

TractionPoint EvPlant::traction(std::size_t k, double rear_share) const {
  HHV_ASSERT(config_.kind != EvKind::Ihv);
  const EvStep& st = steps_[k];
  TractionPoint r;
  r.rear_share = rear_share;
  if (st.standstill) {
    r.feasible = true;
    r.battery_power = config_.auxiliary_power;
    return r;
  }
  const bool braking = st.wheel_torque < 0.0;
  // the machines take `regen` of the demand (1 while driving), the friction brakes the rest
  const auto at = [&](double regen) {
    TractionPoint t;
    t.rear_share = rear_share;
    const double tw = regen * st.wheel_torque;
    t.rear = axle(rear_.front(), config_.rear, st.wheel_speed, rear_share * tw, braking);
    t.front = axle(front_.front(), config_.front, st.wheel_speed, (1.0 - rear_share) * tw, braking);
    t.feasible = t.rear.feasible && t.front.feasible;
    t.brake_power = braking ? (t.rear.wheel_torque + t.front.wheel_torque - st.wheel_torque) * st.wheel_speed : 0.0;
    t.battery_power = t.rear.electric_power + t.front.electric_power + config_.auxiliary_power;
    return t;
  };
  r = at(1.0);
  if (!braking) return r;
  // regeneration within the battery's charge limit: the largest share of the demand it accepts
  const double p_min = -battery_.params().power_charge_max;
  if (r.feasible && r.battery_power < p_min) {
    double lo = 0.0, hi = 1.0;  // battery power falls as the regenerated share grows
    for (int i = 0; i < 60; ++i) {
      const double m = 0.5 * (lo + hi);
      (at(m).battery_power >= p_min ? lo : hi) = m;
    }
    r = at(lo);
  }
  // friction alone (machines idling) when regenerating would cost battery power
  const TractionPoint f = friction_braking(k);
  if (f.feasible && (!r.feasible || f.battery_power < r.battery_power)) r = f;
  return r;
}

TractionPoint EvPlant::friction_braking(std::size_t k) const {
  const EvStep& st = steps_[k];
  TractionPoint t;
  if (st.standstill || st.wheel_torque >= 0.0) return t;
  t.rear = axle(rear_.front(), config_.rear, st.wheel_speed, 0.0, true);
  t.front = axle(front_.front(), config_.front, st.wheel_speed, 0.0, true);
  t.feasible = t.rear.feasible && t.front.feasible;
  t.brake_power = (t.rear.wheel_torque + t.front.wheel_torque - st.wheel_torque) * st.wheel_speed;
  t.battery_power = t.rear.electric_power + t.front.electric_power + config_.auxiliary_power;
  return t;
}

TractionPoint EvPlant::best_traction(std::size_t k, const std::vector<double>& shares) const {
  TractionPoint best;
  best.battery_power = kInfinity;
  for (double s : shares) {
    const TractionPoint t = traction(k, s);
    if (t.feasible && (!best.feasible || t.battery_power < best.battery_power)) best = t;
  }
  return best;
}

double EvPlant::hydraulic_energy(double p) const {
  const double v = hpa_.oil_volume(p);
  return hpa_.energy(p) - lpa_.mean_pressure(0.0, v) * v;
}

double EvPlant::oil_volume_step_max() const {
  const double dt = steps_.empty() ? 1.0 : steps_.front().dt;
  const double chm_flow = chm_.displacement_per_rad() * chm_speeds_.back();
  return chm_flow * dt;
}

bool EvPlant::ihm_axle(double wheel_torque_per_unit, double dp, double omega, HydraulicUnitPoint& u,
                       double& wheel_out, double& gear_loss) const {
  const HpmParams& hp = config_.ihm;
  u = HydraulicUnitPoint{};
  u.speed = hp.gear_ratio * omega;
  if (u.speed > hp.speed_max) return false;
  double x = 0.0;
  if (wheel_torque_per_unit != 0.0) {
    const double t = wheel_to_machine_torque(wheel_torque_per_unit, hp.gear_ratio, hp.gear_efficiency);
    const HpmDisplacement d = ihm_.displacement_for_torque(t, dp, u.speed);
    if (d.saturated && t > 0.0) return false;  // motoring beyond the unit; braking: friction takes the rest
    x = d.x;
  }
  const HpmPoint p = ihm_.evaluate(x, dp, u.speed);
  u.displacement = x;
  u.torque = p.torque_shaft;
  u.flow = p.flow_from_hpa;
  u.loss = dp * p.flow_from_hpa - p.torque_shaft * u.speed;
  wheel_out = machine_to_wheel_torque(p.torque_shaft, hp.gear_ratio, hp.gear_efficiency);
  gear_loss = p.torque_shaft * u.speed - wheel_out * omega;
  return true;
}

double EvPlant::ihm_drive(const EvStep& st, double dp, int only_split, IhvPoint& r) const {
  const double n = static_cast<double>(config_.ihm_per_axle);
  const double tw = st.wheel_torque;
  const double w = st.wheel_speed;
  r.split = 0;
  if (st.standstill) return 0.0;
  // IHM split candidates (see the header); the one of least flow from the HPA wins.
  double best_flow = kInfinity;
  for (int split = 0; split < 3; ++split) {
    if (only_split >= 0 && split != only_split) continue;
    HydraulicUnitPoint f, rr;
    double wf = 0.0, wr = 0.0, lf = 0.0, lr = 0.0;
    bool ok = true;
    if (split == 0) {  // rear only: the front units idle (isolated, dragging)
      ok = ihm_axle(0.0, dp, w, f, wf, lf) && ihm_axle((tw - n * wf) / n, dp, w, rr, wr, lr);
    } else if (split == 1) {  // equal on both axles
      ok = ihm_axle(tw / (2.0 * n), dp, w, f, wf, lf) && ihm_axle(tw / (2.0 * n), dp, w, rr, wr, lr);
    } else {  // rear at full displacement, the front the rest
      const HpmParams& hp = config_.ihm;
      rr.speed = hp.gear_ratio * w;
      if (rr.speed > hp.speed_max || tw == 0.0) continue;
      const HpmPoint q = ihm_.evaluate(tw > 0.0 ? 1.0 : -1.0, dp, rr.speed);
      rr.displacement = tw > 0.0 ? 1.0 : -1.0;
      rr.torque = q.torque_shaft;
      rr.flow = q.flow_from_hpa;
      rr.loss = dp * q.flow_from_hpa - q.torque_shaft * rr.speed;
      wr = machine_to_wheel_torque(q.torque_shaft, hp.gear_ratio, hp.gear_efficiency);
      lr = q.torque_shaft * rr.speed - wr * w;
      if (std::abs(n * wr) >= std::abs(tw)) continue;  // the rear alone suffices: that is split 0
      ok = ihm_axle((tw - n * wr) / n, dp, w, f, wf, lf);
    }
    if (!ok) continue;
    const double flow = n * (f.flow + rr.flow);
    if (flow < best_flow) {
      best_flow = flow;
      r.split = split;
      r.ihm_front = f;
      r.ihm_rear = rr;
      r.ihm_wheel_torque = n * (wf + wr);
      r.ihm_gear_loss = n * (lf + lr);
    }
  }
  if (!(best_flow < kInfinity)) return kInfinity;
  // braking beyond the IHMs' pumping limit goes to the friction brakes; driving must be met
  if (tw < 0.0) {
    r.brake_power = std::max(0.0, (r.ihm_wheel_torque - tw) * w);
  } else if (r.ihm_wheel_torque < tw * (1.0 - 1e-9)) {
    return kInfinity;
  }
  return best_flow;
}

IhvPoint EvPlant::ihv_step_chm_off(std::size_t k, double p, const IhvChoice& choice) const {
  HHV_ASSERT(config_.kind == EvKind::Ihv);
  const EvStep& st = steps_[k];
  IhvPoint r;
  // The IHMs' flow moves ΔV = −q Δt, and q is evaluated at the Δp_eff of that ΔV: a fixed point
  // from the start-of-step Δp (each pass shrinks the error by about the flow's relative
  // sensitivity to Δp, ~1e-2).
  double dv = 0.0;
  double flow = kInfinity;
  for (int i = 0; i < 60; ++i) {
    IhvPoint t;
    const double dp = mean_pressure_difference(hpa_, lpa_, p, dv);
    if (!(dp > 0.0 && dp < kInfinity)) return IhvPoint{};  // ΔV beyond the accumulators (NaN too)
    flow = ihm_drive(st, dp, choice.split, t);
    if (!(flow < kInfinity)) return r;
    const double next = -flow * st.dt;
    r = t;
    const bool converged = std::abs(next - dv) <= 1e-15 + 1e-13 * std::abs(dv);
    dv = next;
    if (converged) break;
  }
  // the last pass's flow is the one evaluated at this ΔV's Δp_eff up to the tolerance above
  r.pressure_difference = mean_pressure_difference(hpa_, lpa_, p, dv);
  r.oil_volume_in = dv;
  r.pressure_next = hpa_.pressure_after_oil_flow(p, dv);
  if (!(r.pressure_next < kInfinity)) return IhvPoint{};
  r.chm = HydraulicUnitPoint{};
  r.battery_power = config_.auxiliary_power;
  r.feasible = true;
  return r;
}

double EvPlant::chm_drive(double q_from_hpa, double dp, int only_speed, IhvPoint& r) const {
  r.chm = HydraulicUnitPoint{};
  r.cem_torque = r.cem_speed = r.cem_loss = 0.0;
  if (q_from_hpa == 0.0) return 0.0;  // CHM valve closed, CEM off
  const ElectricMachine& cem = cem_.front();
  const ElectricDriveParams& cd = config_.cem;
  double best = kInfinity;
  for (std::size_t i = 0; i < chm_speeds_.size(); ++i) {
    if (only_speed >= 0 && static_cast<int>(i) != only_speed) continue;
    const double wc = chm_speeds_[i];
    const HpmDisplacement x = chm_.displacement_for_flow(q_from_hpa, dp, wc);
    if (x.saturated) continue;
    const HpmPoint hp = chm_.evaluate(x.x, dp, wc);
    const double t_cem = wheel_to_machine_torque(-hp.torque_shaft, cd.reduction_ratio, cd.reduction_efficiency);
    const double w_cem = cd.reduction_ratio * wc;
    const double pe = cem.electric_power(w_cem, t_cem);
    if (pe < best) {
      best = pe;
      r.chm.displacement = x.x;
      r.chm.speed = wc;
      r.chm.torque = hp.torque_shaft;
      r.chm.flow = hp.flow_from_hpa;
      r.chm.loss = dp * hp.flow_from_hpa - hp.torque_shaft * wc;
      r.cem_torque = t_cem;
      r.cem_speed = w_cem;
    }
  }
  if (best < kInfinity) r.cem_loss = best + r.chm.torque * r.chm.speed;  // electric in − mechanical into the CHM
  return best;
}

IhvPoint EvPlant::ihv_step(std::size_t k, double p, double dv, const IhvChoice& choice) const {
  const double p_next = hpa_.pressure_after_oil_flow(p, dv);
  if (!(p_next < kInfinity)) return IhvPoint{};
  return ihv_step_given(k, dv, p_next, mean_pressure_difference(hpa_, lpa_, p, dv), choice);
}

IhvPoint EvPlant::ihv_step_given(std::size_t k, double dv, double p_next, double dp, const IhvChoice& choice) const {
  HHV_ASSERT(config_.kind == EvKind::Ihv);
  const EvStep& st = steps_[k];
  IhvPoint best;
  if (!(dp > 0.0 && dp < kInfinity && p_next < kInfinity)) return best;  // ΔV beyond the accumulators
  // Every IHM split at this ΔV leads to the same next pressure; the one of least IHM flow leaves the
  // CHM the least flow into the HPA, which costs the CEM least (its power rises with that flow at
  // every CHM speed: more displacement, more torque), so it is the split of least battery power.
  // The CHM delivers the rest of the flow at the speed that costs the CEM least.
  best.oil_volume_in = dv;
  best.pressure_next = p_next;
  best.pressure_difference = dp;
  const double flow = ihm_drive(st, dp, choice.split, best);
  if (!(flow < kInfinity)) return best;
  const double pe = chm_drive(-(dv / st.dt + flow), dp, choice.chm_speed, best);
  if (!(pe < kInfinity)) return best;
  best.battery_power = pe + config_.auxiliary_power;
  best.feasible = true;
  return best;
}

}  // namespace hhv::plant
