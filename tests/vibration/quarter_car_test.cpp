// Quarter car (§7.5, eq 7.14–7.18): frequencies against the 2-DOF closed form and an independent
// eigen solve, FRFs against a direct second-order solve and their low-frequency limits.
#include "vibration/quarter_car.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "vibration/modal.hpp"

namespace hhv::vibration {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

TEST(QuarterCar, PresetsAreTable75) {
  const QuarterCarParams cev = load_quarter_car("cev"), iev = load_quarter_car("iev"), ihv = load_quarter_car("ihv");
  EXPECT_EQ(cev.sprung_mass, 510.0);
  EXPECT_EQ(iev.sprung_mass, 426.5);
  EXPECT_EQ(ihv.sprung_mass, 506.5);
  EXPECT_EQ(cev.unsprung_mass, 40.0);
  EXPECT_EQ(iev.unsprung_mass, 74.0);
  EXPECT_EQ(ihv.unsprung_mass, 56.0);
  for (const auto& q : {cev, iev, ihv}) {
    EXPECT_EQ(q.suspension_stiffness, 32000.0);
    EXPECT_EQ(q.suspension_damping, 2830.0);
    EXPECT_EQ(q.tyre_stiffness, 200000.0);
    EXPECT_EQ(q.tyre_damping, 0.0);
  }
}

// Closed form of the characteristic equation against the generalized eigenproblem K φ = ω² M φ.
TEST(QuarterCar, UndampedFrequenciesMatchTheTwoDofEigenproblem) {
  for (const char* name : {"cev", "iev", "ihv"}) {
    const QuarterCarParams q = load_quarter_car(name);
    Eigen::Matrix2d M, K;
    M << q.sprung_mass, 0, 0, q.unsprung_mass;
    K << q.suspension_stiffness, -q.suspension_stiffness, -q.suspension_stiffness,
        q.suspension_stiffness + q.tyre_stiffness;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(K, M);
    const auto f = undamped_frequencies_Hz(q);
    EXPECT_NEAR(f[0], std::sqrt(es.eigenvalues()(0)) / kTwoPi, 1e-9) << name;
    EXPECT_NEAR(f[1], std::sqrt(es.eigenvalues()(1)) / kTwoPi, 1e-9) << name;
    // Without suspension damping the state-space eigenvalues give the same frequencies.
    QuarterCarParams undamped = q;
    undamped.suspension_damping = 0.0;
    const QuarterCarModes m = damped_modes(undamped);
    ASSERT_EQ(m.natural_frequencies_Hz.size(), 2u);
    EXPECT_NEAR(m.natural_frequencies_Hz[0], f[0], 1e-9);
    EXPECT_NEAR(m.natural_frequencies_Hz[1], f[1], 1e-9);
  }
}

// Thesis §7.5: the IHV's 1st frequency stays close to the CEV's, its 2nd drops (heavier wheel), and
// the IEV changes most.
TEST(QuarterCar, InWheelMassLowersTheWheelHopFrequency) {
  const auto cev = undamped_frequencies_Hz(load_quarter_car("cev"));
  const auto iev = undamped_frequencies_Hz(load_quarter_car("iev"));
  const auto ihv = undamped_frequencies_Hz(load_quarter_car("ihv"));
  EXPECT_NEAR(ihv[0], cev[0], 0.01 * cev[0]);
  EXPECT_LT(ihv[1], cev[1]);
  EXPECT_LT(iev[1], ihv[1]);
  EXPECT_GT(std::abs(iev[0] - cev[0]), 5.0 * std::abs(ihv[0] - cev[0]));
  EXPECT_NEAR(cev[0], 1.170, 0.001);
  EXPECT_NEAR(cev[1], 12.13, 0.01);
}

// FRF against the second-order complex solve of eq (7.14) with x_g = 1, and its limits.
TEST(QuarterCar, FrfMatchesTheDirectSecondOrderSolve) {
  QuarterCarParams q = load_quarter_car("ihv");
  q.tyre_damping = 150.0;  // exercise the optional term too
  const std::vector<double> w = frequency_grid_rad(0.01, 40.0, 200);
  const Eigen::MatrixXcd H = quarter_car_frf(q, w);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::complex<double> iw(0.0, w[k]);
    Eigen::Matrix2cd D;
    const std::complex<double> cs = q.suspension_damping * iw, ct = q.tyre_damping * iw;
    D << q.suspension_stiffness + cs - q.sprung_mass * w[k] * w[k], -(q.suspension_stiffness + cs),
        -(q.suspension_stiffness + cs),
        q.suspension_stiffness + cs + q.tyre_stiffness + ct - q.unsprung_mass * w[k] * w[k];
    Eigen::Vector2cd rhs(0.0, q.tyre_stiffness + ct);
    const Eigen::Vector2cd x = D.lu().solve(rhs);
    const auto col = static_cast<Eigen::Index>(k);
    const double tol = 1e-9 * (1.0 + w[k] * w[k]);
    EXPECT_LT(std::abs(H(0, col) - (-w[k] * w[k] * x(0))), tol);
    EXPECT_LT(std::abs(H(1, col) - (-w[k] * w[k] * x(1))), tol);
    EXPECT_LT(std::abs(H(2, col) - (x(0) - x(1))), 1e-9);
    EXPECT_LT(std::abs(H(3, col) - (x(1) - 1.0)), 1e-9);
  }
  // At 0.01 Hz the car follows the road: no deflection, acceleration ω² x_g.
  EXPECT_LT(std::abs(H(2, 0)), 1e-3);
  EXPECT_LT(std::abs(H(3, 0)), 1e-3);
  EXPECT_NEAR(std::abs(H(0, 0)), w[0] * w[0], 1e-3 * w[0] * w[0]);
}

TEST(QuarterCar, BadFilesNameTheKey) {
  try {
    parse_quarter_car(
        "sprung_mass_kg = -1\nunsprung_mass_kg = 40\nsuspension_stiffness_N_per_m = 1\n"
        "suspension_damping_Ns_per_m = 1\ntyre_stiffness_N_per_m = 1\n",
        "q.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("q.toml: sprung_mass_kg = -1 must be > 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_quarter_car("sprung_mass = 1\n", "q.toml"), InputError);
  // an integer with more digits than a double holds is read, rounded (it aborted the reader)
  EXPECT_NO_THROW(parse_quarter_car("sprung_mass_kg = 9007199254740993\nunsprung_mass_kg = 40\n"
                                    "suspension_stiffness_N_per_m = 1\nsuspension_damping_Ns_per_m = 1\n"
                                    "tyre_stiffness_N_per_m = 1\n",
                                    "q.toml"));
  EXPECT_THROW(load_quarter_car("nosuch"), InputError);
}

}  // namespace
}  // namespace hhv::vibration
