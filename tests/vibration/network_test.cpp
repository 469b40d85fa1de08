#include "vibration/network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "vibration/modal.hpp"

namespace hhv::vibration {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string node(std::size_t i) {
  std::string s = "n";
  s += std::to_string(i);  // (not "n" + to_string: GCC 12 -Wrestrict false positive)
  return s;
}

Network chain(std::vector<double> J, std::vector<double> k, std::vector<double> r = {}) {
  Network n;
  n.name = "chain";
  for (std::size_t i = 0; i < J.size(); ++i) n.inertias.push_back({node(i), J[i], {}, {}, {}});
  for (std::size_t i = 0; i < k.size(); ++i) {
    Shaft s;
    s.name = "s";
    s.name += std::to_string(i);
    s.from = node(i);
    s.to = node(i + 1);
    s.stiffness = k[i];
    s.ratio = r.empty() ? 1.0 : r[i];
    n.shafts.push_back(s);
  }
  return n;
}

TEST(Network, TwoInertiaShaftMatchesClosedForm) {
  const double J1 = 0.8, J2 = 0.3, k = 2.0e4;
  const ModalResult m = modal_analysis(assemble(chain({J1, J2}, {k})));
  ASSERT_EQ(m.rigid_modes, 1);
  EXPECT_EQ(m.frequencies_Hz(0), 0.0);
  const double w = std::sqrt(k * (J1 + J2) / (J1 * J2));
  EXPECT_NEAR(m.frequencies_Hz(1), w / kTwoPi, 1e-9 * w);
  // Nodes move in opposite directions with amplitude ratio J1/J2 (momentum balance).
  EXPECT_NEAR(m.shapes(0, 1) / m.shapes(1, 1), -J2 / J1, 1e-9);
}

TEST(Network, ThreeInertiaChainMatchesClosedForm) {
  // Free-free J-k-J-k-J: ω² = 0, k/J, 3k/J; shapes (1,0,−1) and (1,−2,1).
  const double J = 0.5, k = 1.0e5;
  const ModalResult m = modal_analysis(assemble(chain({J, J, J}, {k, k})));
  EXPECT_EQ(m.rigid_modes, 1);
  EXPECT_NEAR(m.omega_squared(1), k / J, 1e-9 * k / J);
  EXPECT_NEAR(m.omega_squared(2), 3.0 * k / J, 1e-9 * k / J);
  EXPECT_NEAR(m.plot_shapes(1, 1), 0.0, 1e-9);
  EXPECT_NEAR(m.plot_shapes(0, 1) + m.plot_shapes(2, 1), 0.0, 1e-9);
  EXPECT_NEAR(m.plot_shapes(1, 2), 1.0, 1e-9);  // middle node −2 × ends, normalized to +1
  EXPECT_NEAR(m.plot_shapes(0, 2), -0.5, 1e-9);
  EXPECT_NEAR(m.plot_shapes(2, 2), -0.5, 1e-9);
}

TEST(Network, GearedNetworkEqualsHandReflectedEquivalent) {
  // J1 —(gear r, shaft k on the slow side)— J2. Reflected to the J1 shaft: J2/r², k/r².
  const double J1 = 0.8, J2 = 2.5, k = 3.0e5, r = 4.55;
  const System geared = assemble(chain({J1, J2}, {k}, {r}));
  const System hand = assemble(chain({J1, J2 / (r * r)}, {k / (r * r)}));
  const ModalResult mg = modal_analysis(geared), mh = modal_analysis(hand);
  EXPECT_NEAR(mg.frequencies_Hz(1), mh.frequencies_Hz(1), 1e-9 * mh.frequencies_Hz(1));
  EXPECT_NEAR(mg.omega_squared(1), k * (J1 + J2 / (r * r)) / (J1 * J2), 1e-6);
  const System reflected = reflect_to(geared, 0);
  EXPECT_NEAR((reflected.J - hand.J).norm(), 0.0, 1e-12);
  EXPECT_NEAR((reflected.K - hand.K).norm(), 0.0, 1e-6);
  const Eigen::VectorXd s = speed_ratios(geared, 0);
  EXPECT_DOUBLE_EQ(s(1), 1.0 / r);
}

TEST(Network, EngagedClutchMergesInertiasDisengagedSeparates) {
  Network n = chain({1.0, 2.0}, {1.0e4});
  n.inertias.push_back({"disc", 0.25, {}, {}, {}});
  n.clutches.push_back({"c", "disc", "n0", true, 1.0, {}, false});
  System s = assemble(n);
  ASSERT_EQ(s.size(), 2);
  EXPECT_DOUBLE_EQ(s.J(s.dof_of("disc"), s.dof_of("disc")), 1.25);
  EXPECT_EQ(s.dof_of("disc"), s.dof_of("n0"));
  n.clutches[0].engaged = false;
  s = assemble(n);
  ASSERT_EQ(s.size(), 3);
  EXPECT_EQ(s.parts, 2);
  EXPECT_EQ(modal_analysis(s).rigid_modes, 2);  // one rigid-body mode per disconnected part
  const System kept = assemble(n, {.keep_part_with = "n1"});
  EXPECT_EQ(kept.size(), 2);
  EXPECT_EQ(kept.parts, 1);
}

TEST(Network, MatricesAreSymmetricAndGroundRemovesRigidMode) {
  Network n = load_driveline("phhv6");
  const System s = assemble(n);
  EXPECT_EQ((s.K - s.K.transpose()).norm(), 0.0);
  EXPECT_EQ((s.C - s.C.transpose()).norm(), 0.0);
  EXPECT_EQ((s.J - s.J.transpose()).norm(), 0.0);
  Network g = chain({1.0, 1.0}, {1.0e4});
  g.shafts.push_back({"mount", "n0", "ground", 1.0e4, 0.0, 1.0, false, {}});
  const System sg = assemble(g);
  EXPECT_EQ(sg.free_parts, 0);
  const ModalResult m = modal_analysis(sg);
  EXPECT_EQ(m.rigid_modes, 0);
  // ω² = (3 ∓ √5)/2 · k/J for a grounded two-mass chain with equal k and J.
  EXPECT_NEAR(m.omega_squared(0), (3.0 - std::sqrt(5.0)) / 2.0 * 1.0e4, 1e-6);
}

TEST(Network, MassNormalizedShapes) {
  for (const char* mode : {"hybrid", "hpm", "engine"}) {
    Network n = load_driveline("phhv6");
    apply_mode(n, mode);
    const System s = assemble(n, {.keep_part_with = "vehicle"});
    const ModalResult m = modal_analysis(s);
    const Eigen::MatrixXd I = m.shapes.transpose() * s.J * m.shapes;
    EXPECT_NEAR((I - Eigen::MatrixXd::Identity(s.size(), s.size())).norm(), 0.0, 1e-9) << mode;
    const Eigen::MatrixXd W = m.shapes.transpose() * s.K * m.shapes;
    EXPECT_NEAR((W - Eigen::MatrixXd(m.omega_squared.asDiagonal())).norm() / m.omega_squared.maxCoeff(), 0.0, 1e-9);
  }
}

TEST(NetworkToml, RoundTripsThroughToToml) {
  Network n = load_driveline("phhv6");
  apply_mode(n, "hpm");
  set_gear(n, 3);
  const Network back = parse_network(to_toml(n), "roundtrip");
  const ModalResult a = modal_analysis(assemble(n)), b = modal_analysis(assemble(back));
  EXPECT_EQ(back.gear, 3);
  ASSERT_EQ(a.frequencies_Hz.size(), b.frequencies_Hz.size());
  for (int i = 0; i < a.frequencies_Hz.size(); ++i) EXPECT_DOUBLE_EQ(a.frequencies_Hz(i), b.frequencies_Hz(i));
}

// Fuzzing found it (fuzz/corpus/driveline_toml/huge_integer_stiffness.toml): an integer with more
// digits than a double holds aborted the reader (bad_optional_access) instead of being read.
TEST(NetworkToml, AnIntegerBeyondADoublesDigitsIsReadRounded) {
  const std::string text = "name = \"x\"\n[[inertia]]\nname = \"a\"\ninertia_kg_m2 = 1\n[[inertia]]\nname = \"b\"\n"
                           "inertia_kg_m2 = 2\n[[shaft]]\nname = \"s\"\nfrom = \"a\"\nto = \"b\"\n"
                           "stiffness_Nm_per_rad = 47036225477280639\n[gearbox]\nratios = [9007199254740993]\n";
  const Network n = parse_network(text, "big.toml");
  ASSERT_EQ(n.shafts.size(), 1u);
  EXPECT_EQ(n.shafts[0].stiffness, 47036225477280639.0);
  EXPECT_EQ(n.gear_ratios.at(0), 9007199254740992.0);  // 2^53 + 1 rounds to 2^53
}

TEST(NetworkToml, BadValuesNameFileAndKey) {
  const std::string base = "name = \"x\"\n[[inertia]]\nname = \"a\"\ninertia_kg_m2 = 1.0\n[[inertia]]\nname = \"b\"\n";
  auto message = [](const std::string& text) {
    try {
      parse_network(text, "bad.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(base + "inertia_kg_m2 = -2\n"), "bad.toml:7: inertia[1].inertia_kg_m2: = -2 must be > 0");
  EXPECT_EQ(message(base + "inertia_kg_m2 = 1\n[[shaft]]\nname=\"s\"\nfrom=\"a\"\nto=\"c\"\nstiffness_Nm_per_rad=1\n"),
            "bad.toml: shaft[0] 's'.to: unknown node 'c'");
  EXPECT_NE(message(base + "inertia_kg_m2 = = 1\n").find("bad.toml:7: TOML parse error"), std::string::npos);
  EXPECT_NE(message(base + "inertia_kg_m2 = 1\nstiffnes = 3\n").find("inertia[1].stiffnes: unknown key"),
            std::string::npos);
  EXPECT_THROW(load_driveline("no_such_driveline"), InputError);
  Network n = load_driveline("phhv6");
  EXPECT_THROW(apply_mode(n, "warp"), InputError);
  EXPECT_THROW(set_gear(n, 7), InputError);
}

}  // namespace
}  // namespace hhv::vibration
