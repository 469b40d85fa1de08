// `hhv simulate` and `hhv compare` (experiments/cli/cmd_simulate.cpp, cmd_compare.cpp) on the ECE-15
// with coarse DP grids: JSON keys, the result file's groups, schedule export and reload; the
// comparison's figures against separate `hhv dp` and `hhv simulate` runs and eq (3.17) from the
// closed-form HPA energy; DP below rule-based on the same plant; the mass sweep; the exit codes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using test::expect_failure;
using test::quoted;
using test::run_hhv;
using ::testing::HasSubstr;

// Displacement steps of 0.05: with 0.1 the 3300 kg DP no longer bounds the rule's continuous
// displacement (62.6 vs 61.8 g on ECE 15 at its end pressure).
const char* kCoarse = " --grid-pressure 61 --grid-displacement 41";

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

// kWh, HPA energy above the pre-charge, eq (2.16), at the design point (§2.3.2: P0 = 17 MPa,
// V0 = 70 L, k = 1.4).
double hpa_energy_kWh(double p_MPa) {
  const double p0 = 17e6, v0 = 0.070, k = 1.4;
  return p0 * v0 / (k - 1.0) * (std::pow(p_MPa * 1e6 / p0, (k - 1.0) / k) - 1.0) / 3.6e6;
}

TEST(CmdSimulate, RuleBasedJsonKeysAndResultFile) {
  test::TempDir dir;
  const auto out = dir.path() / "sim.h5";
  const auto r = run_hhv(
      "simulate --strategy rule --vehicle phhv --cycle ece15 --mass 7000 --schedule economic --json -o " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"fuel_g", "fuel_corrected_g", "p_final_MPa", "braking_energy_kWh", "recovered_energy_kWh",
                        "recovery_rate", "shift_count", "hpm_eff_above_075_share"})
    EXPECT_TRUE(j.contains(k)) << k;
  // eq (3.17) with E_HPA of eq (2.16) at the printed end pressure
  const double e_hpa = hpa_energy_kWh(j["p_final_MPa"]) - hpa_energy_kWh(j["p_initial_MPa"]);
  const double equivalent =
      e_hpa * j["hpm_mean_efficiency"].get<double>() * j["engine_mean_bsfc_g_per_kWh"].get<double>();
  EXPECT_NEAR(j["hpa_energy_change_kWh"].get<double>(), e_hpa, 1e-12);
  EXPECT_NEAR(j["equivalent_fuel_g"].get<double>(), equivalent, 1e-12 * std::abs(equivalent));
  EXPECT_NEAR(j["fuel_corrected_g"].get<double>(), j["fuel_g"].get<double>() - equivalent, 1e-9);
  EXPECT_NEAR(j["recovery_rate"].get<double>(),
              j["recovered_energy_kWh"].get<double>() / j["braking_energy_kWh"].get<double>(), 1e-12);
  EXPECT_GT(j["recovery_rate"].get<double>(), 0.3);
  EXPECT_LT(j["recovery_rate"].get<double>(), 1.0);
  EXPECT_GE(j["p_final_MPa"].get<double>(), 17.0);
  EXPECT_LE(j["p_final_MPa"].get<double>(), 40.0);
  EXPECT_GE(j["shift_count"].get<long long>(), 3);
  EXPECT_EQ(j["schedule"], "economic");
  const double scale = j["bookkeeping_balance_kWh"]["engine"].get<double>();
  EXPECT_LT(std::abs(j["bookkeeping_balance_kWh"]["residual"].get<double>()), 1e-3 * scale);
  for (const char* p :
       {"/series/speed_kmh", "/series/hpm_displacement", "/series/regen_force_N", "/series/pedal",
        "/trajectory/pressure_MPa", "/schedule/up_1_2_kmh", "/schedule/down_6_5_kmh", "/braking_rule/regen_N",
        "/braking_rule/i_curve_rear_N", "/engine_points/torque_Nm", "/summary"})
    EXPECT_TRUE(has_object(out, p)) << p;
}

TEST(CmdSimulate, ExportedScheduleReloadsToTheSameRun) {
  test::TempDir dir;
  const auto csv = dir.path() / "dyn.csv";
  const auto a =
      run_hhv("simulate --vehicle original --cycle ece15 --schedule dynamic --json --schedule-out " + quoted(csv));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_TRUE(std::filesystem::exists(csv));
  const auto b = run_hhv("simulate --vehicle original --cycle ece15 --json --schedule " + quoted(csv));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_NEAR(ja["fuel_g"].get<double>(), jb["fuel_g"].get<double>(), 1e-6);
  EXPECT_EQ(ja["shift_count"], jb["shift_count"]);
}

nlohmann::json run_json(const std::string& args) {
  const auto r = run_hhv(args + " --json");
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

TEST(CmdCompare, Table31FiguresAreThoseOfSeparateDpAndRuleRuns) {
  // 117 pressure nodes are 0.198 MPa apart, inside the 0.2 MPa final window, so `hhv dp` and the
  // comparison's DP end in the same window.
  const std::string same = " --cycle ece15 --mass 7000 --grid-pressure 117 --grid-displacement 21";
  test::TempDir dir;
  const auto out = dir.path() / "cmp.h5";
  const auto j = run_json("compare" + same + " -o " + quoted(out));
  ASSERT_TRUE(j.contains("original_dp_g"));
  const auto dp_original = run_json("dp --vehicle original" + same);
  const auto dp_phhv = run_json("dp --vehicle phhv" + same);
  const auto rule_original = run_json("simulate --strategy rule --vehicle original" + same);
  const auto rule_phhv = run_json("simulate --strategy rule --vehicle phhv" + same);
  ASSERT_TRUE(dp_original.contains("fuel_g") && dp_phhv.contains("fuel_g"));
  ASSERT_TRUE(rule_original.contains("fuel_g") && rule_phhv.contains("fuel_g"));

  // Each figure is the run of the same vehicle, cycle and options on its own, to the bit.
  EXPECT_EQ(j["original_dp_g"].get<double>(), dp_original["fuel_g"].get<double>());
  EXPECT_EQ(j["phhv_dp_raw_g"].get<double>(), dp_phhv["fuel_g"].get<double>());
  EXPECT_EQ(j["phhv_dp_p_final_MPa"].get<double>(), dp_phhv["p_final_MPa"].get<double>());
  EXPECT_EQ(j["original_rule_g"].get<double>(), rule_original["fuel_g"].get<double>());
  EXPECT_EQ(j["phhv_rule_raw_g"].get<double>(), rule_phhv["fuel_g"].get<double>());
  EXPECT_EQ(j["phhv_rule_g"].get<double>(), rule_phhv["fuel_corrected_g"].get<double>());
  EXPECT_EQ(j["phhv_rule_p_final_MPa"].get<double>(), rule_phhv["p_final_MPa"].get<double>());
  EXPECT_EQ(j["shift_count_phhv_rule"], rule_phhv["shift_count"]);

  // Eq (3.17): the equivalent fuel of the energy left in the HPA, E_HPA (eq 2.16, from the printed
  // end pressure) times the run's mean HPM efficiency times its mean engine BSFC.
  const double e_rule = hpa_energy_kWh(j["phhv_rule_p_final_MPa"]) - hpa_energy_kWh(30.0);
  const double equivalent = e_rule * j["phhv_rule_hpm_mean_efficiency"].get<double>() *
                            j["phhv_rule_engine_mean_bsfc_g_per_kWh"].get<double>();
  EXPECT_NEAR(j["phhv_rule_equivalent_fuel_g"].get<double>(), equivalent, 1e-12 * std::abs(equivalent));
  EXPECT_NEAR(j["phhv_rule_g"].get<double>(), j["phhv_rule_raw_g"].get<double>() - equivalent, 1e-12 * 200.0);
  EXPECT_NEAR(rule_phhv["hpa_energy_change_kWh"].get<double>(), e_rule, 1e-12);
  // The DP ends a little above 30 MPa: its correction has that sign and, with an HPM efficiency
  // below one, is at most E_HPA times the DP run's engine BSFC.
  const double e_dp = hpa_energy_kWh(dp_phhv["p_final_MPa"]) - hpa_energy_kWh(30.0);
  const double dp_correction = j["phhv_dp_raw_g"].get<double>() - j["phhv_dp_g"].get<double>();
  EXPECT_GT(e_dp, 0.0);
  EXPECT_GT(dp_correction, 0.0);
  EXPECT_LT(dp_correction, e_dp * dp_phhv["engine_mean_bsfc_g_per_kWh"].get<double>());

  // The ratios from the separate runs' figures.
  const double odp = dp_original["fuel_g"], orule = rule_original["fuel_g"], hrule = rule_phhv["fuel_corrected_g"];
  EXPECT_NEAR(j["reduction_rule"].get<double>(), 1.0 - hrule / orule, 1e-15);
  EXPECT_NEAR(j["gap_original"].get<double>(), orule / odp - 1.0, 1e-15);
  const double hdp = j["phhv_dp_g"];  // the raw DP fuel checked above, corrected by eq (3.17)
  EXPECT_NEAR(j["reduction_dp"].get<double>(), 1.0 - hdp / odp, 1e-15);
  EXPECT_NEAR(j["gap_phhv"].get<double>(), hrule / hdp - 1.0, 1e-15);
  EXPECT_LT(hdp, odp);
  EXPECT_LT(hrule, orule);

  // The DP is a lower bound of the rule on the same plant and end pressure.
  EXPECT_LE(odp, orule);
  EXPECT_LE(j["phhv_dp_same_end_g"].get<double>(), j["phhv_rule_raw_g"].get<double>());
  EXPECT_GE(j["phhv_dp_same_end_p_final_MPa"].get<double>(), j["phhv_rule_p_final_MPa"].get<double>());
  EXPECT_LE(j["phhv_dp_same_end_p_final_MPa"].get<double>(), j["phhv_rule_p_final_MPa"].get<double>() + 0.2);
  EXPECT_TRUE(j["lower_bound_holds"].get<bool>());
  for (const char* p : {"/original/dp/series/gear", "/original/rule/series/gear", "/phhv/dp/series/pressure_MPa",
                        "/phhv/rule/series/regen_force_N", "/phhv/schedule/up_1_2_kmh", "/phhv/braking_rule/regen_N",
                        "/phhv/dp/gear_distribution/pedal", "/original/dp/gear_distribution/gear"})
    EXPECT_TRUE(has_object(out, p)) << p;
}

TEST(CmdCompare, MpcFiguresAreThoseOfItsSimulateRunWithItsSpeed) {
  const std::string mpc =
      " --cycle ece15 --step 2 --mass 7000 --threads 1 --mpc-grid-pressure 41 --mpc-grid-displacement 15" +
      std::string(kCoarse);
  const auto sim = run_json("simulate --strategy mpc" + mpc);
  const auto j = run_json("compare --strategies rule,mpc" + mpc);
  ASSERT_TRUE(sim.contains("fuel_corrected_g") && j.contains("phhv_mpc_g"));
  EXPECT_EQ(j["phhv_mpc_g"].get<double>(), sim["fuel_corrected_g"].get<double>());
  EXPECT_NEAR(j["gap_mpc"].get<double>(), j["phhv_mpc_g"].get<double>() / j["phhv_dp_g"].get<double>() - 1.0, 1e-15);
  EXPECT_LE(std::abs(j["energy_audit.phhv_mpc"]["residual_relative"].get<double>()), 1e-3);
  // without eq (3.17): the raw fuel against the DP solved to the MPC's own end pressure (on these
  // coarse grids, 41 x 15 for the MPC and 61 x 41 for the DP, 3.1 % apart)
  const double same_end = j["phhv_mpc_dp_same_end_g"];
  EXPECT_NEAR(j["gap_mpc_same_end"].get<double>(), sim["fuel_g"].get<double>() / same_end - 1.0, 1e-12);
  EXPECT_LT(std::abs(j["gap_mpc_same_end"].get<double>()), 0.05);
  EXPECT_GT(sim["real_time_factor"].get<double>(), 0.0);  // its value is bench/mpc_bench.cpp's
  EXPECT_GT(sim["step_seconds_max"].get<double>(), 0.0);
  EXPECT_GE(sim["step_seconds_max"].get<double>(), sim["step_seconds_mean"].get<double>());
  EXPECT_GT(j["phhv_mpc_real_time_factor"].get<double>(), 0.0);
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
  EXPECT_THAT(r.err, HasSubstr("3300 kg done"));  // progress on stderr, in the order points finish
  EXPECT_THAT(r.err, HasSubstr("10700 kg done"));
  EXPECT_THAT(r.err, HasSubstr("done (2/2)"));
}

TEST(CmdCompare, MassSweepPointsRunInParallelWithTheSameBitsAsOneByOne) {
  const std::string sweep = std::string("compare --cycle ece15 --mass-sweep 3300:10700:3 --json") + kCoarse;
  const auto serial = run_hhv(sweep + " --threads 1"), parallel = run_hhv(sweep + " --threads 2");
  ASSERT_EQ(serial.exit_code, 0) << serial.err;
  ASSERT_EQ(parallel.exit_code, 0) << parallel.err;
  const auto figures = [](const std::string& out) {  // all but the wall times
    nlohmann::json j = nlohmann::json::parse(out);
    for (auto& p : j["points"])
      for (auto it = p.begin(); it != p.end();)
        it = it.key().find("seconds") != std::string::npos || it.key().find("real_time") != std::string::npos
                 ? p.erase(it)
                 : std::next(it);
    return j;
  };
  const nlohmann::json one = figures(serial.out), two = figures(parallel.out);
  ASSERT_EQ(two["points"].size(), 3u);
  EXPECT_EQ(one, two);
  EXPECT_GT(two["points"][2]["phhv_dp_g"].get<double>(), two["points"][0]["phhv_dp_g"].get<double>());
}

TEST(CmdCompare, BadInputAndInfeasibleCycles) {
  expect_failure("compare --cycle ece15 --mass-sweep 3300:10700", 2, "--mass-sweep = 3300:10700 must be LO:HI:N");
  expect_failure("compare --cycle ece15 --mass 7000 --mass-sweep 3300:10700:3", 2, "not both");
  expect_failure("simulate --cycle ece15 --schedule nosuch.csv", 2, "--schedule = nosuch.csv");
  expect_failure("simulate --cycle ece15 --strategy magic", 2, "--strategy");
  expect_failure("simulate --cycle ece15 --strategy mpc --mpc-horizon-s 0", 2, "--mpc-horizon-s = 0 must be > 0");
  expect_failure("simulate --cycle ece15 --strategy mpc --mpc-terminal-factor-g-per-kWh -5", 2,
                 "--mpc-terminal-factor-g-per-kWh = -5 g/kWh must be >= 0");
  // the strategies' options are checked before the DP runs of compare
  expect_failure("compare --cycle ece15 --strategies aecms --aecms-target-MPa -1", 2,
                 "--aecms-target-MPa = -1 MPa must be >= 0");
  expect_failure("compare --cycle ece15 --strategies ecms --ecms-factor-g-per-kWh -3", 2,
                 "--ecms-factor-g-per-kWh = -3 g/kWh must be >= 0");
  // the NEDC's 120 km/h is beyond the 7000 kg truck without --cap-demand
  expect_failure("simulate --vehicle original --cycle nedc --schedule economic", 3, "step");
}

}  // namespace
}  // namespace hhv
