#include "controllers/control/ekf.hpp"

#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace hhv::control {

Ekf::Ekf(Eigen::VectorXd x0, Eigen::MatrixXd P0) : x_(std::move(x0)), P_(std::move(P0)) {
  HHV_THROW_UNLESS(P_.rows() == x_.size() && P_.cols() == x_.size(), "ekf: P0 must be n×n for an n-state x0");
  HHV_THROW_UNLESS((P_ - P_.transpose()).norm() <= 1e-12 * P_.norm(), "ekf: P0 is not symmetric");
  HHV_THROW_UNLESS(P_.llt().info() == Eigen::Success, "ekf: P0 is not positive definite");
}

void Ekf::predict(const Eigen::VectorXd& x_pred, const Eigen::MatrixXd& F, const Eigen::MatrixXd& Q) {
  x_ = x_pred;
  P_ = F * P_ * F.transpose() + Q;
  P_ = 0.5 * (P_ + P_.transpose());
}

double Ekf::update(const Eigen::VectorXd& z, const Eigen::VectorXd& h, const Eigen::MatrixXd& H,
                   const Eigen::MatrixXd& R) {
  const Eigen::VectorXd nu = z - h;
  const Eigen::MatrixXd S = H * P_ * H.transpose() + R;
  const Eigen::LLT<Eigen::MatrixXd> chol(S);
  const Eigen::MatrixXd K = chol.solve(H * P_).transpose();  // P Hᵀ S⁻¹ (S, P symmetric)
  x_ += K * nu;
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(P_.rows(), P_.cols()) - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();  // Joseph form
  P_ = 0.5 * (P_ + P_.transpose());
  return nu.dot(chol.solve(nu));
}

double Ekf::nees(const Eigen::VectorXd& x_true) const {
  const Eigen::Index k = x_true.size();
  HHV_THROW_UNLESS(k > 0 && k <= x_.size(), "ekf: the NEES's true state is longer than the estimate");
  const Eigen::VectorXd e = x_.head(k) - x_true;
  return e.dot(P_.topLeftCorner(k, k).llt().solve(e));
}

ChiSquareBounds mean_chi_square_bounds_95(int dof, int runs) {
  HHV_THROW_UNLESS(dof > 0 && runs > 0, "chi-square bounds: dof and runs must be > 0");
  const double k = static_cast<double>(dof) * runs;
  // Wilson–Hilferty: χ²_p(k) ≈ k (1 − 2/(9k) + z_p √(2/(9k)))³, z = ±1.959964 for 2.5 % / 97.5 %.
  auto quantile = [k](double z) {
    const double c = 2.0 / (9.0 * k);
    const double q = 1.0 - c + z * std::sqrt(c);
    return k * q * q * q;
  };
  return {quantile(-1.959963984540054) / runs, quantile(1.959963984540054) / runs};
}

double NormalNoise::uniform() {
  // SplitMix64 (Steele, Lea & Flood 2014), the top 53 bits as a double in (0, 1).
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
}

double NormalNoise::operator()() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform())), phi = 2.0 * std::numbers::pi * uniform();
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

}  // namespace hhv::control
