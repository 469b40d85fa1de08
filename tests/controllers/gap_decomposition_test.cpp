// The gap decomposition (controllers/gap_decomposition.hpp) on the ECE-15 and UDDS cycles at
// 7000 kg: the DP's own trajectory decomposed against itself has no gap in any part (held to its own
// gears or modes the DP finds the same optimum), the parts of the rule's gap add up to it exactly,
// and each restriction of the DP can only cost fuel.
#include "controllers/gap_decomposition.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "controllers/ems_case.hpp"
#include "core/drive_cycle.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::ctl {
namespace {

EmsOptions coarse() {
  EmsOptions o;
  o.plant.cap_demand = true;
  o.problem.pressure_points = 61;
  o.problem.displacement_points = 41;
  o.threads = 1;
  return o;
}

VehicleConfig truck() { return load_vehicle("phhv", {"vehicle.mass_kg=7000"}, HHV_SOURCE_DIR "/data"); }

// Held to its own gears or modes the DP finds its own optimum up to its grid's interpolation: on
// ECE-15 that is 0.35 % of the fuel at 61 pressure nodes, 0.13 % at 231 and below 1e-9 at 921.
TEST(GapDecomposition, TheDpAgainstItselfHasNoGapInAnyPart) {
  const VehicleConfig v = truck();
  const DriveCycle cycle = ece15_cycle();
  EmsOptions o = coarse();
  o.problem.pressure_points = 921;
  EmsCase c(v, cycle, o);
  const EvaluatedRun dp = solve_dp(c, o);
  ASSERT_TRUE(dp.ok()) << dp.run.message;
  const GapDecomposition d = decompose_gap(v, cycle, o, dp, BrakingConstraint::kIdeal);
  ASSERT_TRUE(d.note.empty()) << d.note;
  const double f = dp.metrics.fuel_corrected;
  EXPECT_DOUBLE_EQ(d.dp_ideal, f);  // solved again: the same bits
  EXPECT_EQ(d.total, 0.0);
  EXPECT_EQ(d.braking_constraint, 0.0);
  EXPECT_NEAR(d.gear_choice, 0.0, 1e-9 * f);
  EXPECT_NEAR(d.traction_allocation, 0.0, 1e-9 * f);
  // the DP ends inside its window, where its cost-to-go and eq (3.17) value the end alike
  EXPECT_NEAR(d.end_pressure_valuation, 0.0, 2e-3 * f);
  EXPECT_NEAR(d.remainder, 0.0, 2e-3 * f);
}

TEST(GapDecomposition, RulePartsAddUpToItsGapAndEachRestrictionCostsFuel) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles");
  const VehicleConfig v = truck();
  const DriveCycle cycle = load_drive_cycle("udds", test::shared_data_dir() / "drive_cycles");
  const EmsOptions o = coarse();
  EmsCase c(v, cycle, o);
  const EvaluatedRun dp = solve_dp(c, o);
  ASSERT_TRUE(dp.ok()) << dp.run.message;
  const EvaluatedRun rule = simulate_rule(c, o, make_schedule(c, o, &dp));
  ASSERT_TRUE(rule.ok()) << rule.run.message;
  const GapDecomposition d = decompose_gap(v, cycle, o, rule, strategy_braking("rule", o), &dp);
  ASSERT_TRUE(d.note.empty()) << d.note;
  EXPECT_EQ(d.braking, BrakingConstraint::kIBeta);
  EXPECT_NEAR(d.total, rule.metrics.fuel_corrected - dp.metrics.fuel_corrected, 1e-15);
  const double sum =
      d.braking_constraint + d.end_pressure_valuation + d.gear_choice + d.traction_allocation + d.remainder;
  EXPECT_NEAR(sum, d.total, 1e-12);
  // each DP restriction can only cost fuel (the grid's interpolation aside: 0.1 %)
  const double tol = 1e-3 * d.dp_ideal;
  EXPECT_GE(d.dp_braking, d.dp_ideal - tol);
  EXPECT_GE(d.dp_gears, d.dp_braking - tol);
  EXPECT_GE(d.dp_modes, d.dp_gears - tol);
  EXPECT_GT(d.total, 0.0);  // the rule is causal: it cannot beat the DP
}

}  // namespace
}  // namespace hhv::ctl
