#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

TEST(PowerCommand, NedcJsonHasTheSummaryKeysAndWritesTheResultFile) {
  test::TempDir dir;
  const auto out = dir.path() / "power.h5";
  const auto r = test::run_hhv("power --vehicle phhv --cycle nedc --mass 7000 --json -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["duration_s"].get<double>(), 1180.0, 1e-9);
  EXPECT_NEAR(j["distance_km"].get<double>(), 10.931, 0.03);
  for (const char* key : {"max_wheel_power_kW", "max_wheel_torque_Nm", "traction_energy_kWh", "braking_energy_kWh"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["braking_energy_kWh"].get<double>(), 0.5);
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(PowerCommand, MassOverrideChangesTheDemand) {
  const auto light = nlohmann::json::parse(test::run_hhv("power --cycle nedc --mass 3300 --json").out);
  const auto heavy = nlohmann::json::parse(test::run_hhv("power --cycle nedc --mass 10700 --json").out);
  EXPECT_GT(heavy["traction_energy_kWh"].get<double>(), 2.0 * light["traction_energy_kWh"].get<double>());
}

TEST(PowerCommand, BadInputExitsTwoWithOneLineAndNoOutputFile) {
  test::TempDir dir;
  const auto out = dir.path() / "bad.h5";
  const auto bad_toml = dir.write("bad.toml", "[vehicle]\nmass_kg = -1\n");
  const auto bad_cycle = dir.write("bad.csv", "time_s,speed_kmh\n0,0\n1,nan\n");
  struct Case {
    std::string args, expected;
  } cases[] = {
      {"--vehicle '" + bad_toml.string() + "' --cycle nedc", "bad.toml:2: vehicle.mass_kg = -1"},
      {"--vehicle phhv --cycle '" + bad_cycle.string() + "'", "bad.csv:3"},
      {"--vehicle phhv --cycle nedc --mass -7", "vehicle.mass_kg = -7"},
      {"--vehicle phhv --cycle nedc --set hpm.displacement_cc=abc", "hpm.displacement_cc must be a number"},
      {"--vehicle nosuch --cycle nedc", "nosuch"},
      {"--vehicle phhv --cycle nosuchcycle", "nosuchcycle"},
  };
  for (const auto& c : cases) {
    const auto r = test::run_hhv("power " + c.args + " -o '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_THAT(r.err, HasSubstr(c.expected)) << c.args;
    EXPECT_EQ(test::line_count(r.err), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  const auto missing_dir = test::run_hhv("power --cycle nedc -o /nonexistent/dir/x.h5");
  EXPECT_EQ(missing_dir.exit_code, 2);
  EXPECT_THAT(missing_dir.err, HasSubstr("does not exist"));
}

TEST(VehicleCommand, ShowPrintsTheResolvedTomlWithOverrides) {
  const auto r = test::run_hhv("vehicle show phhv --set hpa.gas_volume_L=90");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("[hpa]\npressure_min_MPa = 17\ngas_volume_L = 90\n"));
  const auto bad = test::run_hhv("vehicle show phhv --set hpa.gas_volume=90");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("unknown key 'hpa.gas_volume'"));
}

TEST(Cli, VersionAndUnknownCommands) {
  const auto v = test::run_hhv("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_THAT(v.out, HasSubstr("hhv 0.1.0"));
  EXPECT_EQ(test::run_hhv("frobnicate").exit_code, 2);
}

}  // namespace
}  // namespace hhv

namespace hhv {
namespace {

TEST(MapsCommand, ExportsEngineAndHpmTables) {
  test::TempDir dir;
  const auto out = dir.path() / "maps.h5";
  const auto r = test::run_hhv("maps --vehicle phhv --json -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["hpm_nominal_torque_Nm"].get<double>(), 681.2, 0.1);  // Table 2.2
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_EQ(test::run_hhv("maps --vehicle phhv").exit_code, 2);  // -o is required
}

}  // namespace
}  // namespace hhv
