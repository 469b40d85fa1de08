// The engagement EKF of thesis §6.3: consistent on its own model; on the simulated shift its NIS
// consistent, its NEES not overconfident, the clutch's friction factor learnt, better than the model
// alone; deterministic for any thread count.
#include "controllers/transient/shift_estimator.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include "core/vehicle_config.hpp"

namespace hhv::transient {
namespace {

const VehicleConfig& phhv() {
  static const VehicleConfig v = load_vehicle("phhv");
  return v;
}

const GearShiftRun& upshift() {
  static const GearShiftOptions defaults;
  static const GearShiftRun run = simulate_gear_shift(phhv(), defaults);
  return run;
}

// The EKF over the simulated shift, 50 seeded runs (the issue's ≥ 50).
const EstimationResult& on_the_shift() {
  static const EstimationResult r = estimate_engagement(phhv(), upshift(), EstimatorOptions{});
  return r;
}

TEST(ShiftEstimator, NeesAndNisStayWithinTheirChiSquareBoundsOnTheFiltersOwnModel) {
  ASSERT_TRUE(upshift().completed);
  EstimatorOptions o;
  o.runs = 50;
  const EstimationResult r = model_consistency(phhv(), upshift(), o);
  EXPECT_GT(r.samples, 100);
  EXPECT_GE(r.nees_in_bounds, 0.9) << "mean NEES " << r.nees_mean;
  EXPECT_GE(r.nis_in_bounds, 0.9) << "mean NIS " << r.nis_mean;
  EXPECT_NEAR(r.nees_mean, 16.0, 1.6);  // n = 16
  EXPECT_NEAR(r.nis_mean, 6.0, 0.6);
}

TEST(ShiftEstimator, OnTheSimulatedShiftTheNisIsConsistentAndTheNeesNotOverconfident) {
  // The truth is the hybrid simulation, not the filter's model: what is left of the mismatch after the
  // friction factor became a state is slow (the HPM's actuator response above all), and white process
  // noise of its size overstates it, so the NEES lies below n (docs/transient-control.md): 11.2 of 16,
  // 16.7 % of the steps within the bounds; the NIS 5.80 of 6, 91.8 % of the steps.
  const EstimationResult& r = on_the_shift();
  ASSERT_EQ(r.runs, 50);
  EXPECT_GE(r.nis_mean, r.nis_bounds.low);
  EXPECT_LE(r.nis_mean, r.nis_bounds.high);
  EXPECT_GE(r.nis_in_bounds, 0.85);
  EXPECT_LE(r.nees_mean, r.nees_bounds.high);  // not overconfident
  EXPECT_GE(r.nees_mean, 10.0);                // conservative by less than 1.6×
  EXPECT_GE(r.nees_in_bounds, 0.12);
}

TEST(ShiftEstimator, LearnsTheClutchsFrictionFactorThatItsModelHasWrong) {
  // The model's clutch gives 1.15 × the command, the simulated one 1 ×: φ must end at 1/1.15.
  const EstimationResult& r = on_the_shift();
  EXPECT_DOUBLE_EQ(r.friction_factor_true, 1.0 / 1.15);
  EXPECT_NEAR(r.friction_factor_mean, 1.0 / 1.15, 0.002);  // 0.8698 against 0.8696
  EXPECT_LT(r.friction_factor_rms_error, 0.003);           // 0.0008
  EXPECT_LT(r.friction_factor_sigma.back(), 0.005);        // from 0.15
}

TEST(ShiftEstimator, EstimatesTheUnmeasuredClutchSpeedAndTorqueBetterThanTheModelAlone) {
  const EstimationResult& r = on_the_shift();
  EXPECT_LT(r.rms_clutch_speed, 0.05 * r.open_loop_rms_clutch_speed);
  EXPECT_LT(r.rms_clutch_torque, 0.25 * r.open_loop_rms_clutch_torque);
  EXPECT_LT(r.rms_clutch_speed, 0.2);   // rad/s: 0.141
  EXPECT_LT(r.rms_clutch_torque, 5.0);  // N·m: 4.34
}

TEST(ShiftEstimator, TheSameSeedGivesTheSameBitsOnOneThreadAndOnTwo) {
  EstimatorOptions o;
  o.runs = 6;
  omp_set_num_threads(1);
  const EstimationResult a = estimate_engagement(phhv(), upshift(), o);
  omp_set_num_threads(2);
  const EstimationResult b = estimate_engagement(phhv(), upshift(), o);
  EXPECT_EQ(a.rms_clutch_torque, b.rms_clutch_torque);
  EXPECT_EQ(a.nees_mean, b.nees_mean);
  EXPECT_EQ(a.clutch_speed_estimate, b.clutch_speed_estimate);
}

}  // namespace
}  // namespace hhv::transient
