// `hhv dp-example dpm-hev` (experiments/cli/cmd_dp_example.cpp): JSON keys and DPM's optimum, exit
// codes for bad input and an infeasible final window. Skipped when ../shared/data is absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace hhv::cli {
namespace {

using ::testing::HasSubstr;

constexpr double kDpmLineFuel61x21_kg = 0.1203050;  // PROBLEM.md, boundary line, 61 × 21

std::filesystem::path folder() { return test::shared_data_dir() / "dpm_hev_example"; }

TEST(DpmHevCommand, JsonHasTheKeysAndTheOptimum) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  test::TempDir dir;
  const auto out = dir.path() / "hev.h5";
  const auto r = test::run_hhv("dp-example dpm-hev --json --threads 2 --data-dir '" + folder().string() + "' -o '" +
                               out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["fuel_kg"].get<double>(), kDpmLineFuel61x21_kg, 0.003 * kDpmLineFuel61x21_kg);
  EXPECT_GE(j["soc_final"].get<double>(), 0.55 - 1e-9);
  EXPECT_LE(j["soc_final"].get<double>(), 0.56 + 1e-9);
  EXPECT_GT(j["solve_seconds"].get<double>(), 0.0);
  EXPECT_EQ(j["grid"]["soc"].get<double>(), 61.0);
  EXPECT_EQ(j["grid"]["u"].get<double>(), 21.0);
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(DpmHevCommand, BadInputExitsTwoAndInfeasibleExitsThree) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  const auto bad = test::run_hhv("dp-example dpm-hev --final-state levelset");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("must be one of line, window, myinf, none"));
  const auto grid = test::run_hhv("dp-example dpm-hev --grid-soc 1");
  EXPECT_EQ(grid.exit_code, 2);
  EXPECT_THAT(grid.err, HasSubstr("--grid-soc: = 1 must be a whole number in [2, 100000]"));
  test::TempDir dir;
  dir.write("jn1015_stages.csv", "stage,speed_mps,accel_mps2,gear\n0,0,0,1\n1,1,1,7\n");
  const auto table = test::run_hhv("dp-example dpm-hev --data-dir '" + dir.path().string() + "'");
  EXPECT_EQ(table.exit_code, 2);
  EXPECT_THAT(table.err, HasSubstr("jn1015_stages.csv:3"));
  EXPECT_THAT(table.err, HasSubstr("gear"));
  // 2 SoC nodes (0.4, 0.7): no node in the window [0.55, 0.56], and no boundary line to help.
  const auto infeasible = test::run_hhv("dp-example dpm-hev --grid-soc 2 --final-state window");
  EXPECT_EQ(infeasible.exit_code, 3) << infeasible.err;
}

}  // namespace
}  // namespace hhv::cli
