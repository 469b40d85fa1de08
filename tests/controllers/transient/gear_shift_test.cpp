// Power-on gear shifting (thesis §6.2): the PHHV against the original truck at the same operating
// point (Fig. 6.6 e–f, Fig. 6.7), the energy balance (with process disturbances too), and the refusals.
#include "controllers/transient/gear_shift.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::transient {
namespace {

GearShiftRun shift(const std::string& vehicle, int from, int to) {
  GearShiftOptions o;
  o.from_gear = from;
  o.to_gear = to;
  return simulate_gear_shift(load_vehicle(vehicle), o);
}

TEST(GearShift, PhhvUpshiftKeepsItsAccelerationWhileTheOriginalTrucksDrops) {
  const GearShiftRun phhv = shift("phhv", 3, 4), original = shift("original", 3, 4);
  ASSERT_TRUE(phhv.completed) << phhv.message;
  ASSERT_TRUE(original.completed) << original.message;
  // Same operating point: the same speed and nearly the same acceleration before the shift.
  EXPECT_DOUBLE_EQ(phhv.options.speed, original.options.speed);
  EXPECT_NEAR(phhv.metrics.accel_before, original.metrics.accel_before, 0.05);
  // Fig. 6.6 (f): the PHHV's acceleration is kept, the original truck's drops (torque interruption).
  EXPECT_LT(original.metrics.accel_drop, 3.0 * phhv.metrics.accel_drop);
  EXPECT_LT(original.metrics.accel_drop, -0.8);
  // Fig. 6.6 (e): the PHHV gains more speed over the shift.
  EXPECT_GT(phhv.metrics.speed_change, original.metrics.speed_change + 0.5 / 3.6);
  // Both end in 4th gear, driving; the HPM spent accumulator energy, the synchronizer worked.
  EXPECT_EQ(phhv.trajectory.column("gear").back(), 4.0);
  EXPECT_EQ(phhv.phases.back().phase, ShiftPhase::kDrivingAfter);
  EXPECT_GT(phhv.metrics.hydraulic_energy, 10e3);
  EXPECT_EQ(original.metrics.hydraulic_energy, 0.0);
  EXPECT_GT(phhv.metrics.synchronizer_work, 50.0);
}

TEST(GearShift, DownshiftRegulatesTheEngineSpeedFirstAndOnlyTheOriginalTruckSlowsDown) {
  const GearShiftRun phhv = shift("phhv", 6, 5), original = shift("original", 6, 5);
  ASSERT_TRUE(phhv.completed) << phhv.message;
  ASSERT_TRUE(original.completed) << original.message;
  bool regulated = false;
  for (const auto& p : phhv.phases) regulated |= p.phase == ShiftPhase::kEngineSpeed;
  EXPECT_TRUE(regulated);  // Fig. 6.4–6.5: the engine catches up with the faster clutch disc
  EXPECT_LT(original.metrics.speed_change, 0.0);
  EXPECT_GT(phhv.metrics.speed_change, 0.0);
  EXPECT_EQ(phhv.trajectory.column("gear").back(), 5.0);
}

TEST(GearShift, InputWorkBalancesStoredEnergyDampingAndFrictionToOnePartPerMillion) {
  GearShiftOptions o;
  o.integrator.relative_tolerance = 1e-9;
  o.integrator.absolute_tolerance = 1e-9;
  const GearShiftRun run = simulate_gear_shift(load_vehicle("phhv"), o);
  ASSERT_TRUE(run.completed) << run.message;
  EXPECT_LT(std::abs(run.metrics.energy_residual_relative), 1e-6);
}

TEST(GearShift, ProcessDisturbancesChangeTheShiftByTheirSeedAndTheirWorkBalancesToo) {
  GearShiftOptions o;
  o.integrator.relative_tolerance = 1e-9;
  o.integrator.absolute_tolerance = 1e-9;
  o.disturbance.engine_torque = 10.0;  // N·m per 1 ms sample
  o.disturbance.road_torque = 500.0;
  o.disturbance.clutch_torque = 5.0;
  o.disturbance.friction_factor_walk = 0.05;  // 1/√s
  const VehicleConfig phhv = load_vehicle("phhv");
  const GearShiftRun a = simulate_gear_shift(phhv, o), again = simulate_gear_shift(phhv, o);
  o.disturbance_seed = 2;
  const GearShiftRun b = simulate_gear_shift(phhv, o);
  ASSERT_TRUE(a.completed) << a.message;
  ASSERT_TRUE(b.completed) << b.message;
  // Their work is an input of the balance (Powertrain::external_work()).
  EXPECT_LT(std::abs(a.metrics.energy_residual_relative), 1e-6);
  EXPECT_EQ(a.trajectory.values, again.trajectory.values);
  EXPECT_NE(a.metrics.clutch_work, b.metrics.clutch_work);
  // The clutch's friction factor walks over the engagement only: 1 before it, constant after.
  const auto factor = a.trajectory.column("engine_clutch_friction_factor");
  EXPECT_EQ(factor.front(), 1.0);
  EXPECT_NE(factor.back(), 1.0);
  EXPECT_EQ(factor.back(), factor[factor.size() - 100]);
}

TEST(GearShift, ADisturbedEngagementBranchedFromTheSharedShiftIsTheWholeDisturbedShifts) {
  const VehicleConfig phhv = load_vehicle("phhv");
  GearShiftOptions o;
  o.integrator.relative_tolerance = 1e-8;
  o.integrator.absolute_tolerance = 1e-10;
  const GearShiftRun undisturbed = simulate_gear_shift(phhv, o);
  o.disturbance.engine_torque = 10.0;
  o.disturbance.road_torque = 500.0;
  o.disturbance.clutch_torque = 5.0;
  o.disturbance.friction_factor_walk = 0.05;
  o.disturbance_seed = 7;
  const GearShiftRun whole = simulate_gear_shift(phhv, o);
  const GearShiftRun branch = DisturbedEngagements(phhv, o, undisturbed, 0.5).run(7);
  ASSERT_TRUE(branch.completed) << branch.message;
  // The same engagement: the lock at the same time, the same clutch disc speed at every sample
  // (to CVODE's tolerance: the branch starts with a fresh Jacobian).
  auto engagement = [](const GearShiftRun& r) {
    for (const auto& p : r.phases)
      if (p.phase == ShiftPhase::kClutchEngagement) return p;
    return ShiftPhaseRecord{};
  };
  EXPECT_NEAR(engagement(branch).start, engagement(whole).start, 1e-8);  // s, 8e-10: the event located anew
  EXPECT_NEAR(engagement(branch).end, engagement(whole).end, 1e-8);      // 8e-10 s
  const auto t = branch.trajectory.time, w = branch.trajectory.column("speed_clutch_rad_per_s");
  const auto tw = whole.trajectory.time, ww = whole.trajectory.column("speed_clutch_rad_per_s");
  const std::size_t offset = static_cast<std::size_t>(std::lround(t.front() * 1000.0));
  double largest = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    ASSERT_NEAR(t[k], tw[offset + k], 1e-12);
    largest = std::max(largest, std::abs(w[k] - ww[offset + k]));
  }
  EXPECT_LT(largest, 1e-5);  // rad/s: 3.9e-6, rtol 1e-8 of the disc's 130 rad/s
}

TEST(GearShift, TheLqrFedByTheEkfShiftsAsWellAsWithTheTrueState) {
  // Thesis §6.3: the clutch speed is not measured; the engagement's LQR runs on the EKF's estimate.
  GearShiftOptions truth_fed, ekf_fed;
  ekf_fed.estimated_feedback = true;
  const VehicleConfig v = load_vehicle("phhv");
  const GearShiftRun a = simulate_gear_shift(v, truth_fed), b = simulate_gear_shift(v, ekf_fed);
  ASSERT_TRUE(a.completed) << a.message;
  ASSERT_TRUE(b.completed) << b.message;
  EXPECT_NEAR(b.metrics.duration, a.metrics.duration, 0.05 * a.metrics.duration);
  EXPECT_NEAR(b.metrics.clutch_work, a.metrics.clutch_work, 0.10 * a.metrics.clutch_work);
  EXPECT_NEAR(b.metrics.accel_drop, a.metrics.accel_drop, 0.05);
  EXPECT_NEAR(b.metrics.speed_change, a.metrics.speed_change, 0.05 / 3.6);
}

TEST(GearShift, CompletesWhateverTheSettlingTimeBeforeIt) {
  // After 1 s of settling the engagement's LQR asks to open the clutch near lock-up; a command
  // clamped at zero made CVODE fail there.
  const VehicleConfig v = load_vehicle("phhv");
  for (double settle : {0.3, 1.0, 1.5}) {
    GearShiftOptions o;
    o.settle_time = settle;
    const GearShiftRun run = simulate_gear_shift(v, o);
    EXPECT_TRUE(run.completed) << settle << " s: " << run.message;
  }
}

TEST(GearShift, RefusesGearsThatAreNotNeighboursASpeedOutsideTheGearsAndNoPedal) {
  const VehicleConfig v = load_vehicle("phhv");
  GearShiftOptions skip, fast, idle;
  skip.to_gear = 5;
  EXPECT_THROW(simulate_gear_shift(v, skip), ParameterError);
  fast.speed = 30.0;  // 108 km/h: beyond the engine's speed in 3rd gear
  EXPECT_THROW(simulate_gear_shift(v, fast), ParameterError);
  idle.pedal = 0.0;
  EXPECT_THROW(simulate_gear_shift(v, idle), ParameterError);
}

}  // namespace
}  // namespace hhv::transient
