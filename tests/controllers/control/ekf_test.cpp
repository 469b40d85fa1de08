// The EKF's NEES over its leading states: their marginal covariance, a closed form.
#include "controllers/control/ekf.hpp"

#include <gtest/gtest.h>

namespace hhv::control {
namespace {

TEST(Ekf, TheNeesOfTheLeadingStatesUsesTheirMarginalCovariance) {
  // P = [[4, 2, 1], [2, 9, 3], [1, 3, 16]], the estimate 0, the truth of the first two (1, −2):
  // e = (−1, 2), P₁₁ = [[4, 2], [2, 9]], det 32, P₁₁⁻¹ = [[9, −2], [−2, 4]]/32:
  // eᵀ P₁₁⁻¹ e = (9 + 8 + 16)/32 = 33/32.
  Eigen::Matrix3d P;
  P << 4, 2, 1, 2, 9, 3, 1, 3, 16;
  const Ekf ekf(Eigen::Vector3d::Zero(), P);
  EXPECT_NEAR(ekf.nees(Eigen::Vector2d(1.0, -2.0)), 33.0 / 32.0, 1e-14);
  // All three: P⁻¹ e from the full matrix, checked against a solve.
  const Eigen::Vector3d truth(1.0, -2.0, 0.5);
  EXPECT_NEAR(ekf.nees(truth), truth.dot(P.ldlt().solve(truth)), 1e-14);
  EXPECT_THROW(ekf.nees(Eigen::VectorXd::Zero(4)), std::exception);
}

}  // namespace
}  // namespace hhv::control
