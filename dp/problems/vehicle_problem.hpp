// The DP problems of thesis §3.2 for the PHHV and for the original truck it was refitted from,
// eq (3.1)–(3.5), Fig. 3.1–3.2: minimum fuel over a drive cycle.
//
// PHHV (VehicleKind::Phhv): state HPA pressure P ∈ [P_min, P_max] (eq 3.5); controls HPM
// displacement fraction x ∈ [−1, 1] (grid) and AMT gear 1…n. Original (VehicleKind::Original):
// the same engine and AMT with no hydraulics; control gear only (x ≡ 0), and a dummy 2-node state
// that never moves, so both vehicles run through the same engine and model code. Optionally
// (gear_state) the original's state is the engaged gear and a gear change costs a shift penalty.
//
// Per step k (cycle step: mean speed v, acceleration a, length Δt):
//   wheel demand   T_w = (δ M a + F_L(v)) R_w,  eq (2.1)–(2.2). δ = rotational_inertia_factor()
//                  of core/vehicle.hpp for the gear, with the HPM inertia while its clutch is
//                  engaged and the engine inertia only while the engine clutch is closed: four
//                  demands per gear, T_w,closed (engine coupled) and T_w,open (engine declutched),
//                  each with the HPM clutch closed (x ≠ 0) and open (x = 0).
//   speeds         ω_d = i_f v / R_w (driveshaft), ω_h = i_h ω_d (HPM; clutch open above
//                  hpm.speed_max → T_h = 0, no flow, only x = 0 allowed), ω_e = i_g ω_d.
//   HPM clutch     closed only while the HPM works (x ≠ 0): at x = 0 (valve closed) it is open, as in
//                  the engine driving mode of Table 4.1, so an idle HPM costs neither its drag nor
//                  its inertia (δ without it) and leaks no oil (hpm.isolate_at_zero_displacement
//                  does not apply here). Closing the clutch costs nothing in this quasi-static
//                  model (no synchronization loss), so the optimum may switch between x = 0 and a
//                  small x from step to step.
//   HPM            T_h, q_hpa from core Hpm at Δp = P − P_LPA(P) (eq 2.14–2.15 with the loss model,
//                  volumetric efficiency included in q_hpa); at the wheel through i_h i_f with the
//                  HPM-gear and final-drive efficiencies (convention of core/vehicle.hpp).
//   next state     P' from the oil volume ΔV = −q_hpa Δt through the polytropic HPA (eq 2.16).
//   engine         two options, the cheaper wins (ties: engine off):
//                   (a) clutch closed in gear g: T_e = the rest of the demand through i_g i_f with
//                       efficiencies. ω_e ≤ max speed; below idle speed the clutch slips and the
//                       engine runs at idle (launch), delivering T_e ≥ 0 only. T_e ≤ T_max(ω_e);
//                       below T_drag(ω_e) the engine motors at T_drag (fuel cut) and the
//                       mechanical brakes take the rest. Fuel ṁ_f(ω_e, T_e) (core EngineModel).
//                   (b) engine declutched: possible when the HPM (or nothing) covers the demand,
//                       T_w,open − T_hw ≤ 0, the brakes taking any excess. Fuel 0 with
//                       EngineStopPolicy::StartStop (PHHV default: the thesis's strategy stops
//                       the engine while the HPM drives alone), idle fuel with ::Idle (original
//                       vehicle default: idling at standstill and while declutched).
//   stage cost     fuel mass ṁ_f Δt (kg), eq (3.1); +inf where eq (3.5) is violated.
//   standstill     a step whose both ends are below 0.01 km/h: demand 0, HPM valve closed (x = 0
//                  only), engine by the stop policy.
// Every step is classified as in Fig. 3.2 (DriveMode).
//
// Structure exploited in evaluate(): per-step invariants in prepare_step() (wheel demands, speeds,
// engine limits and the fuel row ṁ_f(ω_e, ·) of every gear, tabulated on the engine map's own
// torque axis so the lookup is exactly the map's bilinear value); per slab the HPM operating point
// of every state at x = ±1, ±½ (the loss model is linear in x on each side of 0 at fixed Δp, ω, so
// every displacement follows exactly from these four); the HPM side and the next pressure once per
// displacement (next_state_controls() = 1), the engine side per gear; the HPA's P(V_oil) as a fine
// uniform table built once (relative error < 1e-8). No allocation, exception or virtual call.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/accumulator.hpp"
#include "core/drive_cycle.hpp"
#include "core/engine.hpp"
#include "core/hpm.hpp"
#include "core/vehicle_config.hpp"
#include "dp/grid.hpp"
#include "dp/problem.hpp"

namespace hhv::dp {

/// What the engine does while declutched (HPM driving alone, braking declutched, standstill).
enum class EngineStopPolicy {
  StartStop,  ///< engine off: no fuel
  Idle,       ///< engine idling: idle fuel rate
};

/// Operating modes of Fig. 3.2 (b), plus standstill.
enum class DriveMode : int {
  Standstill = 0,
  HpmOnly = 1,
  EngineOnly = 2,
  Hybrid = 3,
  EngineCharging = 4,
  RegenerativeBraking = 5,
  MechanicalBraking = 6,
};
inline constexpr int kDriveModeCount = 7;
/// "standstill", "hpm_only", "engine_only", "hybrid", "engine_charging", "regenerative_braking",
/// "mechanical_braking".
const char* to_string(DriveMode m);

struct VehicleProblemOptions {
  std::optional<double> pressure_min;  ///< Pa; default hpa.pressure_min (17 MPa)
  std::optional<double> pressure_max;  ///< Pa; default hpa.pressure_max (40 MPa)
  std::size_t pressure_points = 231;   ///< state grid (PHHV); >= 2
  std::size_t displacement_points = 101;  ///< displacement grid on [−1, 1] (PHHV); >= 2
  /// Default: StartStop for the PHHV, Idle for the original vehicle.
  std::optional<EngineStopPolicy> engine_stop;
  std::size_t pressure_table_points = 8192;  ///< P(V_oil) table; >= 16
  /// Off (default): a step beyond the powertrain's capability makes the problem infeasible.
  /// On: a step beyond what the engine alone can deliver in its best gear gets the acceleration the
  /// engine at full load gives (negative beyond the vehicle's top speed): the vehicle falls behind
  /// the trace there, as a driver flooring the pedal would. Engine alone, so that a PHHV and its
  /// original vehicle follow the same capped trace. capped_steps() lists them.
  bool cap_demand = false;
  /// Original vehicle only: the engaged gear becomes the state (nodes 1…n) and the control the gear
  /// for the step, so that a change can cost shift_penalty (kg of fuel per gear change; it stands
  /// for the shift's torque interruption and wear, which the quasi-static model does not see).
  bool gear_state = false;
  double shift_penalty = 0.5e-3;  ///< kg per shift; default 0.5 g ≈ 2 s of idling at 0.25 g/s
  /// @throws InputError naming the option and the rule.
  void validate() const;
};

/// Everything about one (step, pressure, displacement, gear) point, from the core models directly
/// (the scalar reference the vectorized evaluate() is tested against; signals() use it).
struct OperatingPoint {
  bool feasible = false;
  const char* reason = "";       ///< why infeasible
  double cost = kInf;            ///< kg
  double speed = 0, accel = 0;   ///< m/s, m/s²
  double wheel_torque = 0;       ///< N·m, demand (with the δ of the engine state chosen)
  double delta = 1;              ///< rotational inertia factor used
  double engine_speed = 0;       ///< rad/s (0 when off)
  double engine_torque = 0;      ///< N·m at the flywheel
  bool engine_coupled = false;   ///< engine clutch closed (or slipping) and running
  bool engine_running = false;
  double fuel_rate = 0;          ///< kg/s
  double hpm_displacement = 0;   ///< −1…1
  double hpm_speed = 0;          ///< rad/s
  double hpm_torque = 0;         ///< N·m at the HPM shaft
  double hpm_wheel_torque = 0;   ///< N·m at the wheels
  double hpm_flow = 0;           ///< m³/s out of the HPA
  double hpm_efficiency = 0;     ///< overall η of the HPM
  bool hpm_engaged = false;      ///< HPM clutch closed
  double engine_wheel_torque = 0;  ///< N·m at the wheels
  double brake_torque = 0;       ///< N·m at the wheels, mechanical brakes (>= 0)
  double pressure = 0, pressure_next = 0, pressure_difference = 0;  ///< Pa
  int gear = 1;                  ///< 1-based
  DriveMode mode = DriveMode::Standstill;
};

class VehicleProblem {
 public:
  static constexpr std::size_t kMaxGears = 8;
  static constexpr std::size_t kMaxFuelPoints = 256;

  struct StepCache {
    double dt = 1, v = 0, a = 0, w_d = 0, w_h = 0;
    bool standstill = true, hpm_engaged = false;
    double off_cost = 0;                       // kg, option (b)
    double idle_fuel_cost = 0;                 // kg, engine idling over the step
    double tw_closed[kMaxGears] = {}, tw_open[kMaxGears] = {};        // HPM clutch closed (x ≠ 0)
    double tw_closed_x0[kMaxGears] = {}, tw_open_x0[kMaxGears] = {};  // HPM clutch open (x = 0)
    double to_engine_pos[kMaxGears] = {}, to_engine_neg[kMaxGears] = {};
    double we[kMaxGears] = {}, tmax[kMaxGears] = {}, tdrag[kMaxGears] = {};
    bool gear_ok[kMaxGears] = {}, slip[kMaxGears] = {};
    double fuel_inv_dT[kMaxGears] = {};
    double fuel_row[kMaxGears][kMaxFuelPoints] = {};  // kg per step at torque j·dT
    double hpm_to_wheel_pos = 0, hpm_to_wheel_neg = 0;
  };

  /// prepare_step() of every step and the capped accelerations, computed once. They depend on the
  /// cycle, the options and every vehicle parameter except the HPA's and the LPA's (key), so the
  /// points of an accumulator sweep share one table per cycle (design/evaluate.cpp) instead of
  /// recomputing the engine's fuel rows on every pass of every solve. ~16 kB per step.
  struct StepTable {
    std::string key;               ///< step_table_key() it was built for
    std::vector<CycleStep> steps;  ///< the cycle's
    std::vector<double> accel;
    std::vector<std::size_t> capped;
    std::vector<StepCache> caches;
  };
  /// What a StepTable depends on besides the cycle: the vehicle without its accumulators, and the
  /// options that change prepare_step().
  static std::string step_table_key(const VehicleConfig& vehicle, const VehicleProblemOptions& options);

  /// @throws InputError for invalid options, a cycle of < 2 samples or a vehicle with > kMaxGears.
  /// With `table` (from make_step_table() of a problem with the same key and cycle; std::invalid_argument
  /// otherwise) prepare_step() copies its entries: the results are bitwise those without it.
  VehicleProblem(const VehicleConfig& vehicle, const DriveCycle& cycle, VehicleProblemOptions options = {},
                 std::shared_ptr<const StepTable> table = nullptr);
  /// This problem's StepTable (the one it was given, or a new one).
  std::shared_ptr<const StepTable> make_step_table() const;

  std::size_t num_steps() const { return steps_.size(); }
  const StateGrid& state_grid() const { return grid_; }
  const ControlGrid& control_grid() const { return controls_; }
  void prepare_step(std::size_t k, StepCache& cache) const;
  void evaluate(std::size_t k, const StepCache& cache, const SlabView& slab) const;
  std::size_t scratch_size(std::size_t slab_states) const { return 10 * slab_states; }
  /// The pressure moves with the displacement only; a gear state moves with the gear.
  std::size_t next_state_controls() const { return gear_state_ ? 2 : 1; }
  bool gear_state() const { return gear_state_; }
  std::vector<std::string> signal_names() const;
  std::vector<std::string> signal_units() const;
  void signals(std::size_t k, const StepCache& cache, std::span<const double> x, std::size_t control,
               std::span<double> out) const;
  /// The signals of signal_names() for one operating point (what signals() writes for a grid control;
  /// the forward simulator uses it for its own points).
  void signals_of(const OperatingPoint& o, std::span<double> out) const;

  /// The scalar reference model at one point (gear 1-based).
  OperatingPoint operating_point(std::size_t k, double pressure, double displacement, int gear) const;

  /// The first step no control can follow even with the HPA at its best pressure (a necessary
  /// condition, checked before solving), with the reason; empty when every step can be followed.
  std::optional<std::string> capability_check() const;
  /// One line on why step k is hard: time, speed, acceleration, demand vs capability.
  std::string describe_step(std::size_t k) const;

  bool has_hydraulics() const { return hyd_; }
  /// Steps whose acceleration was lowered by cap_demand, and the acceleration used (m/s²).
  const std::vector<std::size_t>& capped_steps() const { return capped_; }
  double accel(std::size_t k) const { return accel_[k]; }
  EngineStopPolicy engine_stop() const { return stop_; }
  const std::vector<CycleStep>& steps() const { return steps_; }
  const VehicleConfig& vehicle() const { return cfg_; }
  const EngineModel& engine() const { return engine_; }
  const Hpm& hpm() const { return hpm_; }
  const Accumulator& hpa() const { return hpa_; }
  const LowPressureAccumulator& lpa() const { return lpa_; }
  /// HPA pressure after oil volume dv flows in from p, through the table evaluate() uses.
  double table_pressure_after(double p, double dv) const;

  /// Called from prepare_step() (serially, by the engine's master thread) with the number of
  /// prepare_step() calls so far: the backward pass makes num_steps() calls, the forward pass as
  /// many again. For progress bars; must not throw.
  void set_progress(std::function<void(std::size_t)> fn) { progress_ = std::move(fn); }
  void reset_progress() const { progress_calls_ = 0; }

 private:
  void compute_step(std::size_t k, StepCache& cache) const;  // prepare_step() without the table
  void step_hpm(const StepCache& c, std::size_t S, const double* voil, const double* dp, double* coef) const;

  VehicleConfig cfg_;
  bool hyd_ = true;
  bool gear_state_ = false;
  double shift_penalty_ = 0;  // kg per gear change (gear_state_)
  EngineStopPolicy stop_ = EngineStopPolicy::StartStop;
  EngineModel engine_;
  Hpm hpm_;
  Accumulator hpa_;
  LowPressureAccumulator lpa_;
  std::vector<CycleStep> steps_;
  std::vector<double> accel_;         // per step; the cycle's unless capped
  std::vector<std::size_t> capped_;
  StateGrid grid_;
  ControlGrid controls_;
  std::size_t ng_ = 0, nd_ = 0;
  std::vector<double> node_voil_, node_dp_;  // per state node
  std::vector<double> ptab_;                 // P(V_oil) on [vtab_lo_, vtab_lo_ + (n−1)/inv]
  double vtab_lo_ = 0, vtab_inv_ = 0, p_lo_ = 0, p_hi_ = 0;
  std::vector<double> fuel_torques_;         // uniform torque axis of the fuel rows
  double fuel_dT_ = 0;
  std::string table_key_;
  std::shared_ptr<const StepTable> table_;   // shared precomputed prepare_step(), or null
  std::function<void(std::size_t)> progress_;
  mutable std::size_t progress_calls_ = 0;
};

}  // namespace hhv::dp
