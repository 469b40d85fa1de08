#include "controllers/control/lq_problem.hpp"

#include <Eigen/Eigenvalues>
#include <utility>

#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::control {
namespace {

std::string size_of(const Eigen::MatrixXd& M) { return std::to_string(M.rows()) + "×" + std::to_string(M.cols()); }

void require_size(const std::string& who, const char* name, const Eigen::MatrixXd& M, Eigen::Index rows,
                  Eigen::Index cols, const std::string& why) {
  HHV_THROW_UNLESS(M.rows() == rows && M.cols() == cols, who + ": " + name + " is " + size_of(M) + ", must be " +
                                                             std::to_string(rows) + "×" + std::to_string(cols) + " " +
                                                             why);
}

void require_finite(const std::string& who, const char* name, const Eigen::MatrixXd& M) {
  HHV_THROW_UNLESS(M.allFinite(), who + ": " + name + " has an entry that is not finite");
}

// Symmetric to 1e-10 relative; returns the symmetric part (rounding in the caller's products).
Eigen::MatrixXd symmetric(const std::string& who, const char* name, const Eigen::MatrixXd& M) {
  const double asym = (M - M.transpose()).norm();
  HHV_THROW_UNLESS(asym <= 1e-10 * M.norm(), who + ": " + name + " is not symmetric (‖" + name + " − " + name +
                                                 "ᵀ‖_F = " + format_number(asym, 3) + ")");
  return 0.5 * (M + M.transpose());
}

}  // namespace

LqProblem::LqProblem(std::string who, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& N)
    : who_(std::move(who)) {
  const Eigen::Index n = A.rows(), m = B.cols();
  HHV_THROW_UNLESS(n >= 1 && A.cols() == n, who_ + ": A is " + size_of(A) + ", must be square and not empty");
  HHV_THROW_UNLESS(B.rows() == n && m >= 1,
                   who_ + ": B is " + size_of(B) + ", must have " + std::to_string(n) + " rows like A and a column");
  require_size(who_, "Q", Q, n, n, "like A");
  require_size(who_, "R", R, m, m, "(B has " + std::to_string(m) + (m == 1 ? " column)" : " columns)"));
  require_size(who_, "N", N, n, m, "like B");
  require_finite(who_, "A", A);
  require_finite(who_, "B", B);
  require_finite(who_, "Q", Q);
  require_finite(who_, "R", R);
  require_finite(who_, "N", N);
  A_ = A;
  B_ = B;
  Q_ = symmetric(who_, "Q", Q);
  R_ = symmetric(who_, "R", R);
  N_ = N;
  has_cross_term_ = !N.isZero(0.0);

  if (m == 1) {
    HHV_THROW_UNLESS(R_(0, 0) > 0.0, who_ + ": R = " + format_number(R_(0, 0)) + " must be > 0");
  } else {
    const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R_, Eigen::EigenvaluesOnly).eigenvalues()(0);
    HHV_THROW_UNLESS(smallest > 0.0,
                     who_ + ": R is not positive definite (eigenvalue " + format_number(smallest, 6) + " ≤ 0)");
  }
  R_llt_.compute(R_);
  HHV_THROW_UNLESS(R_llt_.info() == Eigen::Success, who_ + ": R is not positive definite (Cholesky failed)");

  // B L⁻ᵀ = (L⁻¹ Bᵀ)ᵀ
  B_chol_ = R_llt_.matrixL().solve(B_.transpose()).transpose();
  if (has_cross_term_) {
    const Eigen::MatrixXd N_chol = R_llt_.matrixL().solve(N_.transpose()).transpose();  // N L⁻ᵀ
    A_bar_ = A_ - B_chol_ * N_chol.transpose();
    const Eigen::MatrixXd Q_bar = Q_ - N_chol * N_chol.transpose();
    Q_bar_ = 0.5 * (Q_bar + Q_bar.transpose());
  } else {
    A_bar_ = A_;
    Q_bar_ = Q_;
  }
}

Eigen::MatrixXd LqProblem::riccati(const Eigen::MatrixXd& P) const {
  // F = M + Mᵀ with M = PĀ − ½(PB̃)(PB̃)ᵀ + ½Q̄, B̃ = B L⁻ᵀ: symmetric to the last bit
  const Eigen::MatrixXd PB = P * B_chol_;
  const Eigen::MatrixXd M = P * A_bar_ - 0.5 * (PB * PB.transpose()) + 0.5 * Q_bar_;
  return M + M.transpose();
}

Eigen::MatrixXd LqProblem::gain(const Eigen::MatrixXd& P) const {
  return R_llt_.solve(B_.transpose() * P + N_.transpose());
}

double LqProblem::relative_residual(const Eigen::MatrixXd& P) const {
  const double p = P.norm();
  const double scale = Q_bar_.norm() + 2.0 * A_bar_.norm() * p + G().norm() * p * p;
  const double r = riccati(P).norm();
  return scale > 0.0 ? r / scale : r;
}

}  // namespace hhv::control
