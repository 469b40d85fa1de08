// `hhv shift-capability`: the JSON keys, shares in [0, 1], the HDF5 file, a pressure outside
// the HPA's range allowed with a note, and bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

TEST(ShiftCapabilityCommand, JsonHasSchedulePointsAndCyclesWithTheirSharesAndWritesTheFile) {
  test::TempDir dir;
  const auto out = dir.path() / "cap.h5";
  const auto r = test::run_hhv(
      "shift-capability --cycle ece15,eudc --cap-demand --grid-pressure 61 "
      "--grid-displacement 21 --json -o " +
      test::quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["schedule_cycle"], "ece15");
  ASSERT_EQ(j["schedule_points"].size(), 110u);  // 5 pairs × up/down × 11 pedal points
  int at17 = 0, at40 = 0;
  for (const auto& p : j["schedule_points"]) {
    for (const char* key : {"from_gear", "to_gear", "speed_kmh", "required_N", "available_N", "compensable"})
      ASSERT_TRUE(p.contains(key)) << key;
    EXPECT_GE(p["available_N"]["40_MPa"].get<double>(), p["available_N"]["17_MPa"].get<double>());
    at17 += p["compensable"]["17_MPa"].get<bool>();
    at40 += p["compensable"]["40_MPa"].get<bool>();
  }
  EXPECT_GT(at40, at17);
  EXPECT_EQ(j["schedule_compensable_points"]["17_MPa"], at17);
  ASSERT_EQ(j["cycles"].size(), 2u);
  EXPECT_EQ(j["cycles"][1]["cycle"], "eudc");
  for (const auto& c : j["cycles"]) {
    EXPECT_GT(c["shift_events"].get<int>(), 0);
    for (const char* key : {"17_MPa", "40_MPa", "actual_pressure"}) {
      const double s = c["compensable_share"][key].get<double>();
      EXPECT_GE(s, 0.0) << key;
      EXPECT_LE(s, 1.0) << key;
    }
    EXPECT_LE(c["compensable_share"]["17_MPa"].get<double>(), c["compensable_share"]["40_MPa"].get<double>());
  }
  EXPECT_TRUE(j["outside_hpa_range_MPa"].empty());
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(ShiftCapabilityCommand, PressureOutsideTheHpaRangeIsAllowedWithANote) {
  const auto r = test::run_hhv(
      "shift-capability --cycle ece15 --pressures-MPa 10,45 --grid-pressure 61 "
      "--grid-displacement 21 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outside_hpa_range_MPa"], nlohmann::json::parse("[10, 45]"));
  EXPECT_TRUE(j["cycles"][0]["compensable_share"].contains("45_MPa"));
  EXPECT_NE(r.err.find("45 MPa lies outside the HPA's working range [17, 40] MPa"), std::string::npos) << r.err;
}

TEST(ShiftCapabilityCommand, BadInputExitsTwoWithOneLineAndNoOutputFile) {
  test::expect_failure("shift-capability --cycle nosuchcycle", 2, "nosuchcycle");
  test::expect_failure("shift-capability --cycle ece15 --pressures-MPa 17,-5", 2,
                       "--pressures-MPa = -5 MPa must be > 0");
  test::expect_failure("shift-capability --cycle ece15 --pressures-MPa 0", 2, "--pressures-MPa = 0 MPa must be > 0");
  test::expect_failure("shift-capability --cycle ece15,ece15", 2, "--cycle ece15 is given twice");
  test::expect_failure("shift-capability --cycle ece15 --pressures-MPa 17,17", 2, "--pressures-MPa 17 is given twice");
  test::expect_failure("shift-capability --cycle ece15 --vehicle original", 2, "has no hydraulic drive");
}

}  // namespace
}  // namespace hhv
