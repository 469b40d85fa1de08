// `hhv dp`: the reference fuel of the UDDS run kept bitwise; on every run the physical invariants
// of its result file (series adding up to the fuel, HPA oil conservation, wheel torque balance,
// eq (2.2) road load, the final window); --compare-with against separate runs; and the exit codes
// of bad input (2) and of a cycle the vehicle cannot follow (3), each with a one-line message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using test::expect_failure;
using test::quoted;
using test::run_hhv;
using ::testing::HasSubstr;

// One /series/<name> dataset of a result file.
std::vector<double> read_series(const std::filesystem::path& file, const std::string& name) {
  std::vector<double> v;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return v;
  const hid_t d = H5Dopen2(f, ("/series/" + name).c_str(), H5P_DEFAULT);
  if (d >= 0) {
    const hid_t space = H5Dget_space(d);
    v.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(space);
    H5Dclose(d);
  }
  H5Fclose(f);
  return v;
}

// m³, HPA oil volume above the pre-charge state, V0 (1 − (P0/P)^(1/k)) with the thesis's design
// point (§2.3.2: 17 MPa, 70 L; adiabatic k = 1.4, §2.2.3).
double hpa_oil_volume(double p_MPa) { return 0.070 * (1.0 - std::pow(17.0 / p_MPa, 1.0 / 1.4)); }

// What every PHHV DP run must satisfy, whatever it chose: the per-step series add up to the
// reported fuel, oil is conserved in the HPA step by step, the wheel torque balance of eq (2.1)
// holds, the road load at constant speed is eq (2.2) with Table 2.1, and the end pressure lies in
// the final window.
void expect_phhv_dp_run_invariants(const nlohmann::json& j, const std::filesystem::path& h5) {
  const auto series = [&](const char* name) {
    std::vector<double> v = read_series(h5, name);
    EXPECT_FALSE(v.empty()) << name;
    return v;
  };
  const auto t = series("time_s"), fuel = series("fuel_g"), rate = series("fuel_rate_g_per_s");
  const auto start_fuel = series("transition_fuel_g");
  const auto p = series("pressure_MPa"), p_next = series("pressure_next_MPa"), q = series("hpm_flow_L_per_s");
  const auto tw = series("wheel_torque_Nm"), tw_engine = series("engine_wheel_torque_Nm");
  const auto tw_hpm = series("hpm_wheel_torque_Nm"), t_brake = series("brake_torque_Nm");
  const auto v = series("speed_kmh"), a = series("accel_mps2"), on = series("engine_on");
  const std::size_t n = t.size();
  ASSERT_GE(n, 2u);
  for (const auto* s : {&fuel, &rate, &p, &p_next, &q, &tw, &tw_engine, &tw_hpm, &t_brake, &v, &a, &on})
    ASSERT_EQ(s->size(), n);
  const double dt = t[1] - t[0], mass = j["mass_kg"].get<double>();
  double fuel_sum = 0.0;
  int cruise_steps = 0;
  for (std::size_t k = 0; k < n; ++k) {
    SCOPED_TRACE(testing::Message() << "step " << k);
    if (k + 1 < n) {
      ASSERT_DOUBLE_EQ(t[k + 1] - t[k], dt);
      EXPECT_NEAR(p_next[k], p[k + 1], 1e-6);  // the DP's trajectory uses its P(V_oil) table: < 1 Pa
    }
    fuel_sum += fuel[k];
    EXPECT_NEAR(fuel[k], rate[k] * dt + start_fuel[k], 1e-12);  // the engine's and its clutch transition's
    EXPECT_GE(fuel[k], 0.0);
    if (on[k] == 0.0) {
      EXPECT_EQ(rate[k], 0.0);
    }
    EXPECT_GE(p[k], 17.0 - 1e-9);
    EXPECT_LE(p[k], 40.0 + 1e-9);
    // The HPA takes in what the HPM does not draw: ΔV_oil = −q Δt.
    EXPECT_NEAR(hpa_oil_volume(p_next[k]) - hpa_oil_volume(p[k]), -q[k] * 1e-3 * dt, 1e-12);
    EXPECT_NEAR(tw[k], tw_engine[k] + tw_hpm[k] - t_brake[k], 1e-9 * (1.0 + std::abs(tw[k])));
    const double mps = v[k] / 3.6;
    if (a[k] == 0.0 && mps > 0.0) {  // T_L = (½ ρ A C_D V² + M g f_r) R_w on the flat
      ++cruise_steps;
      EXPECT_NEAR(tw[k], (0.5 * 1.2255 * 5.63 * 0.7 * mps * mps + mass * 9.81 * 0.018) * 0.439, 1e-9 * tw[k]);
    }
  }
  EXPECT_GT(cruise_steps, 0);
  EXPECT_NEAR(fuel_sum, j["fuel_g"].get<double>(), 1e-12 * fuel_sum);
  const double p0 = j["p_initial_MPa"].get<double>(), pf = j["p_final_MPa"].get<double>();
  EXPECT_EQ(p[0], p0);
  EXPECT_NEAR(p_next[n - 1], pf, 1e-6);
  EXPECT_GE(pf, j["final_window_MPa"]["lo"].get<double>());
  EXPECT_LE(pf, j["final_window_MPa"]["hi"].get<double>());
}

TEST(CmdDp, UddsAt7000kgWithCappedDemandKeepsTheReferenceFuelBitwise) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/udds.csv");
  test::TempDir dir;
  const auto out = dir.path() / "udds.h5";
  const auto r = run_hhv("dp --vehicle phhv --cycle udds --mass 7000 --cap-demand --json -o " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The reference result of the plant on the reference grid (231 × 101, final window [30, 30.2]
  // MPa). Restructuring the plant, the DP adapter or the run evaluation must keep it bitwise; only a
  // deliberate change of the plant model may change it, and that change must say so. Changed by the
  // honest plant (issue 13): a coupled engine between its drag torque and 0 N·m burns the Willans-
  // line fuel instead of overcoming its friction for free (1500.621007646042 → 1550.032394071818 g),
  // the HPM torque acts at the step's mean Δp, so that an HPA step no longer creates energy
  // (→ 1573.0088609065103 g), and the DP's state carries the powertrain's mode, so that clutch,
  // gear and engine-start transitions pay their rotating energy (→ now).
  EXPECT_EQ(j["fuel_g"].get<double>(), 1616.6372940160895);
  EXPECT_THAT(r.out, HasSubstr("\"fuel_g\": 1616.6372940160895,"));
  EXPECT_EQ(j["grid"]["pressure"].get<double>(), 231.0);
  EXPECT_EQ(j["grid"]["displacement"].get<double>(), 101.0);
  EXPECT_GT(j["capped_steps"].get<long long>(), 0);
  expect_phhv_dp_run_invariants(j, out);
}

TEST(CmdDp, Ece15RunAddsUpConservesOilAndEndsInTheWindow) {
  test::TempDir dir;
  const auto out = dir.path() / "dp.h5";
  const auto r = run_hhv(
      "dp --vehicle phhv --cycle ece15 --mass 7000 --grid-pressure 47 --grid-displacement 11 --json -o " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  expect_phhv_dp_run_invariants(j, out);
  const double km = j["distance_km"].get<double>();
  EXPECT_NEAR(km, 0.994, 0.003);
  // controllers/run_evaluation.hpp: the eq (3.17)-corrected fuel as diesel volume per distance
  EXPECT_NEAR(j["fuel_L_per_100km"].get<double>(), j["fuel_corrected_g"].get<double>() / 1e3 / 0.835 / km * 100.0,
              1e-9);
  EXPECT_DOUBLE_EQ(j["p_initial_MPa"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(j["final_window_MPa"]["lo"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(j["final_window_MPa"]["hi"].get<double>(), 30.2);
  double modes = 0, gears = 0;
  for (auto& [k, v] : j["mode_share"].items()) modes += v.get<double>();
  for (auto& [k, v] : j["gear_share"].items()) gears += v.get<double>();
  EXPECT_NEAR(modes, 1.0, 1e-9);
  EXPECT_NEAR(gears, 1.0, 1e-9);
  EXPECT_NEAR(j["mode_share"]["standstill"].get<double>(), 60.0 / 195.0, 1e-9);  // ECE-15 idle time (cycle info: 60 s)
  EXPECT_EQ(j["grid"]["pressure"].get<double>(), 47.0);
  EXPECT_EQ(j["grid"]["displacement"].get<double>(), 11.0);
  EXPECT_EQ(j["evaluations"].get<long long>() >= 195LL * 47 * 66, true);
}

// 41 nodes on [17, 40] MPa are 0.575 MPa apart, none in [30, 30.2]: the window widens up to the first
// node above 30 MPa, 17 + 23 · 0.575 = 30.225 MPa (dp::VehicleProblem::final_window), and the
// summary says so.
TEST(CmdDp, FinalWindowWidensToOneGridSpacingOnACoarseGrid) {
  const auto r = run_hhv("dp --vehicle phhv --cycle ece15 --grid-pressure 41 --grid-displacement 11 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["final_window_MPa"]["lo"].get<double>(), 30.0);
  EXPECT_NEAR(j["final_window_MPa"]["hi"].get<double>(), 17.0 + 23 * 23.0 / 40.0, 1e-12);
  EXPECT_GE(j["p_final_MPa"].get<double>(), 30.0 - 1e-9);
  EXPECT_LE(j["p_final_MPa"].get<double>(), j["final_window_MPa"]["hi"].get<double>() + 1e-9);
}

// At the HPA's top the window keeps its width below it: [39.8, 40] MPa. A window of no width at
// 40 MPa was met only by never using the HPA.
TEST(CmdDp, FinalWindowAtTheTopOfTheRangeKeepsItsWidthBelowIt) {
  const std::string grid = " --cycle ece15 --grid-pressure 47 --grid-displacement 11 --threads 1 --json";
  const auto top = run_hhv("dp --vehicle phhv --p0-MPa 40" + grid);
  ASSERT_EQ(top.exit_code, 0) << top.err;
  const auto j = nlohmann::json::parse(top.out);
  EXPECT_DOUBLE_EQ(j["final_window_MPa"]["lo"].get<double>(), 39.8);
  EXPECT_DOUBLE_EQ(j["final_window_MPa"]["hi"].get<double>(), 40.0);
  EXPECT_GE(j["p_final_MPa"].get<double>(), 39.8 - 1e-9);
  EXPECT_GT(j["hpm_shaft_energy_out_kWh"].get<double>(), 0.05);  // the hybrid is used
  const auto original = run_hhv("dp --vehicle original" + grid);
  ASSERT_EQ(original.exit_code, 0) << original.err;
  EXPECT_LT(j["fuel_corrected_g"].get<double>(), nlohmann::json::parse(original.out)["fuel_g"].get<double>());
}

TEST(CmdDp, CompareTablePrintsTheReduction) {
  const auto r =
      run_hhv("dp --vehicle phhv --compare-with original --cycle ece15 --grid-pressure 47 --grid-displacement 11");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("reduction_%"));
  EXPECT_THAT(r.out, HasSubstr("original"));
}

TEST(CmdDp, BadInputExitsTwoWithOneLine) {
  expect_failure("dp --vehicle phhv --cycle ece15 --grid-pressure 1", 2,
                 "--grid-pressure: = 1 must be a whole number in [2, 100000]");
  expect_failure("dp --vehicle phhv --cycle ece15 --grid-displacement 1", 2,
                 "--grid-displacement: = 1 must be a whole number in [3, 100000]");
  expect_failure("dp --vehicle phhv --cycle ece15 --p-min-MPa 40 --p-max-MPa 17", 2,
                 "--p-min-MPa = 40 MPa must be < --p-max-MPa = 17 MPa");
  expect_failure("dp --vehicle phhv --cycle ece15 --p0-MPa 45", 2, "--p0-MPa");
  expect_failure("dp --vehicle nosuchtruck --cycle ece15", 2, "nosuchtruck");
  expect_failure("dp --vehicle phhv --cycle nosuchcycle", 2, "nosuchcycle");
  expect_failure("dp --vehicle phhv --cycle ece15 --grid-displacement 10", 2, "must be odd");
  expect_failure("dp --vehicle original --cycle ece15 --shift-penalty-g -1", 2, "--shift-penalty-g");
}

TEST(CmdDp, ShiftPenaltyCountsFewerShiftsForALittleFuel) {
  const auto a = run_hhv("dp --vehicle original --cycle ece15 --json");
  const auto b = run_hhv("dp --vehicle original --cycle ece15 --shift-penalty-g 1 --json");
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

TEST(CmdDp, CompareWithSolvesEachVehicleAsItsOwnRunDoes) {
  const std::string args = " --cycle ece15 --mass 7000 --grid-pressure 47 --grid-displacement 11 --json";
  const auto both = test::run_hhv("dp --vehicle phhv --compare-with original" + args);
  const auto h = test::run_hhv("dp --vehicle phhv" + args), o = test::run_hhv("dp --vehicle original" + args);
  ASSERT_EQ(both.exit_code, 0) << both.err;
  ASSERT_EQ(h.exit_code, 0) << h.err;
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto j = nlohmann::json::parse(both.out);
  const double phhv = nlohmann::json::parse(h.out)["fuel_g"], original = nlohmann::json::parse(o.out)["fuel_g"];
  EXPECT_EQ(j["vehicle"]["fuel_g"].get<double>(), phhv);
  EXPECT_EQ(j["compare_with"]["fuel_g"].get<double>(), original);
  EXPECT_EQ(j["compare_with"]["vehicle"], "original");
  EXPECT_NEAR(j["reduction"].get<double>(), 1.0 - phhv / original, 1e-15);
  // Leaving the HPM declutched at every step is the original truck's run at an unchanged pressure
  // (a grid node: no interpolation), which bounds the PHHV's optimum from above.
  EXPECT_LT(phhv, original);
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
