// The model of the clutch engagement for state estimation (thesis §6.3, eq 6.23–6.38).
//
// It is eq (6.23): the 7-DOF network of the shift (phhv7 with the synchronizer and the HPM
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

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "controllers/control/ekf.hpp"
#include "core/vehicle_config.hpp"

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

/// The model of the header, on a driveline (preset or file) in a gear.
struct EngagementModel {
  static constexpr int kTorques = 3;  // T_e, T_c, T_h
  static constexpr int kMeasurements = 6;
  int dofs = 0, shafts = 0, n = 0;
  int engine = 0, clutch = 0, input = 0, hpm = 0, wheel = 0;  ///< DOF indices
  int te = 0, tc = 0, th = 0;  ///< state indices of the torques
  Eigen::MatrixXd A;           ///< linear part, n×n
  Eigen::MatrixXd Bu;          ///< command inputs [T_e,cmd, T_c,cmd, T_h,ref], n×3
  double rolling = 0.0;        ///< N·m at the wheels, moving forward
  double aero = 0.0;           ///< N·m per (rad/s)² at the wheels
  double inertia_wheel = 1.0;  ///< kg·m²
  Eigen::MatrixXd H, R, Qc;    ///< measurement matrix, its noise, the continuous process noise
  std::vector<std::string> dof_node;  ///< the simulator's node for each DOF speed
  std::vector<std::string> shaft;     ///< element names, in state order

  Eigen::VectorXd f(const Eigen::VectorXd& x, const Eigen::Vector3d& u) const;
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const;
  /// One step of the discretized model: x⁺ and F.
  void step(const Eigen::VectorXd& x, const Eigen::Vector3d& u, double dt, Eigen::VectorXd& x_next,
            Eigen::MatrixXd& F) const;
  /// Van Loan's discrete process noise at the linearization A.
  Eigen::MatrixXd discrete_noise(const Eigen::MatrixXd& A, double dt) const;
  /// The initial estimate's covariance: 2 rad/s, 0.2 mrad, 30 N·m (1σ).
  Eigen::MatrixXd initial_covariance() const;
};

/// @throws InputError for a driveline without the nodes (engine, clutch, input, hpm, vehicle).
EngagementModel engagement_model(const VehicleConfig& vehicle, const std::string& driveline, int gear,
                                 const EstimatorOptions& options);

/// A multivariate normal sample L·n (n standard normal), L the covariance's Cholesky factor.
Eigen::VectorXd gaussian(control::NormalNoise& noise, const Eigen::MatrixXd& L);

}  // namespace hhv::transient
