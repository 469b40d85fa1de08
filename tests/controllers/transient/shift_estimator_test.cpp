// The engagement EKF of thesis §6.3: consistent on its own model, better than the model alone on
// the simulated shift, and deterministic for any thread count.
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

TEST(ShiftEstimator, NeesAndNisStayWithinTheirChiSquareBoundsOnTheFiltersOwnModel) {
  ASSERT_TRUE(upshift().completed);
  EstimatorOptions o;
  o.runs = 50;
  const EstimationResult r = model_consistency(phhv(), upshift(), o);
  EXPECT_GT(r.samples, 100);
  EXPECT_GE(r.nees_in_bounds, 0.9) << "mean NEES " << r.nees_mean;
  EXPECT_GE(r.nis_in_bounds, 0.9) << "mean NIS " << r.nis_mean;
  EXPECT_NEAR(r.nees_mean, 15.0, 1.5);
  EXPECT_NEAR(r.nis_mean, 6.0, 0.6);
}

TEST(ShiftEstimator, EstimatesTheUnmeasuredClutchSpeedAndTorqueBetterThanTheModelAlone) {
  EstimatorOptions o;
  o.runs = 10;
  const EstimationResult r = estimate_engagement(phhv(), upshift(), o);
  EXPECT_LT(r.rms_clutch_speed, 0.5 * r.open_loop_rms_clutch_speed);
  EXPECT_LT(r.rms_clutch_torque, 0.5 * r.open_loop_rms_clutch_torque);
  EXPECT_LT(r.rms_clutch_speed, 2.0);    // rad/s
  EXPECT_LT(r.rms_clutch_torque, 60.0);  // N·m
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
