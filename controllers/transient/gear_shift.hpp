// Power-on gear shifting with HPM torque compensation, thesis §6.2 (eq 6.9–6.22, Fig. 6.2–6.7), on
// the 7-DOF powertrain of eq (6.1)–(6.8) (data/drivelines/phhv7.toml; original7.toml for the
// original truck), as a state machine:
//   1. driving in the from-gear: T_e = α T_max(ω_e) (eq 2.17, α the pedal), the HPM clutch closed at
//      zero displacement; the scenario settles here before the shift;
//   2. torque transfer engine → HPM along the cubics of eq (6.11)–(6.12): T_e → 0, T_h → T_e0 i_g/i_h
//      (the original truck: T_e → 0 alone);
//   3. engine clutch release at zero engine torque;
//   4. synchronizer release, selection of the target gear, synchronization by the cone's friction
//      torque, engagement when the speeds match (the synchronizer sticks: an event);
//   5. downshift only: engine speed regulation to the clutch speed by a PID on the engine torque
//      (Fig. 6.4);
//   6. engine clutch engagement under the two-input LQR of eq (6.14)–(6.22), u = [Ṫ_e, Ṫ_c], with the
//      HPM compensating the clutch torque, eq (6.13): T_h = T_dri/(i_f i_h) − T_c i_g/i_h; it ends
//      when the clutch locks;
//   7. torque transfer HPM → engine along cubics, the engine to α T_max(ω_e) in the target gear;
//   8. driving in the target gear.
//
// The LQR (eq 6.14–6.17): with X = [ω_e − ω_c, T_e, T_c, T_e − T_c], x4 is x2 − x3, a redundant
// state; its row of B ([1, −1]) keeps the pair controllable in form, but A has a zero eigenvalue
// for the constant disturbance E = −θ̈_c that no input moves, so (A, B) is not stabilizable as
// written and the CARE (6.22) has no stabilizing solution. We use the minimal realization
// z = [ω_e − ω_c, T_e, T_c, 1] (q44 (T_e − T_c)² becomes the quadratic form q44 [0 1 −1 0]ᵀ[0 1 −1 0])
// with the constant 1 carrying E (θ̈_c = a i_g i_f / R_w at the engagement's start, rigid driveline),
// and the finite-horizon Riccati ODE over the engagement window, as for the mode switch.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "controllers/control/pid.hpp"
#include "controllers/transient/engagement_model.hpp"
#include "controllers/transient/hybrid_system.hpp"
#include "controllers/transient/powertrain.hpp"

namespace hhv::transient {

enum class ShiftPhase {
  kDriving = 1,
  kTorqueToHpm,
  kClutchRelease,
  kSynchronizing,
  kEngineSpeed,
  kClutchEngagement,
  kTorqueToEngine,
  kDrivingAfter
};
const char* shift_phase_name(ShiftPhase p);

/// The engine-speed PID of a downshift (Fig. 6.4): N·m per rad/s of ω_c − ω_e; our tuning.
control::PidParams default_shift_engine_pid();

inline IntegratorOptions grouped_jacobian_integrator() {
  IntegratorOptions o;
  o.grouped_jacobian = true;
  return o;
}

/// The scenario and the controller's settings. Defaults: our choices (docs/transient-control.md).
struct GearShiftOptions {
  PowertrainOptions powertrain;  ///< its driveline and gear are set from the vehicle and from_gear
  int from_gear = 3;
  int to_gear = 4;
  double speed = 0.0;            ///< m/s at the start; 0: the engine at 1900 rpm (upshift) / 1200 rpm (downshift)
  double pedal = 0.5;            ///< α of eq (2.17)
  double hpa_pressure = 25e6;    ///< Pa
  double settle_time = 1.5;      ///< s of driving before the shift starts
  double after_time = 1.5;       ///< s of driving after it
  double torque_transfer_time = 0.3;  ///< s, Δt of eq (6.11)–(6.12), both transfers
  double clutch_release_time = 0.1;   ///< s (3.3 clutch actuator lags)
  double neutral_time = 0.06;    ///< s: synchronizer released, then the target gear is selected
  double max_phase_time = 3.0;   ///< s: a synchronization or engagement not done by then → infeasible
  // The engagement's LQR, eq (6.19)–(6.20).
  double q11 = 100.0;   ///< on (ω_e − ω_c)²
  double q13 = 0.0;     ///< on (ω_e − ω_c) T_c (clutch friction power)
  double q44 = 1.0;     ///< on (T_e − T_c)²
  double r11 = 1e-3;    ///< on Ṫ_e²
  double r22 = 1e-3;    ///< on Ṫ_c²
  double lqr_window = 1.0;  ///< s
  control::PidParams engine_speed_pid = default_shift_engine_pid();  ///< phase 5 (downshift)
  double engage_slip = 3.141592653589793;  ///< rad/s (30 rpm) that ends phase 5
  /// true: the engagement's LQR is fed the EKF's estimate of the slip ω_e − ω_c (engagement_model.hpp,
  /// sampled every `estimator_interval` from noisy measurements) instead of the true one.
  bool estimated_feedback = false;
  EstimatorOptions estimator;
  double estimator_interval = 1e-3;  ///< s (1 kHz)
  /// Process disturbances over the clutch engagement (engagement_model.hpp: torques on the engine's
  /// and the vehicle's nodes), held over each output sample interval (1/integrator.output_rate, on the
  /// recorded samples' grid) and drawn anew at each (an event), seeded by `disturbance_seed`: the
  /// truth of a Monte-Carlo run of its own (shift_estimator.hpp). None by default; the rest of the
  /// shift is undisturbed, so every run enters the engagement from the same state.
  ProcessDisturbance disturbance;
  std::uint64_t disturbance_seed = 1;
  /// Grouped difference-quotient Jacobians (hybrid_system.hpp): the shift has no grazing event.
  IntegratorOptions integrator = grouped_jacobian_integrator();
  /// @throws ParameterError naming the field (impossible gear pairs, a speed beyond the gear's range…)
  GearShiftOptions resolved(const VehicleConfig& vehicle) const;
};

/// The shift's figures (Fig. 6.6–6.7), over the shift: from the start of phase 2 to the end of phase 7.
struct GearShiftMetrics {
  double accel_before = 0.0;     ///< m/s², mean over the 0.2 s before the shift
  double accel_drop = 0.0;       ///< m/s², minimum during the shift − accel_before (≤ 0)
  double speed_change = 0.0;     ///< m/s over the shift
  double duration = 0.0;         ///< s
  double max_abs_jerk = 0.0;     ///< m/s³
  double clutch_work = 0.0;      ///< J, engine clutch
  double synchronizer_work = 0.0;  ///< J
  double hydraulic_energy = 0.0;   ///< J, HPA energy used, eq (2.16)
  double energy_residual_relative = 0.0;
};

struct ShiftPhaseRecord {
  ShiftPhase phase;
  double start = 0.0, end = 0.0;
};

struct GearShiftRun {
  bool completed = true;
  std::string message;  ///< why not
  std::vector<ShiftPhaseRecord> phases;
  std::vector<EventRecord> events;
  Trajectory trajectory;
  GearShiftMetrics metrics;
  GearShiftOptions options;  ///< as resolved
};

/// @throws InputError for bad options.
GearShiftRun simulate_gear_shift(const VehicleConfig& vehicle, const GearShiftOptions& options);

/// A shift's clutch engagement simulated once per disturbance seed (GearShiftOptions::disturbance):
/// the shift before the engagement is undisturbed, the same for every seed, so it is integrated once,
/// up to the last recorded sample before the engagement's start, and each run continues from there
/// (a copy of the hybrid system and its state) to `window` s after that start. A run's trajectory
/// covers that stretch only, its metrics are not computed, and `completed` says whether its clutch
/// locked within the window.
class DisturbedEngagements {
 public:
  /// `undisturbed`: the shift simulated with `options` but no disturbances (its engagement's start).
  /// @throws InputError if it has no engagement, or options has no disturbances.
  DisturbedEngagements(const VehicleConfig& vehicle, const GearShiftOptions& options, const GearShiftRun& undisturbed,
                       double window);
  ~DisturbedEngagements();
  /// One run with `disturbance_seed`; safe to call from several threads at once.
  GearShiftRun run(std::uint64_t disturbance_seed) const;

 private:
  struct Start;
  std::shared_ptr<const Start> start_;
};

}  // namespace hhv::transient
