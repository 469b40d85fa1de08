// Infinite-horizon continuous LQR (thesis §5.3 phase 2, eq (5.18)–(5.22)): the stabilizing solution
// P of the algebraic Riccati equation (CARE)
//
//   AᵀP + PA − (PB + N) R⁻¹ (BᵀP + Nᵀ) + Q = 0,   K = R⁻¹ (BᵀP + Nᵀ),   u = −K x,
//
// by SLICOT SB02OD (van Dooren's deflating subspaces of the extended Hamiltonian pencil), after
// checks that make the stabilizing solution exist: R > 0, (A, B) stabilizable, Q̄ = Q − N R⁻¹Nᵀ
// positive semidefinite and no mode of Ā = A − B R⁻¹Nᵀ on the imaginary axis unobservable through
// Q̄ (such a mode is an imaginary eigenvalue of the Hamiltonian). The thesis's own phase-2 problem,
// eq (5.16) with the Q of eq (5.19), fails the second check: its controllability rank is 2 < 4
// (x1, x2 and x3 all integrate T_c/J_e, so only one combination of them can be steered), and its Q
// is indefinite besides (q34 = q43 with q33 = q44 = 0).
#pragma once

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace hhv::control {

/// Relative tolerance of the rank and eigenvalue tests below and of solve_care().
inline constexpr double kLqrTolerance = 1e-10;

/// Rank of the controllability matrix [B AB … Aⁿ⁻¹B]: its singular values above tol·σ_max.
/// Here and below: @throws InputError unless A is n×n and B n×m with n, m ≥ 1.
int controllability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol = kLqrTolerance);

/// The eigenvalues λ of A with Re λ ≥ −tol·max(1, ‖A‖₂) that fail the PBH test rank [A − λI, B] = n
/// (rank as above); empty exactly when (A, B) is stabilizable.
std::vector<std::complex<double>> uncontrollable_unstable_modes(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                                double tol = kLqrTolerance);

/// (A, B) stabilizable: uncontrollable_unstable_modes() is empty.
bool is_stabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol = kLqrTolerance);

struct CareSolution {
  Eigen::MatrixXd P;                         ///< stabilizing solution, n×n symmetric ≥ 0
  Eigen::MatrixXd K;                         ///< optimal gain R⁻¹(BᵀP + Nᵀ), m×n
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< of A − BK, all with Re < 0 (SB02OD's order)
  double relative_residual = 0;              ///< see LqProblem::relative_residual()
  double rcond = 0;                          ///< SB02OD's reciprocal condition estimate of U11
};

/// Stabilizing solution of the CARE with cross term N (n×m).
/// @throws InputError with a one-line message naming the failed condition, e.g.
///   "lqr: R = -1 must be > 0", the dimension and symmetry rules of LqProblem,
///   "lqr: (A, B) is not stabilizable: controllability rank 2 < 4, eigenvalue 0 uncontrollable",
///   "lqr: Q is indefinite (eigenvalue -3 < 0): the CARE need not have a stabilizing solution"
///   (Q − N R⁻¹ Nᵀ when N ≠ 0), an unobservable imaginary-axis mode, SB02OD's INFO = 1…6 in
///   words, a closed-loop eigenvalue not in the open left half plane, or a relative residual
///   above 1e-8.
CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R, const Eigen::MatrixXd& N);

/// The same without cross term (N = 0).
CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R);

}  // namespace hhv::control
