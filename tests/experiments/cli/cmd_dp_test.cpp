// `hhv dp`: JSON keys and values on a short cycle, the result file, and the exit codes of bad
// input (2) and of a cycle the vehicle cannot follow (3), each with a one-line message and no file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;
using test::expect_failure;
using test::quoted;
using test::run_hhv;

TEST(CmdDp, Ece15JsonHasTheFuelModesGearsAndFinalPressure) {
  test::TempDir dir;
  const auto out = dir.path() / "dp.h5";
  const auto r = run_hhv("dp --vehicle phhv --cycle ece15 --mass 7000 --grid-pressure 47 --grid-displacement 11 --json -o " +
                         quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double fuel = j["fuel_g"].get<double>(), km = j["distance_km"].get<double>();
  EXPECT_NEAR(km, 0.994, 0.003);
  EXPECT_GT(fuel, 50.0);
  EXPECT_LT(fuel, 400.0);
  // controllers/run_evaluation.hpp: the eq (3.17)-corrected fuel as diesel volume per distance
  EXPECT_NEAR(j["fuel_L_per_100km"].get<double>(), j["fuel_corrected_g"].get<double>() / 1e3 / 0.835 / km * 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(j["p_initial_MPa"].get<double>(), 30.0);
  EXPECT_GE(j["p_final_MPa"].get<double>(), 30.0 - 1e-9);
  EXPECT_LE(j["p_final_MPa"].get<double>(), 30.2 + 1e-9);
  double modes = 0, gears = 0;
  for (auto& [k, v] : j["mode_share"].items()) modes += v.get<double>();
  for (auto& [k, v] : j["gear_share"].items()) gears += v.get<double>();
  EXPECT_NEAR(modes, 1.0, 1e-9);
  EXPECT_NEAR(gears, 1.0, 1e-9);
  EXPECT_NEAR(j["mode_share"]["standstill"].get<double>(), 60.0 / 195.0, 1e-9);  // ECE-15 idle time (cycle info: 60 s)
  EXPECT_EQ(j["grid"]["pressure"].get<double>(), 47.0);
  EXPECT_EQ(j["grid"]["displacement"].get<double>(), 11.0);
  EXPECT_EQ(j["evaluations"].get<long long>() >= 195LL * 47 * 66, true);
  EXPECT_TRUE(std::filesystem::exists(out));
}

// 41 nodes on [17, 40] MPa are 0.575 MPa apart, none in [30, 30.2]: the window widens to one grid
// spacing (dp::VehicleProblem::final_window), and the summary says so.
TEST(CmdDp, FinalWindowWidensToOneGridSpacingOnACoarseGrid) {
  const auto r = run_hhv("dp --vehicle phhv --cycle ece15 --grid-pressure 41 --grid-displacement 11 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["final_window_MPa"]["lo"].get<double>(), 30.0);
  EXPECT_NEAR(j["final_window_MPa"]["hi"].get<double>(), 30.0 + 1.01 * 23.0 / 40.0, 1e-12);
  EXPECT_GE(j["p_final_MPa"].get<double>(), 30.0 - 1e-9);
  EXPECT_LE(j["p_final_MPa"].get<double>(), j["final_window_MPa"]["hi"].get<double>() + 1e-9);
}

TEST(CmdDp, CompareTablePrintsTheReduction) {
  const auto r = run_hhv("dp --vehicle phhv --compare-with original --cycle ece15 --grid-pressure 47 --grid-displacement 11");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("reduction_%"));
  EXPECT_THAT(r.out, HasSubstr("original"));
}

TEST(CmdDp, BadInputExitsTwoWithOneLine) {
  expect_failure("dp --vehicle phhv --cycle ece15 --grid-pressure 1", 2, "--grid-pressure = 1 must be >= 2");
  expect_failure("dp --vehicle phhv --cycle ece15 --grid-displacement 1", 2, "--grid-displacement = 1 must be >= 2");
  expect_failure("dp --vehicle phhv --cycle ece15 --p-min-MPa 40 --p-max-MPa 17", 2,
                 "--p-min-MPa = 40 MPa must be < --p-max-MPa = 17 MPa");
  expect_failure("dp --vehicle phhv --cycle ece15 --p0-MPa 45", 2, "--p0-MPa");
  expect_failure("dp --vehicle nosuchtruck --cycle ece15", 2, "nosuchtruck");
  expect_failure("dp --vehicle phhv --cycle nosuchcycle", 2, "nosuchcycle");
  expect_failure("dp --vehicle phhv --cycle ece15 --grid-displacement 10", 2, "must be odd");
  expect_failure("dp --vehicle phhv --cycle ece15 --gear-state", 2, "--gear-state is for a vehicle without hydraulics");
  expect_failure("dp --vehicle original --cycle ece15 --gear-state --shift-penalty-g -1", 2, "--shift-penalty-g");
}

TEST(CmdDp, GearStateCountsFewerShiftsForALittleFuel) {
  const auto a = run_hhv("dp --vehicle original --cycle ece15 --json");
  const auto b = run_hhv("dp --vehicle original --cycle ece15 --gear-state --shift-penalty-g 1 --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_LT(jb["shift_count"].get<long long>(), ja["shift_count"].get<long long>());
  EXPECT_GE(jb["fuel_g"].get<double>(), ja["fuel_g"].get<double>() - 1e-9);
  EXPECT_EQ(jb["shift_penalty_g"].get<double>(), 1.0);
}

TEST(CmdDp, ImpossibleCycleExitsThreeNamingTheStep) {
  test::TempDir dir;
  const auto csv = dir.write("drag.csv", "time_s,speed_kmh\n0,0\n1,0\n2,25\n3,50\n4,50\n");
  expect_failure("dp --vehicle phhv --cycle " + quoted(csv), 3, "step 1 ");
  expect_failure("dp --vehicle original --cycle " + quoted(csv), 3, "above the engine's capability");
}

}  // namespace
}  // namespace hhv

namespace hhv {
namespace {

TEST(CmdDp, CompareJsonIsOneDocumentWithBothRunsAndTheReduction) {
  const auto r = test::run_hhv(
      "dp --vehicle phhv --compare-with original --cycle ece15 --grid-pressure 47 --grid-displacement 11 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double phhv = j["vehicle"]["fuel_g"].get<double>(), original = j["compare_with"]["fuel_g"].get<double>();
  EXPECT_LT(phhv, original);
  EXPECT_NEAR(j["reduction"].get<double>(), 1.0 - phhv / original, 1e-12);
}

TEST(CmdDp, IdlingPolicyCostsAtLeastTheIdleFuelOfTheStandstillTime) {
  const std::string base = "dp --vehicle phhv --cycle ece15 --grid-pressure 47 --grid-displacement 11 --json";
  const auto stop = nlohmann::json::parse(test::run_hhv(base + " --engine-stop start-stop").out);
  const auto idle = nlohmann::json::parse(test::run_hhv(base + " --engine-stop idle").out);
  // ECE-15 stands still 60 s; the default engine idles at 0.185 g/s (core/engine.hpp), and idling
  // while the HPM drives alone costs more on top.
  EXPECT_GE(idle["fuel_g"].get<double>() - stop["fuel_g"].get<double>(), 60.0 * 0.185 - 0.05);
  EXPECT_EQ(test::run_hhv(base + " --engine-stop sometimes").exit_code, 2);
}

}  // namespace
}  // namespace hhv
