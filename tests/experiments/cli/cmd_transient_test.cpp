// `hhv launch` and `hhv mode-switch`: JSON keys, sweeps independent of the thread count, exit codes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

TEST(ModeSwitchCommand, JsonHasThePhasesAndMetricsAndWritesTheSeries) {
  test::TempDir dir;
  const auto out = dir.path() / "ms.h5";
  const auto r = test::run_hhv("mode-switch --json -o " + test::quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["phases"].size(), 5u);
  EXPECT_EQ(j["phases"][1]["name"], "engine_cranking");
  for (const char* key : {"max_abs_jerk_m_per_s3", "rms_jerk_m_per_s3", "clutch_work_J", "hydraulic_energy_kJ",
                          "duration_s", "max_speed_error_kmh", "peak_clutch_torque_Nm"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(ModeSwitchCommand, ASweepGivesTheSameRunsOnOneThreadAsOnTwo) {
  const auto one = test::run_hhv("mode-switch --r 0.5,5 --end-time 11 --json --threads 1");
  const auto two = test::run_hhv("mode-switch --r 0.5,5 --end-time 11 --json --threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(nlohmann::json::parse(one.out).size(), 2u);
}

TEST(ModeSwitchCommand, BadWeightsExitTwoAndAnImpossibleStartExitsThree) {
  test::expect_failure("mode-switch --r -1", 2, "r = -1 must be > 0");
  test::expect_failure("mode-switch --feedback maybe", 2, "--feedback");
  test::expect_failure("mode-switch --set hpa.pressure_initial_MPa=18", 2, "already used up");
  // 19.5 MPa: the switch starts at standstill, where the clutch cannot crank the engine.
  test::expect_failure("mode-switch --set hpa.pressure_initial_MPa=19.5", 3, "ignition speed");
}

TEST(LaunchCommand, AFasterThrottleReachesAHigherSpeedWithMoreDriveshaftFluctuation) {
  const auto r = test::run_hhv("launch --throttle-rate 1,8 --end-time 4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_GT(j[1]["final_speed_kmh"].get<double>(), j[0]["final_speed_kmh"].get<double>());
  EXPECT_GT(j[1]["driveshaft_speed_fluctuation_rad_per_s"].get<double>(),
            j[0]["driveshaft_speed_fluctuation_rad_per_s"].get<double>());
}

}  // namespace
}  // namespace hhv
