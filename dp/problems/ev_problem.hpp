// The DP problems of thesis ch. 7 on the generic engine: the CEV and the IEV (state SoC, controls
// the front/rear torque split, eq 7.8–7.11) and the IHV (states SoC × HPA pressure, controls the
// IHM split, the CHM's flow and speed, eq 7.12–7.13). Stage cost: the battery's chemical energy
// U_oc I Δt of the step (eq 7.4); next SoC by eq (7.2). All physics is core/plant/ev_plant.hpp's.
//
// Reductions (each an exact minimum, checked against the full control set in
// tests/dp/ev_problem_test.cpp):
//  - CEV/IEV: the split changes the step only through the battery power P_b, and both the stage
//    cost and the next SoC are monotone in P_b, so the split of least P_b (per step, for every
//    SoC) is optimal: the reduced problem has one control, besides friction braking alone (the
//    machines idling), which a full battery needs: without it every braking step from the top SoC
//    node would leave the grid. `reduce_split = false` keeps the split grid as the DP's control.
//  - IHV: the control is the HPA's net oil volume change ΔV over the step (uniform levels in
//    ±oil_volume_step_max), or "CHM off", where the IHMs alone move the oil, once per IHM split
//    candidate (the split then changes the next pressure, so it stays a control). At a node
//    pressure and a ΔV the next pressure is fixed; the IHM split and the CHM speed only change P_b,
//    and the plant takes the least (EvPlant::ihv_step). These per-node values are tabulated per step
//    before the backward pass (OpenMP over steps: no value depends on the thread count), so the hot
//    loop is the battery's square root and the bilinear lookup of J.
//
// State bounds: a next SoC or HPA pressure beyond its physical bound (the grid's edge) is kept on
// the bound at a cost of kBoundPenalty per unit of violation relative to the range, instead of +inf.
// With +inf, the interpolation of J between a feasible node and an infeasible one is +inf, so an
// infeasible corner (empty HPA and flat battery while driving) would creep one node per step into
// the grid until nothing is feasible; the 2-D engine has no boundary line to prevent it
// (dp/solver.hpp: kLine is 1-D only). The penalty dwarfs any cycle's energy, so an optimal run uses
// it only where no run within the bounds exists, and controllers/ev_run.hpp reports such a run as
// infeasible at the step it leaves the bounds: the penalty never enters a reported figure.
//
// Battery on the SoC nodes: U_oc and R are tabulated per node; off the grid (the forward pass) the
// pack is evaluated directly, with the same formula (battery_step).
#pragma once

#include <cstddef>
#include <vector>

#include "core/battery.hpp"
#include "core/plant/ev_plant.hpp"
#include "dp/grid.hpp"
#include "dp/problem.hpp"

namespace hhv::dp {

/// J per unit of relative bound violation (see the header).
inline constexpr double kBoundPenalty = 1e12;

/// x kept within [lo, hi], adding the penalty of the violation to cost (see the header).
[[gnu::always_inline]] inline double keep_within_bounds(double x, double lo, double hi, double& cost) {
  if (x < lo) {
    cost += kBoundPenalty * (lo - x) / (hi - lo);
    return lo;
  }
  if (x > hi) {
    cost += kBoundPenalty * (x - hi) / (hi - lo);
    return hi;
  }
  return x;
}

/// Battery tables on the SoC nodes (the hot loop's form of BatteryPack).
struct BatteryNodes {
  std::vector<double> u_oc, r_discharge, r_charge;
  double coulombic_efficiency = 1.0;
  double capacity_As = 1.0;
  double power_discharge_max = 0.0, power_charge_max = 0.0;
  BatteryNodes() = default;
  BatteryNodes(const BatteryPack& pack, const Axis& soc);
};

/// The chemical energy (J) and the SoC change of a step of terminal power p (W) and length dt at
/// open-circuit voltage u and resistances r_dis / r_chg: BatteryPack::evaluate() on node tables
/// (eq 7.2, battery_current()); cost +inf when infeasible.
[[gnu::always_inline]] inline void battery_step(double u, double r_dis, double r_chg, double eta_c, double q_As,
                                                double p_max, double p_min, double p, double dt, double& cost,
                                                double& dsoc) {
  const bool charging = p < 0.0;
  double i = 0.0;
  if (!(p <= p_max && p >= p_min) || !battery_current(u, charging ? r_chg : r_dis, p, i)) {
    cost = kInf;
    dsoc = 0.0;
    return;
  }
  const double eta = charging ? eta_c : 1.0;
  cost = eta * u * i * dt;
  dsoc = -eta * i / q_As * dt;
}

struct EvProblemOptions {
  std::size_t soc_points = 201;  ///< SoC grid nodes on [soc_min, soc_max]
  std::size_t split_points = 21; ///< rear-share points on [0, 1]
  bool reduce_split = true;      ///< one split control: the split of least battery power
  void validate() const;
};

/// CEV and IEV: state SoC.
class EvProblem {
 public:
  struct StepCache {
    std::size_t k = 0;
  };
  EvProblem(const plant::EvPlant& plant, const EvProblemOptions& options);
  std::size_t num_steps() const { return plant_.num_steps(); }
  const StateGrid& state_grid() const { return grid_; }
  const ControlGrid& control_grid() const { return controls_; }
  void prepare_step(std::size_t k, StepCache& c) const { c.k = k; }
  void evaluate(std::size_t k, const StepCache& c, const SlabView& slab) const;
  /// The plant's operating point of control combination c at step k.
  plant::TractionPoint traction(std::size_t k, std::size_t c) const;
  const plant::EvPlant& plant() const { return plant_; }

 private:
  const plant::EvPlant& plant_;
  EvProblemOptions opt_;
  std::vector<double> shares_;
  StateGrid grid_;
  ControlGrid controls_;
  BatteryNodes nodes_;
  std::vector<double> power_;  // steps × controls: P_b (+inf infeasible)
};

struct IhvProblemOptions {
  std::size_t soc_points = 101;       ///< SoC nodes on [soc_min, soc_max]
  std::size_t pressure_points = 101;  ///< HPA pressure nodes on [pressure_min, pressure_max]
  std::size_t oil_volume_points = 41; ///< ΔV levels (odd: one is 0), besides the 3 "CHM off" ones
  int threads = 0;                    ///< for the tabulation; 0 = OpenMP default
  void validate() const;
};

/// IHV: states SoC × HPA pressure (SoC the first, fastest axis).
class IhvProblem {
 public:
  struct StepCache {
    std::size_t k = 0;
  };
  IhvProblem(const plant::EvPlant& plant, const IhvProblemOptions& options);
  std::size_t num_steps() const { return plant_.num_steps(); }
  const StateGrid& state_grid() const { return grid_; }
  const ControlGrid& control_grid() const { return controls_; }
  void prepare_step(std::size_t k, StepCache& c) const { c.k = k; }
  void evaluate(std::size_t k, const StepCache& c, const SlabView& slab) const;
  /// Doubles of scratch per thread: the battery powers of one off-grid point.
  std::size_t scratch_size(std::size_t) const { return controls_.size(); }
  /// Controls 0, 1, 2: CHM off with IHM split candidate c; then the ΔV levels.
  static constexpr std::size_t kChmOffControls = 3;
  /// The plant's step of control c from pressure p at step k.
  plant::IhvPoint step(std::size_t k, double p, std::size_t c) const;
  /// m³, the ΔV of control c ≥ kChmOffControls.
  double oil_volume(std::size_t c) const { return dv_[c]; }
  const plant::EvPlant& plant() const { return plant_; }

 private:
  const plant::EvPlant& plant_;
  IhvProblemOptions opt_;
  StateGrid grid_;
  ControlGrid controls_;
  BatteryNodes nodes_;
  std::vector<double> dv_;          // per control (index 0 unused)
  std::vector<double> power_;       // steps × pressure nodes × controls: P_b
  std::vector<double> next_p_;      // steps × pressure nodes × controls: P'
};

static_assert(DpProblem<EvProblem>);
static_assert(DpProblem<IhvProblem>);

}  // namespace hhv::dp
