// `hhv simulate` and `hhv compare` (experiments/cli/cmd_simulate.cpp, cmd_compare.cpp): JSON keys and
// their relations on the ECE-15 with coarse DP grids, the result file's groups, schedule export
// and reload, the mass sweep, DP below rule-based on the same plant, and the exit codes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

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

const char* kCoarse = " --grid-pressure 61 --grid-displacement 21";

bool has_object(const std::filesystem::path& file, const std::string& path) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  // every intermediate group must exist for H5Lexists
  bool ok = true;
  std::string sofar;
  std::size_t pos = 1;
  while (ok && pos <= path.size()) {
    const std::size_t next = path.find('/', pos);
    sofar = path.substr(0, next);
    ok = H5Lexists(f, sofar.c_str(), H5P_DEFAULT) > 0;
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  H5Fclose(f);
  return ok;
}

TEST(CmdSimulate, RuleBasedJsonKeysAndResultFile) {
  test::TempDir dir;
  const auto out = dir.path() / "sim.h5";
  const auto r = run_hhv("simulate --strategy rule --vehicle phhv --cycle ece15 --mass 7000 --schedule economic --json -o " +
                         quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"fuel_g", "fuel_corrected_g", "p_final_MPa", "braking_energy_kWh", "recovered_energy_kWh",
                        "recovery_rate", "shift_count", "hpm_eff_above_075_share"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["fuel_corrected_g"].get<double>(), j["fuel_g"].get<double>() - j["equivalent_fuel_g"].get<double>(), 1e-9);
  EXPECT_NEAR(j["recovery_rate"].get<double>(),
              j["recovered_energy_kWh"].get<double>() / j["braking_energy_kWh"].get<double>(), 1e-12);
  EXPECT_GT(j["recovery_rate"].get<double>(), 0.3);
  EXPECT_LT(j["recovery_rate"].get<double>(), 1.0);
  EXPECT_GE(j["p_final_MPa"].get<double>(), 17.0);
  EXPECT_LE(j["p_final_MPa"].get<double>(), 40.0);
  EXPECT_GE(j["shift_count"].get<long long>(), 3);
  EXPECT_EQ(j["schedule"], "economic");
  const double scale = j["energy_balance_kWh"]["engine"].get<double>();
  EXPECT_LT(std::abs(j["energy_balance_kWh"]["residual"].get<double>()), 1e-3 * scale);
  for (const char* p : {"/series/speed_kmh", "/series/hpm_displacement", "/series/regen_force_N", "/series/pedal",
                        "/trajectory/pressure_MPa", "/schedule/up_1_2_kmh", "/schedule/down_6_5_kmh",
                        "/braking_rule/regen_N", "/braking_rule/i_curve_rear_N", "/engine_points/torque_Nm", "/summary"})
    EXPECT_TRUE(has_object(out, p)) << p;
}

TEST(CmdSimulate, ExportedScheduleReloadsToTheSameRun) {
  test::TempDir dir;
  const auto csv = dir.path() / "dyn.csv";
  const auto a = run_hhv("simulate --vehicle original --cycle ece15 --schedule dynamic --json --schedule-out " + quoted(csv));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_TRUE(std::filesystem::exists(csv));
  const auto b = run_hhv("simulate --vehicle original --cycle ece15 --json --schedule " + quoted(csv));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_NEAR(ja["fuel_g"].get<double>(), jb["fuel_g"].get<double>(), 1e-6);
  EXPECT_EQ(ja["shift_count"], jb["shift_count"]);
}

TEST(CmdCompare, Table31KeysAndDpBelowRuleOnTheSamePlant) {
  test::TempDir dir;
  const auto out = dir.path() / "cmp.h5";
  const auto r = run_hhv(std::string("compare --cycle ece15 --mass 7000 --json") + kCoarse + " -o " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double odp = j["original_dp_g"], orule = j["original_rule_g"], hdp = j["phhv_dp_g"], hrule = j["phhv_rule_g"];
  EXPECT_LE(odp, orule);
  EXPECT_LE(j["phhv_dp_same_end_g"].get<double>(), j["phhv_rule_raw_g"].get<double>());
  EXPECT_TRUE(j["lower_bound_holds"].get<bool>());
  EXPECT_LT(hdp, odp);
  EXPECT_LT(hrule, orule);
  EXPECT_NEAR(j["reduction_dp"].get<double>(), 1 - hdp / odp, 1e-12);
  EXPECT_NEAR(j["reduction_rule"].get<double>(), 1 - hrule / orule, 1e-12);
  EXPECT_NEAR(j["gap_phhv"].get<double>(), hrule / hdp - 1, 1e-12);
  EXPECT_NEAR(j["gap_original"].get<double>(), orule / odp - 1, 1e-12);
  EXPECT_GT(j["reduction_dp"].get<double>(), 0.05);  // fractions, not percent
  EXPECT_LT(j["reduction_dp"].get<double>(), 0.6);
  for (const char* p : {"/original/dp/series/gear", "/original/rule/series/gear", "/phhv/dp/series/pressure_MPa",
                        "/phhv/rule/series/regen_force_N", "/phhv/schedule/up_1_2_kmh", "/phhv/braking_rule/regen_N",
                        "/phhv/dp/gear_distribution/pedal", "/original/dp/gear_distribution/gear"})
    EXPECT_TRUE(has_object(out, p)) << p;
}

TEST(CmdCompare, MassSweepGivesOnePointPerMass) {
  const auto r = run_hhv(std::string("compare --cycle ece15 --mass-sweep 3300:10700:2 --json") + kCoarse);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["points"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["points"][0]["mass_kg"].get<double>(), 3300.0);
  EXPECT_DOUBLE_EQ(j["points"][1]["mass_kg"].get<double>(), 10700.0);
  EXPECT_GT(j["points"][1]["original_dp_g"].get<double>(), j["points"][0]["original_dp_g"].get<double>());
  EXPECT_TRUE(j["lower_bound_holds"].get<bool>());
  EXPECT_THAT(r.err, HasSubstr("10700 kg (2/2)"));  // progress on stderr
}

TEST(CmdCompare, BadInputAndInfeasibleCycles) {
  expect_failure("compare --cycle ece15 --mass-sweep 3300:10700", 2, "--mass-sweep = 3300:10700 must be LO:HI:N");
  expect_failure("compare --cycle ece15 --mass 7000 --mass-sweep 3300:10700:3", 2, "not both");
  expect_failure("simulate --cycle ece15 --schedule nosuch.csv", 2, "--schedule = nosuch.csv");
  expect_failure("simulate --cycle ece15 --strategy magic", 2, "--strategy");
  // the NEDC's 120 km/h is beyond the 7000 kg truck without --cap-demand
  expect_failure("simulate --vehicle original --cycle nedc --schedule economic", 3, "step");
}

}  // namespace
}  // namespace hhv
