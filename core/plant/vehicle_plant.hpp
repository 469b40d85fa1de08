// The vehicle plant: the step physics of the PHHV of thesis §2.2–2.3 and §3.2 (and of the original
// truck it was refitted from, the same engine and AMT with no hydraulics) over a drive cycle, in
// one place for every strategy: the DP problem (dp/problems/vehicle_problem.hpp) calls its batched
// form over a slab of pressures, the forward simulator and the causal strategies (controllers/) its
// scalar form at the actual pressure. Both forms consume the same StepPhysics.
//
// Per step k (cycle step: mean speed v, acceleration a, length Δt):
//   wheel demand   T_w = (δ M a + F_L(v)) R_w + ΔE_E / (ω_w Δt), eq (2.1)–(2.2). δ =
//                  rotational_inertia_factor() of core/vehicle.hpp without the engine group, with
//                  the HPM inertia while its clutch is closed; ΔE_E = ½ J_E (ω_E(v₁)² − ω_E(v₀)²) the
//                  engine group's energy change over the step while the engine clutch is closed:
//                  J_E = J_e + J_c + J_i (the clutch's driven side and the AMT input shaft lumped
//                  with the engine; the AMT sits in neutral while the engine is declutched) at
//                  ω_E = max(i_g i_f v / R_w, idle), so that a launch on the slipping clutch holds
//                  the group at idle. Equal to the δ term of J_E above idle; exact across the clutch's
//                  lock-up. Four demands per gear, one per (engine clutch, HPM clutch) state.
//   modes          the step's clutch and gear state, Mode{gear (0: engine declutched), HPM clutch}.
//                  Where it changes between steps an inertia's speed jumps, at the step's start
//                  speed: transition() charges it (core/plant/transitions.cpp).
//   speeds         ω_d = i_f v / R_w (driveshaft), ω_h = i_h ω_d (HPM; its clutch cannot close
//                  above hpm.speed_max: T_h = 0, no flow, only x = 0 allowed), ω_e = i_g ω_d.
//   HPM clutch     closed while the HPM works (x ≠ 0); at x = 0 (valve closed) open, as in the
//                  engine driving mode of Table 4.1, so that an idle HPM costs neither its drag nor
//                  its inertia and leaks no oil, or held closed (the DP's choice; operating_point_in)
//                  at the isolated unit's drag, sparing the next engagement's spin-up.
//   HPM            q_hpa from core Hpm at the start-of-step Δp = P − P_LPA(P) (eq 2.14, volumetric
//                  loss included) gives the oil volume ΔV = −q_hpa Δt; T_h (eq 2.15 with the loss
//                  model) at the step's mean Δp_eff = ∫Δp dV / ΔV = [ΔE_HPA − W_LPA]/ΔV (exact, eq
//                  2.16; mean_pressure_difference() of core/accumulator.hpp), so the shaft work is
//                  the exact stored-energy change plus the HPM's losses (torque loss at Δp_eff,
//                  leakage Δp_eff·Q_loss): the step creates no energy. At the wheel through i_h i_f
//                  with the HPM-gear and final-drive efficiencies (convention of core/vehicle.hpp).
//   pressure       P' from ΔV through the polytropic HPA (eq 2.16).
//   engine         two options; operating_point() takes the cheaper with its transition (ties: engine
//                  off), operating_point_in() and the DP the one the mode says:
//                   (a) clutch closed in gear g: T_e = the rest of the demand through i_g i_f with
//                       efficiencies. ω_e ≤ max speed; below idle speed the clutch slips and the
//                       engine runs at idle (launch), delivering T_e ≥ 0 only. T_e ≤ T_max(ω_e);
//                       below T_drag(ω_e) the engine motors at T_drag (fuel cut) and the
//                       mechanical brakes take the rest. Fuel ṁ_f(ω_e, T_e) (core EngineModel:
//                       continuous through 0 N·m, between T_drag and 0 the Willans line, so a
//                       coupled engine that absorbs less than its drag burns fuel).
//                   (b) engine declutched: possible when the HPM (or nothing) covers the demand,
//                       the brakes taking any excess. Fuel 0 with EngineStopPolicy::StartStop (the
//                       PHHV default: the thesis's strategy stops the engine while the HPM drives
//                       alone), idle fuel with ::Idle (the original vehicle's default).
//   fuel           ṁ_f Δt (kg) plus the transition's fuel, the stage cost of eq (3.1).
//   standstill     a step whose both ends are below 0.01 km/h: demand 0, HPM valve closed (x = 0
//                  only), engine by the stop policy.
//
// The batched form tabulates per step (StepPhysics) the wheel demands, speeds, engine limits and
// the fuel row ṁ_f(ω_e, ·) of every gear on the engine map's own torque axis (the lookup is the
// map's bilinear value) and the HPM torque, affine in Δp and in x on each side of 0 at the step's ω;
// per slab the HPM flow is linear in x on each side of 0 at fixed Δp (hpm_linear_coefficients). A
// fine uniform oil-volume grid holds per cell P(V_oil) (linear: relative error < 1e-8) and the
// exact work ∫Δp dV (cubic: Δp quadratic through the cell's end values and exact mean, error
// < 1e-12 of Δp), which give the next pressure and Δp_eff. No allocation, exception or virtual
// call in the batched calls.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/accumulator.hpp"
#include "core/braking.hpp"
#include "core/drive_cycle.hpp"
#include "core/engine.hpp"
#include "core/hpm.hpp"
#include "core/plant/operating_point.hpp"
#include "core/regen_braking.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::plant {

inline constexpr std::size_t kMaxGears = 8;
inline constexpr std::size_t kMaxFuelPoints = 256;

struct PlantOptions {
  std::optional<double> pressure_min;  ///< Pa, lowest HPA pressure allowed; default hpa.pressure_min
  std::optional<double> pressure_max;  ///< Pa, highest; default hpa.pressure_max
  /// Default: StartStop for the PHHV, Idle for the original vehicle.
  std::optional<EngineStopPolicy> engine_stop;
  /// Off (default): a step beyond the powertrain's capability is infeasible. On: a step beyond what
  /// the engine alone can deliver in its best gear gets the acceleration the engine at full load
  /// gives (negative beyond the vehicle's top speed): the vehicle falls behind the trace there, as
  /// a driver flooring the pedal would. Engine alone, so that a PHHV and its original vehicle
  /// follow the same capped trace. capped_steps() lists them.
  bool cap_demand = false;
  /// How much of a braking step's force the HPM may take (core/regen_braking.hpp): ideal (its own
  /// limits, the default), ibeta (the rule's eq 3.12–3.15 share) or bd (the rear-lock line).
  BrakingConstraint braking = BrakingConstraint::kIdeal;
  RegenBrakingRule braking_rule;  ///< the thresholds ibeta and bd use
  std::size_t pressure_table_points = 8192;  ///< nodes of the batched form's oil-volume table; >= 16
  /// @throws InputError naming the option and the rule.
  void validate() const;
};

/// The powertrain's clutch and gear state during a step: the engine coupled in gear 1…n or
/// declutched (gear 0), the HPM clutch closed or open.
struct Mode {
  int gear = 0;
  bool hpm_engaged = false;
  bool operator==(const Mode&) const = default;
};

/// What a change of Mode at a step's start costs (VehiclePlant::transition()).
struct Transition {
  double work = 0;  ///< J the engine supplies to the inertias (synchronizing, cranking, HPM spin-up)
  double loss = 0;  ///< J of rotating energy dissipated (spin-down, clutch slip while engaging)
  double fuel = 0;  ///< kg: work at the engine's best BSFC (cranking through the starter), start fuel
};

/// Everything about step k that does not depend on the state or the control.
struct StepPhysics {
  std::size_t k = 0;
  double dt = 1, speed = 0, accel = 0;                          ///< s, m/s (mean over the step), m/s² (capped if so)
  double speed_start = 0;                                       ///< m/s, v₀ as followed: speed − accel·dt/2
  double wheel_speed = 0, driveshaft_speed = 0, hpm_speed = 0;  ///< rad/s
  bool standstill = true;
  bool hpm_can_engage = false;  ///< moving and within the HPM's speed limit (it closes for x ≠ 0 only)
  double declutched_fuel = 0;   ///< kg over the step with the engine declutched (stop policy)
  double idle_fuel = 0;         ///< kg over the step idling
  double envelope_force = 0;    ///< N, engine full-load traction at this speed, best gear
  /// N·m at the wheels per [engine clutch closed][HPM clutch closed][gear]; wheel_demand() reads it.
  double demand[2][2][kMaxGears] = {};
  double wheel_to_engine_drive[kMaxGears] = {};             ///< engine torque per wheel torque ≥ 0: 1/(i η)
  double wheel_to_engine_overrun[kMaxGears] = {};           ///< … per wheel torque < 0: η/i
  double engine_speed[kMaxGears] = {};                      ///< rad/s, at least idle (the clutch slips below it)
  double engine_torque_max[kMaxGears] = {};                 ///< N·m at engine_speed
  double engine_drag[kMaxGears] = {};                       ///< N·m (≤ 0) fuel-cut drag; 0 while the clutch slips
  bool gear_allowed[kMaxGears] = {};                        ///< the engine does not overspeed
  bool clutch_slips[kMaxGears] = {};                        ///< below idle speed: launch on the slipping clutch
  double fuel_row_inverse_step = 0;                         ///< 1 / torque step of fuel_row
  double fuel_row[kMaxGears][kMaxFuelPoints] = {};          ///< kg per step at torque j·step, per gear
  bool has_fuel_rows = false;                               ///< fuel_row filled (VehiclePlant::step)
  double hpm_to_wheel_drive = 0, hpm_to_wheel_overrun = 0;  ///< wheel torque per HPM torque
  double hpm_isolated_wheel_torque = 0;                     ///< N·m at the wheels: the clutched HPM at x = 0
  /// N·m at the wheels (≤ 0), the most the pumping HPM may brake in this step under
  /// PlantOptions::braking: −limit · R_w on a braking step (declutched wheel demand < 0, the force
  /// split by regen_force_limit), −inf otherwise and under ideal.
  double regen_wheel_torque_min = -kInf;
  /// HPM shaft torque T(x, Δp) = a + b x + (c + e x) Δp as {a, b, c, e} for [0] x > 0, [1] x < 0, at
  /// hpm_speed for Δp > 0 (every state: validate_accumulator_pair); exact, the loss model is
  /// affine in |x| and |Δp| at fixed ω. Zero unless hpm_can_engage.
  double hpm_torque[2][4] = {};

  double wheel_demand(std::size_t gear_index, bool engine_coupled, bool hpm_engaged) const {
    return demand[engine_coupled][hpm_engaged][gear_index];
  }
};

/// Per state of a slab: the HPA flow at its start-of-step Δp as a + b·x, for x > 0 and for x < 0
/// (exact: the loss model is linear in |x| at fixed Δp and ω > 0), that Δp, and the work ∫Δp dV
/// of the oil-volume table up to its oil volume. Arrays of S, inside a buffer of 6 S doubles the
/// caller owns.
struct HpmLinear {
  double *flow_a_pos, *flow_b_pos, *flow_a_neg, *flow_b_neg;
  double *pressure_difference, *work;
  HpmLinear(double* buffer, std::size_t S);
  static constexpr std::size_t kDoublesPerState = 6;
};

class VehiclePlant {
 public:
  /// StepPhysics of every step and the capped accelerations, computed once. They depend on the
  /// cycle, the options and every vehicle parameter except the HPA's and the LPA's, so the points
  /// of an accumulator sweep share one table per cycle. ~16 kB per step.
  struct StepTable;

  /// @throws InputError for invalid options, a cycle of < 2 samples or a vehicle with > kMaxGears.
  /// With `table` (from step_table() of a plant whose vehicle differs at most in its accumulators,
  /// on the same cycle and options; std::invalid_argument otherwise) step() copies its entries: the
  /// results are bitwise those without it.
  VehiclePlant(const VehicleConfig& vehicle, const DriveCycle& cycle, PlantOptions options = {},
               std::shared_ptr<const StepTable> table = nullptr);
  ~VehiclePlant();
  VehiclePlant(const VehiclePlant&) = delete;
  VehiclePlant& operator=(const VehiclePlant&) = delete;

  /// This plant's StepTable (the one it was given, or a new one).
  std::shared_ptr<const StepTable> step_table() const;

  const VehicleConfig& vehicle() const { return config_; }
  bool has_hydraulics() const { return hydraulics_; }
  std::size_t num_steps() const { return steps_.size(); }
  std::size_t gears() const { return gear_count_; }
  const std::vector<CycleStep>& steps() const { return steps_; }
  /// m/s², the cycle's acceleration of step k unless cap_demand lowered it.
  double accel(std::size_t k) const { return accel_[k]; }
  /// Steps whose acceleration cap_demand lowered.
  const std::vector<std::size_t>& capped_steps() const { return capped_; }
  EngineStopPolicy engine_stop() const { return engine_stop_; }
  double pressure_min() const { return pressure_min_; }  ///< Pa (0 without hydraulics)
  double pressure_max() const { return pressure_max_; }  ///< Pa (0 without hydraulics)
  const EngineModel& engine() const { return engine_; }
  const Hpm& hpm() const { return hpm_; }
  const Accumulator& hpa() const { return hpa_; }
  const LowPressureAccumulator& lpa() const { return lpa_; }
  const BrakingGeometry& braking() const { return braking_; }

  /// The state- and control-independent physics of step k. Its fuel rows (StepPhysics::fuel_row)
  /// serve the batched kernels (batch.hpp) only: a caller of the scalar operating points alone
  /// passes with_fuel_rows = false and saves their kMaxFuelPoints map lookups per gear.
  void step(std::size_t k, StepPhysics& out, bool with_fuel_rows = true) const;
  StepPhysics step(std::size_t k) const;

  // ---- scalar form ----

  /// The plant at one point (gear 1-based; pressure ignored without hydraulics), from the core
  /// models directly: the reference the batched form is tested against. The engine coupled in
  /// `gear` or declutched, whichever costs less; with `previous` (the mode of the step before) the
  /// transition from it is charged (cost, transition_*) and counts in that choice.
  OperatingPoint operating_point(const StepPhysics& step, double pressure, double displacement, int gear,
                                 std::optional<Mode> previous = std::nullopt) const;
  /// The same in a given mode: the engine coupled in mode.gear or declutched (gear 0: the AMT in
  /// neutral, gear 1 reported), the HPM clutch as mode.hpm_engaged (closed at x = 0: the unit
  /// spins isolated, paying its drag, and keeps its speed for the next step).
  OperatingPoint operating_point_in(const StepPhysics& step, double pressure, double displacement, Mode mode,
                                    std::optional<Mode> previous = std::nullopt) const;
  /// operating_point() in every gear 1…min(gears, per_gear.size()) at one displacement: the HPM's
  /// step is evaluated once for all (what a causal strategy's search over gears needs).
  void operating_points(const StepPhysics& step, double pressure, double displacement, std::optional<Mode> previous,
                        std::span<OperatingPoint> per_gear) const;

  // ---- modes (core/plant/transitions.cpp) ----

  /// (gears + 1) · 2 with hydraulics, gears + 1 without; index = gear + (gears + 1) · hpm_engaged.
  std::size_t num_modes() const { return (gear_count_ + 1) * (hydraulics_ ? 2 : 1); }
  std::size_t mode_index(Mode m) const {
    return static_cast<std::size_t>(m.gear) + (gear_count_ + 1) * (m.hpm_engaged ? 1 : 0);
  }
  Mode mode_at(std::size_t index) const { return {static_cast<int>(index % (gear_count_ + 1)), index > gear_count_}; }
  /// The mode of an operating point.
  static Mode mode_of(const OperatingPoint& o) { return {o.engine_coupled ? o.gear : 0, o.hpm_engaged}; }
  /// The cost of changing from mode `from` to `to` at step's start speed.
  Transition transition(const StepPhysics& step, Mode from, Mode to) const;
  /// J, rotating energy of the switched inertias (engine group, HPM) in mode m at speed v.
  double switched_rotating_energy(Mode m, double v) const;
  /// kg per J of synchronizing work: the engine's best BSFC over its map.
  double sync_fuel_per_joule() const { return sync_fuel_per_joule_; }

  /// Pa, HPA pressure after the step at displacement x (exact accumulator, as operating_point).
  double pressure_after(const StepPhysics& step, double pressure, double x) const;
  /// HPM wheel torque at displacement x (0 while declutched).
  double hpm_wheel_torque(const StepPhysics& step, double pressure, double x) const;
  /// N·m at the wheels, the most the HPM gives at vehicle speed v [m/s]: full displacement at the
  /// working pressure Δp = P − P_LPA(P) of HPA pressure `pressure` [Pa], its losses included, through
  /// i_h i_f; 0 above its maximum speed (its clutch opens) and without hydraulics.
  double hpm_full_wheel_torque(double pressure, double v) const;
  /// Largest x ∈ [0, 1] whose step keeps the pressure ≥ floor (default pressure_min(); 0 if none).
  double max_motor_displacement(const StepPhysics& step, double pressure, double floor = -1.0) const;
  /// Most negative x ∈ [−1, 0] whose step keeps the pressure ≤ pressure_max() and the HPM's braking
  /// within StepPhysics::regen_wheel_torque_min (0 if none).
  double max_pump_displacement(const StepPhysics& step, double pressure) const;
  /// x ∈ [−1, 1] giving `wheel_torque` at the wheels; `saturated` when out of reach (x = ±1 then).
  double displacement_for_wheel_torque(const StepPhysics& step, double pressure, double wheel_torque,
                                       bool* saturated = nullptr) const;
  /// N, engine full-load traction in gear (1-based) at v [m/s]; 0 if the engine would overspeed.
  double gear_force_max(int gear, double v) const;
  /// N, the most traction the engine alone gives at v in any gear it can run in.
  double envelope_force(double v) const;
  /// Pedal ∈ [0, 1]: the traction demand (engine coupled in `gear`, HPM clutch closed) over the
  /// envelope.
  double pedal(const StepPhysics& step, int gear) const;

  /// The first step no control can follow even with the HPA at its best pressure (a necessary
  /// condition, checked before solving), with the reason; empty when every step can be followed.
  std::optional<std::string> capability_check() const;
  /// One line on step k: index, time, speeds, acceleration.
  std::string describe_step(std::size_t k) const;

  // ---- batched form (defined inline in core/plant/batch.hpp: include it to call these) ----

  /// HPA oil volume [m³] and pressure difference Δp [Pa] of S pressures.
  void accumulator_state(std::size_t S, const double* pressure, double* oil_volume, double* pressure_difference) const;
  /// HpmLinear of S states from their oil volumes and Δp (requires step.hpm_can_engage).
  void hpm_linear_coefficients(const StepPhysics& step, std::size_t S, const double* oil_volume,
                               const double* pressure_difference, const HpmLinear& out) const;
  /// Row of displacement x ≠ 0 (HPM engaged): HPM wheel torque (at the step's mean Δp, as
  /// operating_point) and next pressure of S states from their oil volumes. Next pressures outside
  /// [pressure_min, pressure_max] are pushed 1 MPa beyond it where the table ends; a state whose HPM
  /// brakes beyond regen_wheel_torque_min gets a next pressure 1 MPa above the range (infeasible).
  /// Returns how many next pressures lie outside the range.
  std::size_t hpm_row(const StepPhysics& step, double x, std::size_t S, const HpmLinear& coef, const double* oil_volume,
                      double* hpm_wheel_torque, double* pressure_next) const;
  /// Fuel [kg] for S HPM wheel torques with the engine coupled in gear (index); +inf where it
  /// cannot follow. `hpm_engaged`: the HPM clutch state (x ≠ 0).
  void coupled_fuel(const StepPhysics& step, std::size_t gear_index, bool hpm_engaged, std::size_t S,
                    const double* hpm_wheel_torque, double* fuel) const;
  /// The same with the engine declutched: the stop policy's fuel where the HPM (or nothing) covers
  /// the demand, the brakes taking any excess; +inf elsewhere.
  void declutched_fuel(const StepPhysics& step, bool hpm_engaged, std::size_t S, const double* hpm_wheel_torque,
                       double* fuel) const;
  /// HPA pressure after oil volume dv flows in from p, through the batched form's table.
  double table_pressure_after(double p, double dv) const;

 private:
  enum class EngineChoice { kCheaper, kCoupled, kDeclutched };
  OperatingPoint point(const StepPhysics& step, double pressure, double x, int gear, EngineChoice choice,
                       bool hpm_clutch, std::optional<Mode> previous) const;
  // point()'s two halves: the HPM's (false, with o.reason, where it cannot run) and, given it, the
  // engine's in one gear.
  bool hpm_part(const StepPhysics& step, double pressure, double x, bool hpm_clutch, OperatingPoint& o) const;
  void engine_part(const StepPhysics& step, int gear, EngineChoice choice, std::optional<Mode> previous,
                   OperatingPoint& o) const;
  void compute_step(std::size_t k, StepPhysics& out, bool with_fuel_rows) const;
  // The HPM over a step at x ≠ 0 with its clutch closed, from HPA pressure p: the flow at the
  // start-of-step Δp, the next pressure, the step's mean Δp (operating point's pressure_difference)
  // and the HPM at it (its torque). The one scalar rule; hpm_row is its batched form.
  struct HpmStep {
    HpmPoint flow, torque;
    double pressure_next = 0, pressure_difference = 0;
  };
  HpmStep hpm_step(const StepPhysics& step, double p, double x) const;
  // J, the oil-volume table's work ∫Δp dV from its start to oil_volume (clamped to the table).
  double table_work(double oil_volume) const;
  // N·m at the wheels of an engine torque in gear (index) and of an HPM shaft torque, with the mesh
  // efficiencies of core/vehicle.hpp's convention.
  double engine_to_wheel(std::size_t gear_index, double engine_torque) const;
  double hpm_to_wheel(double hpm_torque) const;
  void cap_accelerations();
  void build_pressure_table(std::size_t points);
  void build_fuel_torque_axis();
  // J in the engine group (gear 0: declutched) and in the HPM at speed v (transitions.cpp).
  double engine_group_energy(int gear, double v) const;
  double hpm_energy(bool engaged, double v) const;

  VehicleConfig config_;
  bool hydraulics_ = true;
  EngineStopPolicy engine_stop_ = EngineStopPolicy::StartStop;
  EngineModel engine_;
  Hpm hpm_;
  Accumulator hpa_;
  LowPressureAccumulator lpa_;
  BrakingGeometry braking_;
  std::size_t gear_count_ = 0;
  std::vector<CycleStep> steps_;
  std::vector<double> accel_;
  std::vector<std::size_t> capped_;
  double pressure_min_ = 0, pressure_max_ = 0;
  // Uniform oil-volume grid from table_volume_lo_ with spacing h = 1 / table_inverse_step_; per cell
  // j (kCellDoubles): P_j, P_j+1 − P_j, the work W_j = ∫Δp dV from the grid's start to node j, and
  // w1, w2, w3 with ∫Δp dV over the cell up to fraction f = f (w1 + f (w2 + f w3)).
  static constexpr std::size_t kCellDoubles = 6;
  std::vector<double> volume_cells_;
  double table_volume_lo_ = 0, table_inverse_step_ = 0;
  std::vector<double> fuel_torques_;  // uniform torque axis of the fuel rows
  double fuel_torque_step_ = 0;
  double sync_fuel_per_joule_ = 0;
  bool cap_demand_ = false;
  BrakingConstraint braking_constraint_ = BrakingConstraint::kIdeal;
  RegenBrakingRule braking_rule_;
  std::shared_ptr<const StepTable> table_;
};

}  // namespace hhv::plant
