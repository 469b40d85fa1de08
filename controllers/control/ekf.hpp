// Extended Kalman filter, discrete time (thesis §6.3, eq 6.31–6.38): predict with the linearized
// transition, update with the measurement, the covariance in Joseph form (stays symmetric and
// positive semidefinite in floating point). The normalized estimation error squared (NEES) and the
// normalized innovation squared (NIS) are the consistency tests of Bar-Shalom et al. (2001, §5.4):
// over N Monte-Carlo runs their means are χ²(n N)/N and χ²(m N)/N distributed.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

namespace hhv::control {

class Ekf {
 public:
  /// @throws InputError if P0 is not symmetric positive definite or the sizes differ.
  Ekf(Eigen::VectorXd x0, Eigen::MatrixXd P0);

  const Eigen::VectorXd& state() const { return x_; }
  const Eigen::MatrixXd& covariance() const { return P_; }

  /// Prediction: x ← x_pred (the model's next state, computed by the caller), P ← F P Fᵀ + Q.
  void predict(const Eigen::VectorXd& x_pred, const Eigen::MatrixXd& F, const Eigen::MatrixXd& Q);
  /// Update with measurement z, its prediction h(x), Jacobian H and noise covariance R. Returns the
  /// NIS νᵀ S⁻¹ ν of the innovation ν = z − h(x).
  double update(const Eigen::VectorXd& z, const Eigen::VectorXd& h, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R);
  /// NEES (x − x_true)ᵀ P⁻¹ (x − x_true) of the current estimate, over its leading x_true.size()
  /// states (their marginal covariance, P's leading block): states without a true value, such as a
  /// model-error bias, are left at the end.
  double nees(const Eigen::VectorXd& x_true) const;

 private:
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
};

/// The two-sided 95 % bounds of the mean of N χ²(dof) samples: χ²(dof N) quantiles 0.025 and 0.975
/// divided by N (Wilson–Hilferty's normal approximation of the χ² quantile; 0.5 % accurate for
/// dof N ≥ 30).
struct ChiSquareBounds {
  double low = 0.0, high = 0.0;
};
ChiSquareBounds mean_chi_square_bounds_95(int dof, int runs);

/// Deterministic standard normal samples from a seed (SplitMix64 and Box–Muller): the same seed gives
/// the same numbers on every platform and standard library.
class NormalNoise {
 public:
  explicit NormalNoise(std::uint64_t seed) : state_(seed) {}
  double operator()();

 private:
  double uniform();
  std::uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace hhv::control
