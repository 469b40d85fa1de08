// Finite-horizon LQR (thesis §5.3 phase 2, the cost (5.18) over the window [t_i2, t_f2]): the
// Riccati differential equation
//
//   −Ṗ = AᵀP + PA − (PB + N) R⁻¹ (BᵀP + Nᵀ) + Q,   P(t_f) = S_f,   K(t) = R⁻¹ (BᵀP(t) + Nᵀ),
//
// integrated backward from t_f to t_0 by SUNDIALS CVODE in reversed time τ = t_f − t, where it reads
// dP/dτ = F(P) (lq_problem.hpp), on the upper triangle of P (n(n+1)/2 unknowns; P stays symmetric
// by construction). BDF with a dense Newton solver: near a steady state the linearization of F is
// X ↦ A_clᵀX + X A_cl, whose eigenvalues λ_i + λ_j of the closed loop A_cl = A − BK spread as far
// apart as the closed-loop poles (a cheap control, small R, makes fast poles), so the equation is
// stiff over a long window and an explicit Adams method would be held to the fastest pole's step.
//
// Q may be indefinite: over a finite window the problem is well posed as long as P stays finite.
// P can escape in finite time (e.g. the scalar case with q < −a²r/b², where P → −∞); CVODE's root
// finding locates where ‖P‖_F reaches the escape bound, and the result says so with that time (a
// status, not an exception: the caller decides, e.g. exit 3), as it does when CVODE itself fails.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hhv::control {

struct RiccatiOdeOptions {
  double rtol = 1e-8;             ///< CVODE's relative tolerance
  double atol = 1e-10;            ///< CVODE's absolute tolerance on each entry of P
  double sample_interval = 1e-3;  ///< s, spacing of the output samples from t_f backward
  double escape_bound = 1e12;     ///< ‖P‖_F at which the solution counts as escaped (+inf: none)
  long max_steps = 100000;        ///< CVODE steps allowed per sample interval
  /// @throws InputError naming the option unless each is > 0 (rtol, atol, sample_interval finite).
  void validate() const;
};

enum class RiccatiStatus {
  Ok,            ///< integrated over the whole window
  Escaped,       ///< ‖P‖_F reached escape_bound at stop_time
  SolverFailed,  ///< CVODE stopped at stop_time (its flag and message in `message`)
};

/// The gains of the window, sampled at t_f, t_f − h, t_f − 2h, …, t_0 (stored in increasing t).
struct FiniteHorizonGains {
  RiccatiStatus status = RiccatiStatus::Ok;
  std::string message;    ///< "" when Ok, else e.g. "riccati: the solution escapes at t = 0.31 s (‖P‖_F = 1e+12)"
  double stop_time = 0;   ///< s, where the escape or failure happened (t_0 when Ok)
  std::vector<double> t;  ///< s, increasing, from t_0 (Ok), stop_time (Escaped: P on the bound)
                          ///< or the last sample CVODE reached (SolverFailed), to t_f
  std::vector<Eigen::MatrixXd> P;  ///< P(t_k), n×n symmetric
  std::vector<Eigen::MatrixXd> K;  ///< K(t_k), m×n
  std::vector<Eigen::MatrixXd> K_rate;  ///< dK/dt at t_k = R⁻¹Bᵀ Ṗ(t_k), Ṗ from the Riccati equation

  bool ok() const { return status == RiccatiStatus::Ok; }
  /// K(t): cubic Hermite between samples on K and dK/dt (C¹, error O(h⁴): a simulator's step is not
  /// held to the sample spacing by kinks in its right-hand side), held at the first or last sample
  /// outside [t.front(), t.back()].
  Eigen::MatrixXd gain(double time) const;
};

/// Solves the Riccati ODE over [t0, tf] with cross term N (n×m; zero for none).
/// @throws InputError for the rules of LqProblem (prefix "riccati"; Q need not be definite), S_f not
///         n×n, finite and symmetric, ‖S_f‖_F ≥ escape_bound, tf ≤ t0 or not finite, bad options.
FiniteHorizonGains solve_riccati_ode(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& N, const Eigen::MatrixXd& S_f,
                                     double t0, double tf, const RiccatiOdeOptions& options = {});

}  // namespace hhv::control
