// DPM's standard HEV example on the generic DP engine (dp/problems/dpm_hev.hpp): the
// optimum against DPM's own result (GNU Octave 7.3, recorded in PROBLEM.md) and the
// model's structure. Skipped when ../shared/data is absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "dp/problems/dpm_hev.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::dp {
namespace {

using ::testing::HasSubstr;

constexpr double kDpmLineFuel61x21_kg = 0.1203050;   // PROBLEM.md, boundary line, 61 × 21
constexpr double kDpmPlainFuel61x21_kg = 0.1360520;  // PROBLEM.md, no boundary method, 61 × 21

std::filesystem::path folder() { return test::shared_data_dir() / "dpm_hev_example"; }

TEST(DpmHev, LoadsTheTablesOfTheExample) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  const DpmHevData d = load_dpm_hev_data(folder());
  EXPECT_EQ(d.speed_mps.size(), 661u);
  EXPECT_EQ(d.motor_efficiency.axis(0).size(), 13u);
  EXPECT_EQ(d.motor_efficiency.axis(1).size(), 17u);
  EXPECT_DOUBLE_EQ(d.battery_v_oc_V(0.5), 247.5);
  EXPECT_EQ(find_dpm_hev_folder(folder()), folder());
  EXPECT_EQ(find_dpm_hev_folder(test::shared_data_dir()), folder());
}

TEST(DpmHev, StandstillCostsNothingAndMotorOnlyBurnsNoFuel) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  const DpmHevData d = load_dpm_hev_data(folder());
  const DpmHevProblem p(d, DpmHevSetup{});
  ASSERT_EQ(d.speed_mps[0], 0.0);
  const auto still = p.drive(0, -1.0);
  EXPECT_TRUE(still.feasible);
  EXPECT_EQ(still.fuel_rate_kg_s, 0.0);
  EXPECT_EQ(still.motor_power_W, 0.0);
  std::size_t k = 0;  // first stage driving forward
  while (!(d.speed_mps[k] > 0 && d.accel_mps2[k] > 0)) ++k;
  const auto electric = p.drive(k, 1.0);
  EXPECT_EQ(electric.engine_torque_Nm, 0.0);
  EXPECT_EQ(electric.fuel_rate_kg_s, 0.0);
  EXPECT_GT(electric.motor_power_W, 0.0);
  const auto engine = p.drive(k, 0.0);  // engine alone: more torque (its drag), fuel, no battery power
  EXPECT_GT(engine.engine_torque_Nm, electric.motor_torque_Nm);
  EXPECT_EQ(engine.motor_power_W, 0.0);
}

TEST(DpmHev, BoundaryLineAtDpmsGridMatchesDpmsOptimum) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  const DpmHevData d = load_dpm_hev_data(folder());
  const DpmHevProblem p(d, DpmHevSetup{});  // 61 × 21
  const DpmHevRun run = solve_dpm_hev(p, DpmHevFinalState::kLine, 2);
  EXPECT_NEAR(run.fuel_kg, kDpmLineFuel61x21_kg, 0.003 * kDpmLineFuel61x21_kg);
  EXPECT_GE(run.soc_final, 0.55 - 1e-9);
  EXPECT_LE(run.soc_final, 0.56 + 1e-9);
  EXPECT_NEAR(run.result.cost, run.fuel_kg, 1e-12);  // no terminal cost inside the window
  // The same optimum with one thread, to the bit (the engine's determinism carries through).
  const DpmHevRun one = solve_dpm_hev(p, DpmHevFinalState::kLine, 1);
  EXPECT_EQ(one.fuel_kg, run.fuel_kg);
  EXPECT_EQ(one.soc_final, run.soc_final);
}

TEST(DpmHev, FinitePenaltyWindowAtDpmsGridIsBiasedHighLikeDpm) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  const DpmHevData d = load_dpm_hev_data(folder());
  const DpmHevProblem p(d, DpmHevSetup{});
  const DpmHevRun plain = solve_dpm_hev(p, DpmHevFinalState::kMyInf, 2);
  const DpmHevRun line = solve_dpm_hev(p, DpmHevFinalState::kLine, 2);
  EXPECT_GE(plain.soc_final, 0.55 - 1e-9);
  EXPECT_LE(plain.soc_final, 0.56 + 1e-9);
  EXPECT_GT(plain.fuel_kg, line.fuel_kg * 1.05);
  EXPECT_NEAR(plain.fuel_kg, kDpmPlainFuel61x21_kg, 0.03 * kDpmPlainFuel61x21_kg);
}

TEST(DpmHev, HardWindowWithoutBoundaryLineErodesToInfeasibleAtDpmsGrid) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  const DpmHevData d = load_dpm_hev_data(folder());
  const DpmHevProblem p(d, DpmHevSetup{});
  // +inf never blends: a point is feasible only if both nodes around it are, so the feasible band
  // loses up to a cell at every stage with little control authority and vanishes before stage 0.
  try {
    solve_dpm_hev(p, DpmHevFinalState::kWindow, 1);
    FAIL() << "expected InfeasibleError";
  } catch (const InfeasibleError& e) {
    EXPECT_THAT(e.what(), HasSubstr("every state of the grid is infeasible"));
  }
}

TEST(DpmHev, NoFinalConstraintSpendsTheBattery) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  const DpmHevData d = load_dpm_hev_data(folder());
  const DpmHevProblem p(d, DpmHevSetup{});
  const DpmHevRun free = solve_dpm_hev(p, DpmHevFinalState::kNone, 2);
  EXPECT_LT(free.soc_final, 0.55);
  EXPECT_LT(free.fuel_kg, kDpmLineFuel61x21_kg);
}

}  // namespace
}  // namespace hhv::dp
