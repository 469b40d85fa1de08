// The CEV/IEV and IHV DP problems of dp/problems/ev_problem.hpp.
#include "dp/problems/ev_problem.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace hhv::dp {

BatteryNodes::BatteryNodes(const BatteryPack& pack, const Axis& soc)
    : coulombic_efficiency(pack.module().coulombic_efficiency),
      capacity_As(pack.capacity_As()),
      power_discharge_max(pack.params().power_discharge_max),
      power_charge_max(pack.params().power_charge_max) {
  for (double s : soc.points()) {
    u_oc.push_back(pack.open_circuit_voltage(s));
    r_discharge.push_back(pack.resistance(s, false));
    r_charge.push_back(pack.resistance(s, true));
  }
}

namespace {

// The battery's part of a slab: cost and next SoC of every state for one battery power per
// (state, control), from the node tables on the grid or the pack off it.
template <class PowerOf>
void battery_slab(const BatteryPack& pack, const BatteryNodes& b, const Axis& soc_axis, double dt, const SlabView& v,
                  PowerOf power_of) {
  const std::size_t n_soc = soc_axis.size();
  const double soc_lo = soc_axis.points().front(), soc_hi = soc_axis.points().back();
  for (std::size_t c = 0; c < v.num_controls; ++c) {
    double* cost = v.cost_row(c);
    double* next = v.next_row(0, c);
    for (std::size_t s = 0; s < v.num_states; ++s) {
      const double soc = v.x[0][s];
      const double p = power_of(s, c);
      double u, rd, rc;
      if (v.on_grid) {
        const std::size_t i = (v.first_node + s) % n_soc;
        u = b.u_oc[i];
        rd = b.r_discharge[i];
        rc = b.r_charge[i];
      } else {
        u = pack.open_circuit_voltage(soc);
        rd = pack.resistance(soc, false);
        rc = pack.resistance(soc, true);
      }
      double dsoc = 0.0;
      battery_step(u, rd, rc, b.coulombic_efficiency, b.capacity_As, b.power_discharge_max, -b.power_charge_max, p,
                   dt, cost[s], dsoc);
      next[s] = keep_within_bounds(soc + dsoc, soc_lo, soc_hi, cost[s]);
    }
  }
}

}  // namespace

void EvProblemOptions::validate() const {
  HHV_THROW_UNLESS(soc_points >= 2, "soc_points = " + std::to_string(soc_points) + " must be >= 2");
  HHV_THROW_UNLESS(split_points >= 1, "split_points = " + std::to_string(split_points) + " must be >= 1");
}

EvProblem::EvProblem(const plant::EvPlant& plant, const EvProblemOptions& options) : plant_(plant), opt_(options) {
  opt_.validate();
  HHV_THROW_UNLESS(plant.kind() != EvKind::Ihv, "EvProblem: the IHV is IhvProblem's");
  const BatteryPackParams& bp = plant.battery().params();
  grid_ = StateGrid({Axis::uniform(bp.soc_min, bp.soc_max, opt_.soc_points)});
  shares_ = plant::EvPlant::split_grid(opt_.split_points);
  // the splits (or the best one), then friction braking alone (value −1)
  const std::size_t nc = (opt_.reduce_split ? 1 : shares_.size()) + 1;
  std::vector<double> values;
  for (std::size_t c = 0; c + 1 < nc; ++c) values.push_back(opt_.reduce_split ? 2.0 : shares_[c]);
  values.push_back(-1.0);
  controls_ = ControlGrid({values}, {"rear_share"});
  nodes_ = BatteryNodes(plant.battery(), grid_.axis(0));
  power_.assign(num_steps() * nc, kInf);
  for (std::size_t k = 0; k < num_steps(); ++k)
    for (std::size_t c = 0; c < nc; ++c) {
      const plant::TractionPoint t = traction(k, c);
      power_[k * nc + c] = t.feasible ? t.battery_power : kInf;
    }
}

plant::TractionPoint EvProblem::traction(std::size_t k, std::size_t c) const {
  if (c + 1 == controls_.size()) return plant_.friction_braking(k);
  return opt_.reduce_split ? plant_.best_traction(k, shares_) : plant_.traction(k, shares_[c]);
}

void EvProblem::evaluate(std::size_t k, const StepCache&, const SlabView& v) const {
  const double* pk = power_.data() + k * controls_.size();
  battery_slab(plant_.battery(), nodes_, grid_.axis(0), plant_.step(k).dt, v,
               [pk](std::size_t, std::size_t c) { return pk[c]; });
}

void IhvProblemOptions::validate() const {
  HHV_THROW_UNLESS(soc_points >= 2, "soc_points = " + std::to_string(soc_points) + " must be >= 2");
  HHV_THROW_UNLESS(pressure_points >= 2, "pressure_points = " + std::to_string(pressure_points) + " must be >= 2");
  HHV_THROW_UNLESS(oil_volume_points >= 3 && oil_volume_points % 2 == 1,
                   "oil_volume_points = " + std::to_string(oil_volume_points) + " must be odd and >= 3");
}

IhvProblem::IhvProblem(const plant::EvPlant& plant, const IhvProblemOptions& options) : plant_(plant), opt_(options) {
  opt_.validate();
  HHV_THROW_UNLESS(plant.kind() == EvKind::Ihv, "IhvProblem: the vehicle is not an IHV");
  const BatteryPackParams& bp = plant.battery().params();
  const AccumulatorParams& hp = plant.config().hpa;
  grid_ = StateGrid({Axis::uniform(bp.soc_min, bp.soc_max, opt_.soc_points),
                     Axis::uniform(hp.pressure_min, hp.pressure_max, opt_.pressure_points)});
  const std::size_t nl = opt_.oil_volume_points;
  const double dv_max = plant.oil_volume_step_max();
  std::vector<double> index;
  dv_.assign(kChmOffControls + nl, 0.0);
  for (std::size_t c = 0; c < kChmOffControls + nl; ++c) {
    index.push_back(static_cast<double>(c));
    if (c >= kChmOffControls)
      dv_[c] = dv_max * (2.0 * static_cast<double>(c - kChmOffControls) / static_cast<double>(nl - 1) - 1.0);
  }
  controls_ = ControlGrid({index}, {"hydraulic_control"});
  nodes_ = BatteryNodes(plant.battery(), grid_.axis(0));
  const std::size_t nc = kChmOffControls + nl, np = opt_.pressure_points, n = num_steps();
  power_.assign(n * np * nc, kInf);
  next_p_.assign(n * np * nc, kInf);
  const std::vector<double>& p_nodes = grid_.axis(1).points();
  // the accumulators' part of each (node, level), the same at every step
  std::vector<double> level_p_next(np * nc, kInf), level_dp(np * nc, 0.0);
  for (std::size_t i = 0; i < np; ++i)
    for (std::size_t c = kChmOffControls; c < nc; ++c) {
      level_p_next[i * nc + c] = plant.hpa().pressure_after_oil_flow(p_nodes[i], dv_[c]);
      level_dp[i * nc + c] = mean_pressure_difference(plant.hpa(), plant.lpa(), p_nodes[i], dv_[c]);
    }
  const int threads = opt_.threads > 0 ? opt_.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < np; ++i)
      for (std::size_t c = 0; c < nc; ++c) {
        const std::size_t j = i * nc + c;
        const plant::IhvPoint r =
            c < kChmOffControls
                ? step(k, p_nodes[i], c)
                : (level_p_next[j] < kInf ? plant.ihv_step_given(k, dv_[c], level_p_next[j], level_dp[j]) : plant::IhvPoint{});
        if (!r.feasible) continue;
        power_[(k * np + i) * nc + c] = r.battery_power;
        next_p_[(k * np + i) * nc + c] = r.pressure_next;
      }
}

plant::IhvPoint IhvProblem::step(std::size_t k, double p, std::size_t c) const {
  return c < kChmOffControls ? plant_.ihv_step_chm_off(k, p, plant::IhvChoice{static_cast<int>(c), -1})
                             : plant_.ihv_step(k, p, dv_[c]);
}

void IhvProblem::evaluate(std::size_t k, const StepCache&, const SlabView& v) const {
  const std::size_t nc = controls_.size(), np = opt_.pressure_points, n_soc = opt_.soc_points;
  const double dt = plant_.step(k).dt;
  const double p_lo = grid_.axis(1).points().front(), p_hi = grid_.axis(1).points().back();
  if (v.on_grid) {
    // Row segments of one pressure node: P_b and P' are constant along each, the SoC nodes
    // consecutive, so the battery loop runs over contiguous tables without a division per point.
    const double* pk = power_.data() + k * np * nc;
    const double* nk = next_p_.data() + k * np * nc;
    const std::vector<double>& soc_nodes = grid_.axis(0).points();
    const double soc_lo = soc_nodes.front(), soc_hi = soc_nodes.back();
    const BatteryNodes& b = nodes_;
    for (std::size_t s0 = 0; s0 < v.num_states;) {
      const std::size_t node = v.first_node + s0;
      const std::size_t ip = node / n_soc, is0 = node % n_soc;
      const std::size_t len = std::min(v.num_states - s0, n_soc - is0);
      const double* u = b.u_oc.data() + is0;
      const double* soc = soc_nodes.data() + is0;
      for (std::size_t c = 0; c < nc; ++c) {
        const double p = pk[ip * nc + c];
        const bool charging = p < 0.0;
        const double* r = (charging ? b.r_charge.data() : b.r_discharge.data()) + is0;
        const double eta = charging ? b.coulombic_efficiency : 1.0;
        double penalty = 0.0;
        const double p_next = keep_within_bounds(nk[ip * nc + c], p_lo, p_hi, penalty);
        double* cost = v.cost_row(c) + s0;
        double* next_soc = v.next_row(0, c) + s0;
        double* next_p = v.next_row(1, c) + s0;
        if (!(p <= b.power_discharge_max && p >= -b.power_charge_max) || !(penalty < kInf)) {
          for (std::size_t j = 0; j < len; ++j) cost[j] = kInf;
          continue;
        }
        const double ke = eta * dt, kq = eta * dt / b.capacity_As;
        for (std::size_t j = 0; j < len; ++j) {
          const double disc = u[j] * u[j] - 4.0 * r[j] * p;
          const double i = 2.0 * p / (u[j] + std::sqrt(disc));  // battery_current(); NaN when disc < 0
          double c_j = ke * u[j] * i + penalty;
          const double x = soc[j] - kq * i;
          next_soc[j] = x < soc_lo || x > soc_hi ? keep_within_bounds(x, soc_lo, soc_hi, c_j) : x;
          cost[j] = disc >= 0.0 ? c_j : kInf;
          next_p[j] = p_next;
        }
      }
      s0 += len;
    }
    return;
  }
  // off the grid (the forward pass, one point): the plant at the actual pressure
  HHV_ASSERT(v.num_states == 1 && v.scratch.size() >= nc);
  const double p = v.x[1][0];
  double* power = v.scratch.data();
  for (std::size_t c = 0; c < nc; ++c) {
    const plant::IhvPoint r = step(k, p, c);
    power[c] = r.feasible ? r.battery_power : kInf;
    v.next_row(1, c)[0] = r.feasible ? r.pressure_next : p;
  }
  battery_slab(plant_.battery(), nodes_, grid_.axis(0), dt, v, [power](std::size_t, std::size_t c) { return power[c]; });
  for (std::size_t c = 0; c < nc; ++c) v.next_row(1, c)[0] = keep_within_bounds(v.next_row(1, c)[0], p_lo, p_hi, v.cost_row(c)[0]);
}

}  // namespace hhv::dp
