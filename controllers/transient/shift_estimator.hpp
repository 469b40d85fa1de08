// EKF state estimation during the clutch engagement of a gear shift (thesis §6.3, eq 6.23–6.38).
//
// The model is eq (6.23): the 7-DOF network of the shift (phhv7 with the synchronizer and the HPM
// clutch engaged, the engine clutch slipping: vibration::assemble of the same network, so the filter
// and the simulator share J, C, K). Its state, like the simulator's, is the DOF speeds and the shaft
// twists instead of eq (6.24)'s angles (the angles' common part is unobservable and no torque
// depends on it), plus the engine, clutch and HPM torques:
//     x = [ω (7), δ (5), T_e, T_c, T_h]   (15 states),
//     J ω̇ = B_T [T_e, T_c, T_h] − Gᵀ (K δ + C G ω) − T_L(ω_w) e_w,   δ̇ = G ω,
//     Ṫ_e = (T_e,cmd − T_e)/τ_e + w_e,  Ṫ_c = (T_c,cmd − T_c)/τ_c + w_c,  Ṫ_h = (T_h,ref − T_h)/τ_h + w_h,
// the commands being the inputs of eq (6.25)–(6.28) and w white process noise. T_L of eq (2.2) is the
// nonlinearity (aerodynamic drag, quadratic in ω_w); its derivative enters the Jacobian (eq 6.35).
// Discretization at the sample interval: the linearization's exact solution, x⁺ = x + Γ f(x) with
// Γ = ∫₀^Δt e^{Aτ} dτ, and F = e^{AΔt} (one matrix exponential of the augmented [A f; 0 0]), and the
// process noise by Van Loan's method. Measurements, eq (6.30): engine, AMT-input, HPM and wheel
// speeds, engine and HPM torques, with white Gaussian noise of realistic sensor levels (below).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "controllers/control/ekf.hpp"
#include "controllers/transient/gear_shift.hpp"

namespace hhv::transient {

/// Sensor noise (1σ). Ours: crank/input-shaft speed from 60-tooth wheels at 1 kHz, 0.2 rad/s; HPM
/// speed from a coarser pick-up, 0.5 rad/s; wheel speed from the ABS sensor, 0.05 rad/s (its wheel
/// speed is 4.55 × slower); engine torque as the ECU's estimate from fuel, 3 % of 300 N·m = 10 N·m;
/// HPM torque from pressure and swashplate angle, 5 N·m.
struct SensorNoise {
  double engine_speed = 0.2;  ///< rad/s
  double input_speed = 0.2;   ///< rad/s
  double hpm_speed = 0.5;     ///< rad/s
  double wheel_speed = 0.05;  ///< rad/s
  double engine_torque = 10.0;  ///< N·m
  double hpm_torque = 5.0;      ///< N·m
};

struct EstimatorOptions {
  SensorNoise noise;
  /// Process noise on the torque states (1σ of w, N·m/√s): the torques' unmodelled dynamics.
  double engine_torque_noise = 300.0;
  double clutch_torque_noise = 300.0;
  double hpm_torque_noise = 600.0;
  double speed_noise = 0.5;     ///< rad/s/√s on every speed (unmodelled torques)
  double engine_torque_lag = 0.05;  ///< s, τ_e (the plant's)
  double clutch_torque_lag = 0.03;  ///< s, τ_c (the clutch actuator's)
  double hpm_torque_lag = 0.06;     ///< s, τ_h (a first-order fit of the HPM's displacement response)
  /// The estimator's clutch model is this far off the clutch (its torque per command 1 + this): a dry
  /// clutch's friction coefficient varies by ±15–25 % with temperature and wear, which is why the
  /// torque must be estimated, not computed from the command.
  double clutch_model_error = 0.15;
  int runs = 50;                ///< Monte-Carlo runs (noise seeds seed, seed + 1, ...)
  std::uint64_t seed = 1;
  void validate() const;        ///< @throws ParameterError naming the field
};

/// One filter run's figures and, for the first run, its series.
struct EstimationResult {
  double rms_clutch_speed = 0.0;        ///< rad/s, EKF estimate of ω_c against the truth
  double rms_clutch_torque = 0.0;       ///< N·m
  double open_loop_rms_clutch_speed = 0.0;   ///< the model alone (no measurement update)
  double open_loop_rms_clutch_torque = 0.0;
  double nees_mean = 0.0;               ///< mean over the window of the runs' mean NEES (n = 15 if consistent)
  double nis_mean = 0.0;                ///< the same of the NIS (m = 6 if consistent)
  control::ChiSquareBounds nees_bounds{}, nis_bounds{};  ///< 95 % bounds of one step's mean over the runs
  double nees_in_bounds = 0.0;          ///< share of the steps whose mean NEES lies within its bounds
  double nis_in_bounds = 0.0;
  int runs = 0;
  int samples = 0;                      ///< per run
  std::vector<double> time;             ///< s, first run
  std::vector<double> clutch_speed_estimate, clutch_speed_sigma, clutch_torque_estimate, clutch_torque_sigma;
  std::vector<double> open_loop_clutch_speed, open_loop_clutch_torque;
};

/// Runs the EKF over the clutch engagement of a completed PHHV shift (the truth), `options.runs`
/// times with independent measurement noise and initial errors (in parallel; the result does not
/// depend on the thread count). @throws InputError if the run has no engagement or no HPM.
EstimationResult estimate_engagement(const VehicleConfig& vehicle, const GearShiftRun& truth,
                                     const EstimatorOptions& options);

/// The filter's consistency on its own model: a truth drawn from the model with its process noise
/// (over the same engagement's inputs), filtered `options.runs` times; the NEES and NIS means must lie
/// within their χ² 95 % bounds.
EstimationResult model_consistency(const VehicleConfig& vehicle, const GearShiftRun& truth, const EstimatorOptions& options);

}  // namespace hhv::transient
