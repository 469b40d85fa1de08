// The data of a linear-quadratic regulator (thesis §5.3 phase 2, eq (5.14)–(5.22)) and its Riccati
// operator, shared by the algebraic (lqr.hpp) and the differential (riccati_ode.hpp) equations:
//
//   ẋ = A x + B u,   J = ∫ (xᵀQx + 2xᵀN u + uᵀR u) dt,   u = −K x,
//   F(P) = AᵀP + PA − (PB + N) R⁻¹ (BᵀP + Nᵀ) + Q,       K = R⁻¹ (BᵀP + Nᵀ).
//
// The thesis's eq (5.22) is F(G) = 0 with N = 0 (its G is P here) and eq (5.21) is u = −K x; the
// factor ½ of its cost (5.18) changes neither P nor K. F is evaluated in the form without cross
// term, F(P) = ĀᵀP + PĀ − P G P + Q̄ with Ā = A − B R⁻¹Nᵀ, G = B R⁻¹Bᵀ and Q̄ = Q − N R⁻¹Nᵀ,
// with R = L Lᵀ (Cholesky) and F(P) symmetric to the last bit.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>

namespace hhv::control {

class LqProblem {
 public:
  /// Copies and checks the data; `who` ("lqr", "riccati") starts every message.
  /// @throws InputError naming the matrix and the rule: A n×n, B n×m, Q n×n, R m×m, N n×m with
  ///         n, m ≥ 1 (e.g. "lqr: B is 3×1, must have 4 rows like A"); an entry not finite; Q or R
  ///         not symmetric; R not positive definite ("lqr: R = -1 must be > 0" when m = 1).
  LqProblem(std::string who, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
            const Eigen::MatrixXd& R, const Eigen::MatrixXd& N);

  const std::string& who() const { return who_; }
  int states() const { return static_cast<int>(A_.rows()); }
  int inputs() const { return static_cast<int>(B_.cols()); }
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::MatrixXd& Q() const { return Q_; }
  const Eigen::MatrixXd& R() const { return R_; }
  const Eigen::MatrixXd& N() const { return N_; }
  bool has_cross_term() const { return has_cross_term_; }
  /// Ā = A − B R⁻¹Nᵀ.
  const Eigen::MatrixXd& A_bar() const { return A_bar_; }
  /// Q̄ = Q − N R⁻¹Nᵀ (symmetric).
  const Eigen::MatrixXd& Q_bar() const { return Q_bar_; }
  /// G = B R⁻¹Bᵀ (symmetric).
  Eigen::MatrixXd G() const { return B_chol_ * B_chol_.transpose(); }

  /// F(P) for a symmetric P (n×n), symmetric.
  Eigen::MatrixXd riccati(const Eigen::MatrixXd& P) const;
  /// K = R⁻¹(BᵀP + Nᵀ), m×n.
  Eigen::MatrixXd gain(const Eigen::MatrixXd& P) const;
  /// ‖F(P)‖_F / (‖Q̄‖_F + 2‖Ā‖_F‖P‖_F + ‖G‖_F‖P‖_F²): the residual relative to the size of F's terms.
  double relative_residual(const Eigen::MatrixXd& P) const;

 private:
  std::string who_;
  Eigen::MatrixXd A_, B_, Q_, R_, N_;
  bool has_cross_term_ = false;
  Eigen::LLT<Eigen::MatrixXd> R_llt_;
  Eigen::MatrixXd A_bar_, Q_bar_;
  Eigen::MatrixXd B_chol_;  // B L⁻ᵀ with R = L Lᵀ, so that G = B_chol B_cholᵀ
};

}  // namespace hhv::control
