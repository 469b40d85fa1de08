// `hhv gearshift`: the JSON keys for both vehicles, and bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

TEST(GearShiftCommand, CompareGivesBothVehiclesWithTheShiftMetricsAndWritesTheSeries) {
  test::TempDir dir;
  const auto out = dir.path() / "shift.h5";
  const auto r = test::run_hhv("gearshift --from 3 --to 4 --compare --json -o " + test::quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["vehicle"], "phhv");
  EXPECT_EQ(j[1]["vehicle"], "original");
  for (const char* key : {"accel_drop_m_per_s2", "speed_change_kmh", "duration_s", "max_abs_jerk_m_per_s3",
                          "clutch_work_J", "synchronizer_work_J", "hydraulic_energy_kJ"})
    EXPECT_TRUE(j[0].contains(key)) << key;
  EXPECT_GT(j[0]["accel_drop_m_per_s2"].get<double>(), j[1]["accel_drop_m_per_s2"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(GearShiftCommand, BadInputExitsTwoWithOneLineAndNoOutputFile) {
  test::expect_failure("gearshift --from 3 --to 5", 2, "only to a neighbouring gear");
  test::expect_failure("gearshift --from 3 --to 4 --speed-kmh 150", 2, "outside its");
  test::expect_failure("gearshift --from 3 --to 4 --pedal 0", 2, "pedal = 0 must be in (0, 1]");
  test::expect_failure("gearshift --from 0 --to 1", 2, "from_gear = 0 must be in 1..6");
}

}  // namespace
}  // namespace hhv
