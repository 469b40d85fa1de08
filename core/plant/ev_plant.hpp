// The electric benchmarks and the in-wheel electric–hydraulic hybrid of thesis ch. 7: the step
// physics of the CEV, the IEV and the IHV over a driving cycle, shared by their DP problems
// (dp/problems/ev_problem.hpp) and by the replay that reports a run's signals and energy audit.
//
// One step k of Δt from v_k to v_k+1 (SI throughout):
//   demand     v̄ = (v_k + v_k+1)/2, a = (v_k+1 − v_k)/Δt, ω_w = v̄/R_w,
//              F = M_eff a + F_road(v̄) (eq 2.2 with the body of the config), M_eff = M + J_wheels/R_w²,
//              T_w = F R_w at the wheels; so Σ F v̄ Δt is exactly ΔKE + road-load work.
//              Standstill (both ends below 0.01 km/h): no demand, every machine idle.
//   machines   eq (7.1), (7.3): ElectricMachine::electric_power(ω_m, T_m) (+ drawn), T_m the wheel
//              torque through the reducer (ratio i, efficiency η: convention of core/vehicle.hpp).
//   CEV, IEV   eq (7.8)–(7.11): the rear axle takes the share s of T_w, the front 1 − s, each axle's
//              machines (1 central, or 2 in-wheel) equally. Braking beyond a machine's generating
//              limit is the friction brakes' (regeneration first, within the limits); a split that
//              would make braking cost battery power (P > 0 while T_w < 0) brakes by friction alone.
//              Battery power P_b = Σ P_m + P_aux.
//   IHV        eq (7.12)–(7.13): the wheels are driven only by the in-wheel HPMs (IHM, gear i_h),
//              from the HPA; the battery reaches the HPA only through the CEM driving the central
//              HPM (CHM). The step's control is the HPA's net oil volume change ΔV (the DP's
//              hydraulic control): it fixes the next pressure P' (polytropic, eq 2.16) and the step's
//              exact mean working pressure Δp_eff = ∫Δp dV/ΔV (core/accumulator.hpp), at which every
//              unit's torque and flow are evaluated, so Σ Δp_eff q Δt = ΔE_HPA − W_LPA exactly and
//              the hydraulics create no energy. The IHMs meet T_w at Δp_eff (motoring) or
//              regenerate up to their pumping limit, the friction brakes taking the rest (hydraulic
//              regeneration first, §7.3); the CHM delivers the rest of the flow,
//              q_CHM = ΔV/Δt + Σ q_IHM (+ into the HPA), at the CHM speed that minimizes the CEM's
//              electric power (an exact minimum over the speed grid). The IHM split is the
//              candidate of least HPA flow among: rear only, equal on both axles, rear at full
//              displacement with the front taking the rest (the HPM's efficiency grows with |x|, so
//              concentrating the torque is what pays); at a given ΔV the least IHM flow leaves the
//              CHM the least flow into the HPA, the least CEM power. With the CHM off the IHMs' flow
//              alone sets ΔV, so there the split changes the next pressure (the DP keeps all three).
//
// The IHV's minimum over the CHM speeds and the IHM split is exact for the DP: at a given
// (P, ΔV) neither changes the next pressure, and the battery's cost and next SoC are monotone in
// P_b (tests/dp/ev_problem_test.cpp checks the optimum against the full control set).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/accumulator.hpp"
#include "core/battery.hpp"
#include "core/drive_cycle.hpp"
#include "core/electric_machine.hpp"
#include "core/ev_config.hpp"
#include "core/hpm.hpp"

namespace hhv::plant {

/// The demand of one step (see the header comment).
struct EvStep {
  double dt = 1.0;
  double speed_start = 0.0, speed_end = 0.0;  ///< m/s
  double speed_mean = 0.0;                    ///< m/s
  double accel = 0.0;                         ///< m/s²
  double wheel_speed = 0.0;                   ///< rad/s
  double wheel_torque = 0.0;                  ///< N·m, total at the wheels, + drives
  double kinetic_work = 0.0;                  ///< J, M_eff a v̄ Δt = ΔKE of the step
  double road_load_work = 0.0;                ///< J, F_road(v̄) v̄ Δt
  bool standstill = false;
};

/// One axle's drive at one operating point.
struct AxlePoint {
  bool feasible = false;
  double machine_speed = 0.0;   ///< rad/s
  double machine_torque = 0.0;  ///< N·m per machine
  double wheel_torque = 0.0;    ///< N·m, the axle's machines' torque at its wheels
  double electric_power = 0.0;  ///< W, all the axle's machines (+ drawn)
  double machine_loss = 0.0;    ///< W ≥ 0
  double reducer_loss = 0.0;    ///< W ≥ 0
};

/// A CEV or IEV step at one split.
struct TractionPoint {
  bool feasible = false;
  double rear_share = 0.0;
  AxlePoint front, rear;
  double brake_power = 0.0;    ///< W ≥ 0, absorbed by the friction brakes
  double battery_power = 0.0;  ///< W, P_b at the battery's terminals (+ discharge)
};

/// One hydraulic unit (IHM or CHM) at the step's mean working pressure.
struct HydraulicUnitPoint {
  double displacement = 0.0;  ///< x ∈ [−1, 1]
  double speed = 0.0;         ///< rad/s
  double torque = 0.0;        ///< N·m on its shaft
  double flow = 0.0;          ///< m³/s from the HPA (+ discharges it)
  double loss = 0.0;          ///< W ≥ 0, Δp_eff q − T ω
};

/// An IHV step at one (HPA pressure, net oil volume).
struct IhvPoint {
  bool feasible = false;
  double oil_volume_in = 0.0;       ///< m³, net ΔV into the HPA over the step
  double pressure_next = 0.0;       ///< Pa
  double pressure_difference = 0.0; ///< Pa, Δp_eff of the step
  int split = 0;                    ///< 0 rear only, 1 equal, 2 rear full + front rest
  HydraulicUnitPoint ihm_front, ihm_rear;  ///< per unit (2 per axle)
  double ihm_wheel_torque = 0.0;    ///< N·m, all IHMs at the wheels
  double ihm_gear_loss = 0.0;       ///< W ≥ 0
  HydraulicUnitPoint chm;
  double cem_torque = 0.0, cem_speed = 0.0;
  double cem_loss = 0.0;            ///< W ≥ 0 (CEM and its coupling to the CHM)
  double brake_power = 0.0;         ///< W ≥ 0
  double battery_power = 0.0;       ///< W, P_b (+ discharge)
};

/// The IHV's inner choices: −1 lets the plant take the least battery power (the DP's reduction); a
/// value fixes the IHM split candidate (0, 1, 2) or the CHM speed (index into chm_speed_grid()), as
/// the full control set of the reduction tests does.
struct IhvChoice {
  int split = -1;
  int chm_speed = -1;
};

class EvPlant {
 public:
  /// @throws InputError for a bad config or a machine/battery map that cannot be found.
  EvPlant(const EvConfig& config, const DriveCycle& cycle, const std::filesystem::path& data_dir = {});

  const EvConfig& config() const { return config_; }
  EvKind kind() const { return config_.kind; }
  std::size_t num_steps() const { return steps_.size(); }
  const EvStep& step(std::size_t k) const { return steps_[k]; }
  const BatteryPack& battery() const { return battery_; }
  double effective_mass() const { return effective_mass_; }
  /// m/s at sample k (k = 0 … num_steps()).
  double cycle_speed(std::size_t k) const { return speeds_[k]; }

  // ---- CEV and IEV ----------------------------------------------------------------------------
  /// The rear-share grid of the split (s from 1 down to 0, `points` values).
  static std::vector<double> split_grid(std::size_t points);
  TractionPoint traction(std::size_t k, double rear_share) const;
  /// A braking step on the friction brakes alone, the machines idling (infeasible while driving):
  /// what a full battery needs.
  TractionPoint friction_braking(std::size_t k) const;
  /// The split of least battery power among `shares` (lowest index on a tie); infeasible if none is.
  TractionPoint best_traction(std::size_t k, const std::vector<double>& shares) const;

  // ---- IHV --------------------------------------------------------------------------------------
  const Accumulator& hpa() const { return hpa_; }
  const LowPressureAccumulator& lpa() const { return lpa_; }
  /// J, the accumulator pair's stored energy relative to the HPA's pre-charge state: E_HPA(P) minus
  /// the LPA gas's work ∫P_LPA dV (so a step changes it by exactly ∫Δp dV).
  double hydraulic_energy(double p) const;
  /// m³, the largest |ΔV| of the oil-volume control: the CHM's full flow (full displacement at its
  /// top speed) over Δt.
  double oil_volume_step_max() const;
  /// The IHV's step from HPA pressure p with net oil volume dv into the HPA (see the header).
  IhvPoint ihv_step(std::size_t k, double p, double dv, const IhvChoice& choice = {}) const;
  /// The same with the accumulators' part of the step given: P' and Δp_eff of (p, dv), which do
  /// not depend on the step (the DP computes them once per pressure node and level).
  IhvPoint ihv_step_given(std::size_t k, double dv, double p_next, double dp, const IhvChoice& choice = {}) const;
  /// The IHV's step with the CHM off (valve closed, CEM at rest): the IHMs alone move the oil,
  /// ΔV = −Σ q_IHM Δt at that ΔV's own Δp_eff (a fixed point).
  IhvPoint ihv_step_chm_off(std::size_t k, double p, const IhvChoice& choice = {}) const;
  /// The CHM speeds searched by the inner minimization (rad/s).
  const std::vector<double>& chm_speed_grid() const { return chm_speeds_; }

 private:
  AxlePoint axle(const ElectricMachine& m, const ElectricDriveParams& d, double wheel_speed,
                 double wheel_torque, bool allow_friction) const;
  /// The IHMs' part of an IHV step at working pressure dp: fills r's IHM fields and brake power,
  /// returns their total flow from the HPA (+inf when the demand cannot be met).
  double ihm_drive(const EvStep& st, double dp, int only_split, IhvPoint& r) const;
  /// The CHM's part: flow q_from_hpa at working pressure dp at the CHM speed (or only the speed
  /// index given) of least CEM power; fills r's CHM and CEM fields, returns that power (+inf if none).
  double chm_drive(double q_from_hpa, double dp, int only_speed, IhvPoint& r) const;
  bool ihm_axle(double wheel_torque_per_unit, double dp, double omega, HydraulicUnitPoint& u, double& wheel_out,
                double& gear_loss) const;

  EvConfig config_;
  std::vector<EvStep> steps_;
  std::vector<double> speeds_;
  BatteryPack battery_;
  double effective_mass_ = 0.0;
  std::vector<ElectricMachine> front_, rear_;  // one each (CEV, IEV); empty for the IHV
  std::vector<ElectricMachine> cem_;           // IHV
  Hpm ihm_, chm_;
  Accumulator hpa_;
  LowPressureAccumulator lpa_;
  std::vector<double> chm_speeds_;
};

}  // namespace hhv::plant
