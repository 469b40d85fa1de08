// The calibrated 14-DOF model (Table 4.3) and its reduction to the 6-DOF model.
#include <gtest/gtest.h>

#include <cmath>

#include "vibration/calibrate.hpp"
#include "vibration/modal.hpp"
#include "vibration/network.hpp"

namespace hhv::vibration {
namespace {

// Calibrated frequencies against Table 4.3. Modes 6–13 are set by the free (Table 4.2) parameters
// and match within 3 % (worst 449.5 vs 437.7 Hz, +2.7 %; the prior weight keeps the engine split
// physical — flywheel 0.59 kg·m², throws ≈ 0.04 — at the cost of a closer fit). Modes 2–5 are
// bounded by the 6-DOF model (Courant–Fischer: the reduction only stiffens): 84.2 → 81.3 (−3.4 %),
// 138.8 → 134.8 (−2.9 %) within 3.5 %; 212 Hz lies above the 6-DOF's highest 193.6 Hz and is
// unreachable by a model consistent with Table 4.4 — ours is 186.6 Hz (−12 %), asserted ≤ 193.6 Hz
// and within 12.5 %.
TEST(Phhv14, CalibratedFrequenciesMatchTable43) {
  const Network n = load_driveline("phhv14");
  const std::vector<double> f = flexible_frequencies_Hz(n, "vehicle");
  const std::vector<double> t = table_4_3_targets_Hz();
  ASSERT_EQ(f.size(), 13u);
  EXPECT_GT(f[0], 3.0);  // the lost 1st: the vehicle mode, below the HPM's 14.2 Hz
  EXPECT_LT(f[0], 6.0);
  EXPECT_NEAR(f[1], t[1], 0.005 * t[1]);
  EXPECT_NEAR(f[2], t[2], 0.035 * t[2]);
  EXPECT_NEAR(f[3], t[3], 0.035 * t[3]);
  EXPECT_NEAR(f[4], t[4], 0.125 * t[4]);
  EXPECT_LE(f[4], 193.64);
  for (std::size_t k = 5; k < 13; ++k) EXPECT_NEAR(f[k], t[k], 0.03 * t[k]) << "mode " << k + 1;
}

TEST(Phhv14, ReducesExactlyToPhhv6InEveryModeAndGear) {
  for (const char* mode : {"hybrid", "hpm", "engine"}) {
    for (int gear : {1, 6}) {
      Network detailed = load_driveline("phhv14"), lumped = load_driveline("phhv6");
      apply_mode(detailed, mode);
      apply_mode(lumped, mode);
      set_gear(detailed, gear);
      set_gear(lumped, gear);
      const Network reduced = reduce(detailed);
      const std::vector<double> a = flexible_frequencies_Hz(reduced, "vehicle");
      const std::vector<double> b = flexible_frequencies_Hz(lumped, "vehicle");
      ASSERT_EQ(a.size(), b.size()) << mode << gear;
      for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-6 * b[k]) << mode << gear << " mode " << k;
    }
  }
}

// The reduction keeps the first five modes (rigid-body mode and the 1st–4th flexible) of the
// 14-DOF model within 6 % (ours: 4.70/4.95, 14.19/14.19, 81.3/84.1, 134.8/140.5 Hz), and its
// highest (193.6 Hz) stays above the 14-DOF's 5th.
TEST(Phhv14, ReductionKeepsFirstFiveModes) {
  const Network detailed = load_driveline("phhv14");
  const System full = assemble(detailed, {.keep_part_with = "vehicle"});
  const System red = assemble(reduce(detailed), {.keep_part_with = "vehicle"});
  EXPECT_EQ(full.size(), 14);
  EXPECT_EQ(red.size(), 6);
  const std::vector<double> f = damped_natural_frequencies_Hz(full), r = damped_natural_frequencies_Hz(red);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(r[0], 0.0);
  for (int k = 1; k <= 4; ++k) EXPECT_NEAR(f[k], r[k], 0.06 * r[k]) << k;
  EXPECT_NEAR(r[5], 193.6, 0.005 * 193.6);
  EXPECT_GE(r[5], f[5]);
}

// The calibration itself: one start from the priors already brings the high modes to Table 4.3.
TEST(Phhv14, CalibrationFromPriorsReducesTheMisfit) {
  const Network prior = load_driveline("phhv14-prior");
  CalibrationSpec spec = phhv14_spec(prior);
  spec.restarts = 0;
  const CalibrationResult r = calibrate(prior, spec);
  EXPECT_LT(r.cost, 0.2 * r.prior_cost);  // 0.040 (incl. prior penalty) vs 0.390
  // Lumped inertias are preserved exactly: the calibrated network still reduces to phhv6.
  const std::vector<double> a = flexible_frequencies_Hz(reduce(r.network), "vehicle");
  const std::vector<double> b = flexible_frequencies_Hz(load_driveline("phhv6"), "vehicle");
  for (std::size_t k = 0; k < b.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-6 * b[k]);
  const std::vector<double> t = table_4_3_targets_Hz();
  for (std::size_t k = 8; k < 13; ++k) EXPECT_NEAR(r.frequencies_Hz[k], t[k], 0.05 * t[k]) << k;
}

}  // namespace
}  // namespace hhv::vibration
