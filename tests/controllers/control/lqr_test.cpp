// Infinite-horizon LQR (controllers/control/lqr.hpp): SB02OD's stabilizing CARE solution against
// the scalar closed form p = (a r + √(a²r² + b²q r))/b², the double integrator's P = [[√3, 1],
// [1, √3]], and SciPy's solve_continuous_are on random systems up to 6×6 with 2 inputs (some with a
// cross term; tools/generate_lqr_references.py, data/lqr_references.csv); and the refusals: the
// thesis's phase-2 problem of eq (5.16)/(5.19) (controllability rank 2 < 4), an indefinite Q, R ≤ 0,
// an unobservable mode on the imaginary axis, bad dimensions.
#include "controllers/control/lqr.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::control {
namespace {

using Eigen::MatrixXd;
using ::testing::HasSubstr;

MatrixXd scalar(double v) { return MatrixXd::Constant(1, 1, v); }

// The message of the InputError that f() throws ("" if none).
template <typename F>
std::string refusal(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Lqr, ScalarCareMatchesClosedForm) {
  struct Case {
    double a, b, q, r;
  };
  for (const Case c :
       {Case{-1.0, 1.0, 1.0, 1.0}, Case{2.0, 0.5, 3.0, 0.1}, Case{0.0, 2.0, 4.0, 9.0}, Case{-5.0, 0.3, 0.01, 2.0}}) {
    const CareSolution s = solve_care(scalar(c.a), scalar(c.b), scalar(c.q), scalar(c.r));
    // p = (a r + √D)/b² with D = a²r² + b²q r, written q r/(√D − a r) for a < 0 (no cancellation)
    const double sqrt_d = std::sqrt(c.a * c.a * c.r * c.r + c.b * c.b * c.q * c.r);
    const double p = c.a >= 0 ? (c.a * c.r + sqrt_d) / (c.b * c.b) : c.q * c.r / (sqrt_d - c.a * c.r);
    EXPECT_NEAR(s.P(0, 0), p, 1e-13 * p) << c.a;
    EXPECT_NEAR(s.K(0, 0), c.b * p / c.r, 1e-13 * c.b * p / c.r) << c.a;
    // closed loop a − b K = −√(a² + b² q / r)
    EXPECT_NEAR(s.closed_loop_eigenvalues(0).real(), -std::sqrt(c.a * c.a + c.b * c.b * c.q / c.r), 1e-12) << c.a;
    EXPECT_EQ(s.closed_loop_eigenvalues(0).imag(), 0.0);
    EXPECT_LT(s.relative_residual, 1e-14);
  }
}

TEST(Lqr, DoubleIntegratorWithIdentityWeightsHasPOfRoot3) {
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const CareSolution s = solve_care(A, B, MatrixXd::Identity(2, 2), scalar(1.0));
  const double r3 = std::sqrt(3.0);
  MatrixXd P(2, 2);
  P << r3, 1, 1, r3;
  EXPECT_LT((s.P - P).norm(), 1e-14);
  EXPECT_NEAR(s.K(0, 0), 1.0, 1e-14);
  EXPECT_NEAR(s.K(0, 1), r3, 1e-14);
  // s² + √3 s + 1: −√3/2 ± i/2
  for (const auto& lambda : s.closed_loop_eigenvalues) {
    EXPECT_NEAR(lambda.real(), -r3 / 2, 1e-14);
    EXPECT_NEAR(std::abs(lambda.imag()), 0.5, 1e-14);
  }
}

TEST(Lqr, StabilizableButUncontrollableSystemIsSolved) {
  // x1 stable and unreachable, x2 unstable and reachable: P = diag(1/2, 1 + √2)
  MatrixXd A(2, 2), B(2, 1);
  A << -1, 0, 0, 1;
  B << 0, 1;
  EXPECT_EQ(controllability_rank(A, B), 1);
  EXPECT_TRUE(is_stabilizable(A, B));
  const CareSolution s = solve_care(A, B, MatrixXd::Identity(2, 2), scalar(1.0));
  EXPECT_NEAR(s.P(0, 0), 0.5, 1e-14);
  EXPECT_NEAR(s.P(1, 1), 1 + std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(s.P(0, 1), 0.0, 1e-14);
}

struct Reference {
  std::map<std::string, MatrixXd> m;  // A, B, Q, R, N, P
};

std::map<std::string, Reference> read_references() {
  std::ifstream in(HHV_SOURCE_DIR "/tests/controllers/control/data/lqr_references.csv");
  std::map<std::string, Reference> cases;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string name, key, field;
    std::getline(ss, name, ',');
    std::getline(ss, key, ',');
    std::getline(ss, field, ',');
    const int rows = std::stoi(field);
    std::getline(ss, field, ',');
    const int cols = std::stoi(field);
    MatrixXd M(rows, cols);
    for (int k = 0; k < rows * cols; ++k) {
      std::getline(ss, field, ',');
      M.data()[k] = std::stod(field);  // column-major, as Eigen
    }
    cases[name].m[key] = M;
  }
  return cases;
}

TEST(Lqr, RandomSystemsMatchScipyReferences) {
  const auto cases = read_references();
  ASSERT_EQ(cases.size(), 7u);
  int with_cross_term = 0;
  for (const auto& [name, ref] : cases) {
    const auto& m = ref.m;
    const CareSolution s = solve_care(m.at("A"), m.at("B"), m.at("Q"), m.at("R"), m.at("N"));
    const double rel = (s.P - m.at("P")).norm() / m.at("P").norm();
    EXPECT_LT(rel, 1e-8) << name;
    EXPECT_LT(s.relative_residual, 1e-12) << name;
    for (const auto& lambda : s.closed_loop_eigenvalues) EXPECT_LT(lambda.real(), 0.0) << name;
    with_cross_term += m.at("N").isZero(0.0) ? 0 : 1;
  }
  EXPECT_EQ(with_cross_term, 2);
  EXPECT_EQ(cases.at("n6_m2").m.at("A").rows(), 6);
}

// Thesis eq (5.16): x = [θ_e, θ̇_er − θ̇_e, θ̇_c − θ̇_e, T_c], u = Ṫ_c; Q of eq (5.19) with q22 = 1, q34 = q43 = 1.
TEST(Lqr, RefusesTheThesisModeSwitchProblemNamingControllabilityRank2Of4) {
  const double Je = 0.7927;  // kg·m²
  MatrixXd A = MatrixXd::Zero(4, 4), B = MatrixXd::Zero(4, 1), Q = MatrixXd::Zero(4, 4);
  A(0, 3) = 1 / Je;
  A(1, 3) = -1 / Je;
  A(2, 3) = -1 / Je;
  B(3, 0) = 1;
  Q(1, 1) = 1;
  Q(2, 3) = Q(3, 2) = 1;
  EXPECT_EQ(controllability_rank(A, B), 2);
  EXPECT_FALSE(is_stabilizable(A, B));
  const std::string msg = refusal([&] { solve_care(A, B, Q, scalar(1.0)); });
  EXPECT_EQ(msg, "lqr: (A, B) is not stabilizable: controllability rank 2 < 4, eigenvalue 0 uncontrollable");
}

TEST(Lqr, RefusesTheThesisGearShiftProblemWhoseRedundantStateIsUncontrollable) {
  // Eq (6.16)–(6.17) without E: X = [ω_e − ω_c, T_e, T_c, T_e − T_c], U = [Ṫ_e, Ṫ_c]; x4 − (x2 − x3)
  // never changes, so rank [B AB …] = 3 < 4 with the eigenvalue 0 uncontrollable.
  const double Je = 0.7927;  // kg·m²
  MatrixXd A = MatrixXd::Zero(4, 4), B(4, 2), Q = MatrixXd::Zero(4, 4), R = MatrixXd::Identity(2, 2);
  A(0, 1) = 1 / Je;
  A(0, 2) = -1 / Je;
  B << 0, 0, 1, 0, 0, 1, 1, -1;
  Q(0, 0) = 1;
  Q(3, 3) = 1;
  EXPECT_EQ(controllability_rank(A, B), 3);
  EXPECT_EQ(refusal([&] { solve_care(A, B, Q, R); }),
            "lqr: (A, B) is not stabilizable: controllability rank 3 < 4, eigenvalue 0 uncontrollable");
}

TEST(Lqr, RefusesIndefiniteQOnStabilizableSystemNamingTheEigenvalue) {
  MatrixXd A(2, 2), B(2, 1), Q(2, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  Q << 1, 0, 0, -3;
  ASSERT_TRUE(is_stabilizable(A, B));
  EXPECT_EQ(refusal([&] { solve_care(A, B, Q, scalar(1.0)); }),
            "lqr: Q is indefinite (eigenvalue -3 < 0): the CARE need not have a stabilizing solution");
  // with a cross term the condition is on Q − N R⁻¹ Nᵀ: here diag(1, 1) − diag(0, 4) = diag(1, −3)
  MatrixXd N(2, 1);
  N << 0, 2;
  EXPECT_EQ(refusal([&] { solve_care(A, B, MatrixXd::Identity(2, 2), scalar(1.0), N); }),
            "lqr: Q − N R⁻¹ Nᵀ is indefinite (eigenvalue -3 < 0): the CARE need not have a stabilizing solution");
}

TEST(Lqr, RefusesRThatIsNotPositiveDefinite) {
  MatrixXd A(2, 2), B(2, 1), B2(2, 2), R2(2, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  B2 = MatrixXd::Identity(2, 2);
  R2 << 1, 2, 2, 1;  // eigenvalues 3 and −1
  const MatrixXd Q = MatrixXd::Identity(2, 2);
  EXPECT_EQ(refusal([&] { solve_care(A, B, Q, scalar(-1.0)); }), "lqr: R = -1 must be > 0");
  EXPECT_EQ(refusal([&] { solve_care(A, B, Q, scalar(0.0)); }), "lqr: R = 0 must be > 0");
  EXPECT_EQ(refusal([&] { solve_care(A, B2, Q, R2); }), "lqr: R is not positive definite (eigenvalue -1 ≤ 0)");
}

TEST(Lqr, RefusesUnobservableModeOnTheImaginaryAxis) {
  // an undamped oscillator with Q = 0: P = 0 solves the CARE but leaves the poles at ±i
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -1, 0;
  B << 0, 1;
  EXPECT_THAT(refusal([&] { solve_care(A, B, MatrixXd::Zero(2, 2), scalar(1.0)); }),
              HasSubstr("on the imaginary axis and unobservable through Q: the CARE has no stabilizing solution"));
}

TEST(Lqr, RefusesBadDimensionsAsymmetryAndNonFiniteEntries) {
  const MatrixXd A = MatrixXd::Zero(4, 4), B = MatrixXd::Ones(4, 1), Q = MatrixXd::Identity(4, 4);
  EXPECT_EQ(refusal([&] { solve_care(MatrixXd::Zero(3, 4), B, Q, scalar(1)); }),
            "lqr: A is 3×4, must be square and not empty");
  EXPECT_EQ(refusal([&] { solve_care(A, MatrixXd::Ones(3, 1), Q, scalar(1)); }),
            "lqr: B is 3×1, must have 4 rows like A and a column");
  EXPECT_EQ(refusal([&] { solve_care(A, B, MatrixXd::Identity(3, 3), scalar(1)); }),
            "lqr: Q is 3×3, must be 4×4 like A");
  EXPECT_EQ(refusal([&] { solve_care(A, B, Q, MatrixXd::Identity(2, 2)); }),
            "lqr: R is 2×2, must be 1×1 (B has 1 column)");
  EXPECT_EQ(refusal([&] { solve_care(A, B, Q, scalar(1), MatrixXd::Zero(4, 2)); }),
            "lqr: N is 4×2, must be 4×1 like B");
  MatrixXd Qa = Q;
  Qa(0, 1) = 0.5;
  EXPECT_THAT(refusal([&] { solve_care(A, B, Qa, scalar(1)); }), HasSubstr("lqr: Q is not symmetric"));
  MatrixXd An = A;
  An(2, 2) = NAN;
  EXPECT_EQ(refusal([&] { solve_care(An, B, Q, scalar(1)); }), "lqr: A has an entry that is not finite");
}

}  // namespace
}  // namespace hhv::control
