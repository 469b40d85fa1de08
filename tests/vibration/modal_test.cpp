// The 6-DOF model against the thesis (Tables 4.5–4.6 text, §4.4) and FRF properties.
#include "vibration/modal.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>

#include "vibration/network.hpp"

namespace hhv::vibration {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

ModalResult modes_of(const std::string& model, const std::string& mode, int gear, double mass = 7000.0) {
  Network n = load_driveline(model);
  apply_mode(n, mode);
  set_gear(n, gear);
  set_vehicle_mass(n, mass);
  return modal_analysis(assemble(n, {.keep_part_with = "vehicle"}));
}

int mode_dominated_by(const std::string& model, const std::string& mode, int gear, const std::string& node) {
  Network n = load_driveline(model);
  apply_mode(n, mode);
  set_gear(n, gear);
  const System s = assemble(n, {.keep_part_with = "vehicle"});
  const ModalResult m = modal_analysis(s);
  const int d = s.dof_of(node);
  for (int k = 0; k < s.size(); ++k) {
    if (!m.rigid[k] && m.plot_shapes(d, k) == 1.0) return k;
  }
  return -1;
}

std::vector<double> damped_of(const std::string& model, const std::string& mode, int gear) {
  Network n = load_driveline(model);
  apply_mode(n, mode);
  set_gear(n, gear);
  return damped_natural_frequencies_Hz(assemble(n, {.keep_part_with = "vehicle"}));
}

// The largest |component| of the damped mode nearest `f_Hz`.
std::string damped_mode_peak(const std::string& model, const std::string& mode, int gear, double f_Hz) {
  Network n = load_driveline(model);
  apply_mode(n, mode);
  set_gear(n, gear);
  const System s = assemble(n, {.keep_part_with = "vehicle"});
  const std::vector<DampedMode> modes = damped_modes(s);
  const DampedMode* best = nullptr;
  for (const auto& m : modes) {
    if (m.rigid || m.overdamped) continue;
    if (best == nullptr || std::abs(m.natural_frequency_Hz - f_Hz) < std::abs(best->natural_frequency_Hz - f_Hz))
      best = &m;
  }
  Eigen::Index at = 0;
  best->shape.cwiseAbs().maxCoeff(&at);
  return s.dof_names[static_cast<std::size_t>(at)];
}

// Hybrid mode, 1st gear (thesis §4.4.1: "a new natural frequency ... 14.2 Hz"; "the highest natural
// frequency of the simplified model is 193.6 Hz"). The thesis's frequencies are the natural
// frequencies |λ|/2π of the damped model: ours from Table 4.4 are 0, 4.95, 14.19, 84.12, 140.47,
// 193.64 Hz (undamped: 0, 4.95, 14.01, 84.0, 140.9, 195.7). Tolerance 0.5 %: the thesis rounds to
// 0.1 Hz and Table 4.4 is printed to 3–4 digits.
TEST(Phhv6, HybridModeMatchesThesis) {
  const std::vector<double> f = damped_of("phhv6", "hybrid", 1);
  ASSERT_EQ(f.size(), 6u);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_NEAR(f[2], 14.2, 0.005 * 14.2);
  EXPECT_NEAR(f[5], 193.6, 0.005 * 193.6);
  // Retains the 14-DOF model's 3rd and 4th frequencies (Table 4.3: 84.2, 138.8 Hz) within 1.5 %.
  EXPECT_NEAR(f[3], 84.2, 0.015 * 84.2);
  EXPECT_NEAR(f[4], 138.8, 0.015 * 138.8);
  // The 14.2 Hz mode is the HPM's: the HPM has the largest amplitude (Fig. 4.12(b)).
  EXPECT_EQ(damped_mode_peak("phhv6", "hybrid", 1, 14.2), "hpm+hpm_clutch");
  // Undamped modal analysis sees the same mode a little lower.
  const ModalResult m = modes_of("phhv6", "hybrid", 1);
  EXPECT_NEAR(m.frequencies_Hz(2), 14.01, 0.01);
  EXPECT_EQ(mode_dominated_by("phhv6", "hybrid", 1, "hpm"), 2);
}

// "The 2nd, 3rd and 4th natural frequencies of original vehicle powertrain become the 3rd, 4th and
// 5th natural frequencies of PHHV powertrain", and the 1st is kept.
TEST(Phhv6, HybridKeepsOriginalVehicleFrequencies) {
  const std::vector<double> p = damped_of("phhv6", "hybrid", 1);
  const std::vector<double> o = damped_of("original6", "engine", 1);
  ASSERT_EQ(o.size(), 5u);
  EXPECT_NEAR(p[1], o[1], 0.01 * o[1]);
  for (int k = 2; k <= 4; ++k) EXPECT_NEAR(p[k + 1], o[k], 0.02 * o[k]);
}

// HPM driving mode (§4.4.2, Fig. 4.16): 1st natural frequency 12.8 Hz, HPM mode 15 Hz, in which the
// HPM moves most and the engine clutch and AMT input shaft considerably (Fig. 4.13(b)). Ours:
// 12.88 and 15.05 Hz (undamped 11.95 and 16.02 Hz); tolerance 1 % (the thesis gives 2–3 digits).
TEST(Phhv6, HpmModeMatchesThesis) {
  const std::vector<double> f = damped_of("phhv6", "hpm", 1);
  ASSERT_EQ(f.size(), 6u);
  EXPECT_NEAR(f[1], 12.8, 0.01 * 12.8);
  EXPECT_NEAR(f[2], 15.0, 0.01 * 15.0);
  EXPECT_EQ(damped_mode_peak("phhv6", "hpm", 1, 15.0), "hpm+hpm_clutch");
  // Engine clutch open: the 1st–3rd original-vehicle frequencies rise (Table 4.6 text).
  const std::vector<double> on = damped_of("original6", "engine", 1), off = damped_of("original6", "disengaged", 1);
  for (int k = 1; k <= 3; ++k) EXPECT_GT(off[k], on[k] * 1.2);
}

// Fig. 4.18: a heavier vehicle lowers the 1st natural frequency; the others stay.
TEST(Phhv6, VehicleMassMovesOnlyFirstFrequency) {
  const ModalResult light = modes_of("phhv6", "hybrid", 1, 3300.0), heavy = modes_of("phhv6", "hybrid", 1, 10700.0);
  EXPECT_GT(light.frequencies_Hz(1), heavy.frequencies_Hz(1) * 1.1);
  for (int k = 2; k < 6; ++k)
    EXPECT_NEAR(light.frequencies_Hz(k), heavy.frequencies_Hz(k), 0.005 * heavy.frequencies_Hz(k));
}

// Fig. 4.17: a stiffer HPM clutch raises the frequency the HPM brings.
TEST(Phhv6, StifferHpmClutchRaisesHpmMode) {
  double last = 0.0;
  for (double k : {500.0, 1000.0, 2000.0}) {
    Network n = load_driveline("phhv6");
    set_shaft_stiffness(n, "hpm_clutch_spring", k);
    const ModalResult m = modal_analysis(assemble(n));
    EXPECT_GT(m.frequencies_Hz(2), last);
    last = m.frequencies_Hz(2);
  }
}

TEST(Phhv6, EveryGearAndClutchStateAssembles) {
  for (const char* mode : {"hybrid", "hpm", "engine"}) {
    for (int gear = 1; gear <= 6; ++gear) {
      const ModalResult m = modes_of("phhv6", mode, gear);
      EXPECT_EQ(m.frequencies_Hz.size(), 6) << mode << gear;
      EXPECT_EQ(m.rigid_modes, 1) << mode << gear;
    }
  }
}

System grounded_chain() {
  Network n;
  n.name = "grounded";
  n.inertias = {{"a", 0.5, {}, {}, {}}, {"b", 0.2, {}, {}, {}}, {"c", 1.5, {}, {}, {}}};
  n.shafts = {{"g", "ground", "a", 3.0e4, 5.0, 1.0, false, {}},
              {"ab", "a", "b", 1.0e4, 2.0, 2.0, false, {}},
              {"bc", "b", "c", 5.0e4, 1.0, 1.0, false, {}}};
  return assemble(n);
}

TEST(Frf, ZeroFrequencyIsStaticCompliance) {
  const System s = grounded_chain();
  const Eigen::MatrixXcd H = frf(s, 1, {0.0, 1e-3});
  const Eigen::VectorXd static_compliance = s.K.inverse().col(1);
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(H(d, 0).real(), static_compliance(d), 1e-12 * std::abs(static_compliance(d)));
    EXPECT_NEAR(std::abs(H(d, 1) - H(d, 0)), 0.0, 1e-6 * std::abs(static_compliance(d)));
  }
}

TEST(Frf, EqualsDirectSolveAndModalSum) {
  System s = grounded_chain();
  const std::vector<double> w = frequency_grid_rad(1.0, 200.0, 57);
  const Eigen::MatrixXcd H = frf(s, 0, w);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Eigen::MatrixXcd D = s.K.cast<std::complex<double>>() - w[k] * w[k] * s.J.cast<std::complex<double>>() +
                               std::complex<double>(0.0, w[k]) * s.C.cast<std::complex<double>>();
    EXPECT_NEAR((D.inverse().col(0) - H.col(static_cast<Eigen::Index>(k))).norm(), 0.0, 1e-10 * H.col(0).norm());
  }
  s.C.setZero();  // undamped: the modal sum is exact
  const Eigen::MatrixXcd Hu = frf(s, 0, w), Hm = frf_modal_sum(s, 0, w);
  EXPECT_NEAR((Hu - Hm).norm() / Hu.norm(), 0.0, 1e-9);
  // Free-free PHHV with a rigid-body term, away from resonances.
  Network n = load_driveline("phhv6");
  System p = assemble(n);
  p.C.setZero();
  const std::vector<double> wp = {kTwoPi * 2.0, kTwoPi * 30.0, kTwoPi * 120.0};
  EXPECT_NEAR((frf(p, 0, wp) - frf_modal_sum(p, 0, wp)).norm() / frf(p, 0, wp).norm(), 0.0, 1e-8);
}

TEST(Frf, ThreadCountInvariant) {
  Network n = load_driveline("phhv6");
  const System s = assemble(n);
  const std::vector<double> w = frequency_grid_rad(0.5, 250.0, 997);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Eigen::MatrixXcd H1 = frf(s, s.dof_of("hpm"), w);
  omp_set_num_threads(3);
  const Eigen::MatrixXcd H3 = frf(s, s.dof_of("hpm"), w);
  omp_set_num_threads(threads);
  EXPECT_TRUE(H1 == H3);  // bitwise
}

TEST(DampedModes, SingleDofMatchesClosedForm) {
  Network n;
  n.name = "sdof";
  n.inertias = {{"a", 0.5, {}, {}, {}}};
  n.shafts = {{"g", "ground", "a", 2.0e4, 8.0, 1.0, false, {}}};
  const auto modes = damped_modes(assemble(n));
  ASSERT_EQ(modes.size(), 1u);
  const double wn = std::sqrt(2.0e4 / 0.5), zeta = 8.0 / (2.0 * std::sqrt(2.0e4 * 0.5));
  EXPECT_NEAR(modes[0].damping_ratio, zeta, 1e-10);
  EXPECT_NEAR(modes[0].natural_frequency_Hz, wn / kTwoPi, 1e-9);
  EXPECT_NEAR(modes[0].frequency_Hz, wn * std::sqrt(1 - zeta * zeta) / kTwoPi, 1e-9);
}

TEST(DampedModes, PhhvHasOneRigidModeAndFiveUnderdampedPairs) {
  Network n = load_driveline("phhv6");
  const auto modes = damped_modes(assemble(n));
  ASSERT_EQ(modes.size(), 6u);
  EXPECT_TRUE(modes[0].rigid);
  for (std::size_t k = 1; k < 6; ++k) {
    EXPECT_FALSE(modes[k].overdamped);
    EXPECT_GT(modes[k].damping_ratio, 0.0);
    EXPECT_LT(modes[k].damping_ratio, 0.5);
  }
}

}  // namespace
}  // namespace hhv::vibration
