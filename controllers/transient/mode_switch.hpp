// The PHHV's launch on the HPM and its switch from HPM driving to engine driving, thesis §5.3
// (eq 5.8–5.28, Fig. 5.2–5.5), as an explicit five-phase state machine over the time-domain
// powertrain (powertrain.hpp):
//   1. HPM driving (eq 5.8): T_h = T_dri/(i_h i_f), the driver's throttle rising at most at rate K;
//   2. engine cranking: the engine clutch torque's rate u = Ṫ_c from a finite-horizon LQR (eq 5.11–
//      5.22; see below), the HPM compensating the clutch torque, T_h += T_c i_g/i_h;
//   3. engine speed regulation: ignition at the ignition speed, a PID on the engine torque towards
//      the clutch speed (Fig. 5.4), the clutch torque to T_char = J_e a i_g i_f / R_w along the cubic
//      of eq (5.23)–(5.24);
//   4. engagement and torque transfer: the clutch force rises slowly, then fast once the slip is
//      small; engine torque up and HPM torque down along the cubics of eq (5.25)–(5.26);
//   5. engine driving (eq 5.27): T_e = T_dri/(i_g i_f), HPM at zero displacement, its clutch open,
//      the engine clutch closing fully at the fast rate.
// In phases 2–4 the HPM also follows the target speed of eq (5.28), V_tar = V_in + a_in Δt, by
// feed-forward plus a PID (Fig. 5.5; in phase 4 its output fades with the HPM's share of the
// torque), or by feed-forward alone (`speed_feedback = false`, Fig. 5.8).
//
// The LQR of phase 2. With x = [θ_e, ω_er − ω_e, ω_c − ω_e, T_c] and u = Ṫ_c (eq 5.11–5.16), the
// pair (A, B) has controllability rank 2 < 4 (θ_e and the constant disturbance are not
// controllable, A's eigenvalues are all 0) and Q of (5.19) is indefinite (q34 off the diagonal on a
// zero diagonal): the CARE (5.22) has no stabilizing solution (controllers/control/lqr.hpp refuses
// it). Over the cranking window the cost (5.18) is well posed as long as the Riccati ODE's solution
// does not escape; we solve it there (controllers/control/riccati_ode.hpp) on
// z = [ω_er − ω_e, ω_c − ω_e, T_c, 1]: θ_e, which no cost term weighs, is left out (its row in
// (5.16), θ̇_e = T_c/J_e, is also dimensionally off), and the constant 1 carries the known
// accelerations of (5.14)–(5.15): the clutch disc's a i_f i_g / R_w (eq 5.12, rigid driveline) and
// the engine's drag, so that ż = A z + B u exactly.
#pragma once

#include <string>
#include <vector>

#include "controllers/control/pid.hpp"
#include "controllers/transient/hybrid_system.hpp"
#include "controllers/transient/powertrain.hpp"

namespace hhv::transient {

enum class Phase { kHpmDriving = 1, kCranking, kSpeedRegulation, kEngagement, kEngineDriving };
const char* phase_name(Phase p);

/// Default PIDs: engine speed (Fig. 5.4: N·m per rad/s of ω_c − ω_e) and vehicle speed (Fig. 5.5:
/// N·m of HPM torque per m/s of V_tar − V); our tuning on the default scenario.
control::PidParams default_engine_speed_pid();
control::PidParams default_speed_pid();

/// The scenario and controller settings. Defaults: our choices (docs/transient-control.md).
struct ModeSwitchOptions {
  PowertrainOptions powertrain;
  double initial_pressure = 0.0;      ///< Pa; 0 = the vehicle's hpa.pressure_initial (the rule-based EMS's start)
  double demand_wheel_torque = 2600.0;  ///< N·m, T_dri at full throttle
  double throttle_rate = 2.0;         ///< 1/s, K: the throttle's largest rate (0 → 1 in 1/K s)
  double switch_pressure = 0.0;       ///< Pa; 0 = hpa.pressure_min + 2 MPa
  /// The switch starts when the HPA falls to switch_pressure (used up) or when the demand needs more
  /// than this displacement fraction (beyond the HPM with the reserve it needs to compensate the
  /// clutch torque while the engine starts), whichever comes first.
  double switch_displacement = 0.75;
  bool mode_switch = true;            ///< false: the launch alone (phase 1 to the end)
  double end_time = 12.0;             ///< s
  // Phase 2: LQR weights of eq (5.19) and its window.
  double q22 = 1000.0;                ///< weight on (ω_er − ω_e)², (rad/s)⁻² in cost units
  double q34 = 0.1;                   ///< weight on (ω_c − ω_e) T_c (clutch friction power), W⁻¹
  double r = 10.0;                    ///< weight on Ṫ_c², (N·m/s)⁻² (cranks in 0.95 s, as the thesis does)
  double lqr_window = 1.5;            ///< s, t_f2 − t_i2
  double ignition_speed = 62.83185307179586;  ///< rad/s (600 rpm)
  double max_cranking_time = 3.0;     ///< s: not ignited by then → infeasible
  // Phase 3.
  control::PidParams engine_speed_pid = default_engine_speed_pid();  ///< on ω_c − ω_e → engine torque
  double clutch_blend_time = 0.2;     ///< s, Δt of eq (5.24)
  double engage_slip = 3.141592653589793;  ///< rad/s (30 rpm): speed difference that ends phase 3
  // Phase 4.
  double torque_transfer_time = 0.5;  ///< s, Δt_4 of eq (5.25)–(5.26)
  double clutch_slow_rate = 500.0;    ///< N·m/s, clutch torque rise while the slip is large
  double clutch_fast_rate = 5000.0;   ///< N·m/s, once |slip| < fast_slip
  double fast_slip = 1.0471975511965976;  ///< rad/s (10 rpm)
  // Vehicle speed control, eq (5.28).
  bool speed_feedback = true;
  control::PidParams speed_pid = default_speed_pid();  ///< on V_tar − V → HPM torque
  IntegratorOptions integrator;
  /// Defaults filled in for the vehicle (initial and switch pressure); @throws ParameterError.
  ModeSwitchOptions resolved(const VehicleConfig& vehicle) const;
};

/// The mode switch's figures of merit (thesis Fig. 5.6–5.10).
struct ModeSwitchMetrics {
  double max_abs_jerk = 0.0;           ///< m/s³, eq (5.9) from the simulated acceleration, over the switch
  double rms_jerk = 0.0;               ///< m/s³
  double clutch_work = 0.0;            ///< J, eq (5.10)
  double hydraulic_energy = 0.0;       ///< J, HPA energy used during the switch, eq (2.16)
  double duration = 0.0;               ///< s, start of phase 2 to the end of phase 4
  double max_speed_error = 0.0;        ///< m/s, |V_tar − V| during the switch, eq (5.28)
  double peak_clutch_torque = 0.0;     ///< N·m
  // The same over the cranking (phase 2) alone, which the LQR controls (Fig. 5.9).
  double cranking_max_abs_jerk = 0.0;  ///< m/s³
  double cranking_rms_jerk = 0.0;      ///< m/s³
  double cranking_peak_clutch_torque = 0.0;  ///< N·m
  double driveshaft_fluctuation = 0.0; ///< rad/s, RMS of ω_driveshaft − i_f ω_wheel (torsional part)
  double launch_hydraulic_energy = 0.0;  ///< J, HPA energy used from t = 0 to the switch (or the end)
  double fuel = 0.0;                   ///< kg
  double energy_residual_relative = 0.0;  ///< mechanical balance residual / input work
};

struct PhaseRecord {
  Phase phase;
  double start = 0.0, end = 0.0;  ///< s
};

enum class ModeSwitchStatus { kCompleted, kInfeasible };

struct ModeSwitchRun {
  ModeSwitchStatus status = ModeSwitchStatus::kCompleted;
  std::string message;               ///< why infeasible, naming the time
  std::vector<PhaseRecord> phases;
  std::vector<EventRecord> events;   ///< phase changes and clutch lock/break events
  Trajectory trajectory;             ///< /series
  ModeSwitchMetrics metrics;
  ModeSwitchOptions options;         ///< as resolved
};

/// Simulates the scenario. @throws InputError for bad options (negative or asymmetric weights…).
ModeSwitchRun simulate_mode_switch(const VehicleConfig& vehicle, const ModeSwitchOptions& options);

}  // namespace hhv::transient
