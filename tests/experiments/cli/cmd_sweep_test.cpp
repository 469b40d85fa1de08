// `hhv sweep`: the smoke study's table, a sweep killed (SIGKILL, no clean-up) after 2 of 6 points
// and run again that resumes, computes exactly the 4 missing points and gives the same /points
// table as an uninterrupted run; a finished sweep run again computes nothing; bad study files
// exit 2 naming file and key; the 2-rank MPI run equals the threaded run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "design/point_table.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using test::quoted;
using test::run_hhv;
using ::testing::HasSubstr;

std::filesystem::path smoke() { return std::filesystem::path(HHV_SOURCE_DIR) / "data/studies/smoke.toml"; }

int lines_in(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string l;
  int n = 0;
  while (std::getline(in, l)) ++n;
  return n;
}

void expect_same_table(const design::PointTable& a, const design::PointTable& b) {
  ASSERT_EQ(a.columns, b.columns);
  ASSERT_EQ(a.rows(), b.rows());
  for (std::size_t c = 0; c < a.columns.size(); ++c)
    for (std::size_t i = 0; i < a.rows(); ++i) {
      const double x = a.values[c][i], y = b.values[c][i];
      if (std::isnan(x) && std::isnan(y)) continue;
      EXPECT_EQ(x, y) << a.columns[c] << " row " << i;  // bitwise: DP results do not depend on threads/ranks
    }
}

TEST(CmdSweep, SmokeTableHasEveryPointAxisAndMetric) {
  test::TempDir dir;
  const auto out = dir.path() / "s.h5";
  const auto r = run_hhv("sweep " + quoted(smoke()) + " -o " + quoted(out) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("6/6 points done"));
  EXPECT_THAT(r.err, HasSubstr("ETA"));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"], 6);
  EXPECT_EQ(j["points_computed"], 6);
  EXPECT_FALSE(std::filesystem::exists(out.string() + ".checkpoint"));
  const auto t = design::read_point_table(out);
  ASSERT_EQ(t.rows(), 6u);
  const auto& p = t.values[t.column("hpa.pressure_min_MPa")];
  const auto& v = t.values[t.column("hpa.gas_volume_L")];
  EXPECT_EQ(p, (std::vector<double>{12, 12, 17, 17, 22, 22}));  // last axis fastest
  EXPECT_EQ(v, (std::vector<double>{50, 90, 50, 90, 50, 90}));
  const auto& fuel = t.values[t.column("fuel_g")];
  const auto& feas = t.values[t.column("feasible")];
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(feas[i], 1.0) << i;
    EXPECT_GT(fuel[i], 1000.0);  // NEDC at 7000 kg: ≈ 1.6 kg
    EXPECT_LT(fuel[i], 2500.0);
    EXPECT_GE(t.values[t.column("nedc_7000kg.p_final_MPa")][i], 30.0 - 1e-9);
  }
  // Bigger gas volume at the same P0 saves fuel (Fig. 2.8), and stores more.
  for (std::size_t i = 0; i < 6; i += 2) {
    EXPECT_LT(fuel[i + 1], fuel[i]) << "P0 = " << p[i];
    EXPECT_GT(t.values[t.column("usable_oil_L")][i + 1], t.values[t.column("usable_oil_L")][i]);
  }
  // Braking at z = 0.1 needs z·M·g·R_w = 0.1·7000·9.81·0.439 N·m; the HPM's torque grows with P0.
  const auto& req = t.values[t.column("brake_torque_required_Nm")];
  const auto& avail = t.values[t.column("brake_torque_available_Nm")];
  EXPECT_NEAR(req[0], 0.1 * 7000 * 9.81 * 0.439, 1e-9);
  EXPECT_LT(avail[0], avail[2]);
  EXPECT_LT(avail[2], avail[4]);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(t.values[t.column("meets_braking")][i], avail[i] >= req[i] ? 1.0 : 0.0);
  // Mass proxy: 2·ρ·P_max·V/σ = 2·7850·40e6·V/300e6.
  EXPECT_NEAR(t.values[t.column("accumulator_mass_kg")][1], 2 * 7850 * 40e6 * 0.09 / 300e6, 1e-9);
}

TEST(CmdSweep, KilledSweepResumesWithoutRedoingAndEqualsUninterruptedRun) {
  test::TempDir dir;
  const auto full = dir.path() / "full.h5", part = dir.path() / "part.h5";
  const auto cp = part.string() + ".checkpoint";
  ASSERT_EQ(run_hhv("sweep " + quoted(smoke()) + " -o " + quoted(full) + " --quiet").exit_code, 0);

  // Killed by SIGKILL right after the 2nd point reached the checkpoint: no result file, 2 points kept.
  const auto k = run_hhv("sweep " + quoted(smoke()) + " -o " + quoted(part) + " --threads 1 --abort-after 2");
  EXPECT_EQ(k.exit_code, 128 + 9) << k.err;
  EXPECT_FALSE(std::filesystem::exists(part));
  ASSERT_TRUE(std::filesystem::exists(cp));
  EXPECT_EQ(lines_in(cp), 1 + 2);  // header + 2 points
  // A write torn by a kill: garbage without a newline at the end is ignored and cut off.
  { std::ofstream(cp, std::ios::app) << "P 5 0x1p+0 0x1"; }

  const auto r = run_hhv("sweep " + quoted(smoke()) + " -o " + quoted(part) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("2 finished before, 4 to do"));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points_resumed"], 2);
  EXPECT_EQ(j["points_computed"], 4);
  EXPECT_FALSE(std::filesystem::exists(cp));
  expect_same_table(design::read_point_table(full), design::read_point_table(part));

  // The finished file counts as finished points: nothing is computed again, the table stays.
  const auto again = run_hhv("sweep " + quoted(smoke()) + " -o " + quoted(part) + " --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["points_computed"], 0);
  expect_same_table(design::read_point_table(full), design::read_point_table(part));
}

TEST(CmdSweep, CheckpointOfAnotherStudyIsRefused) {
  test::TempDir dir;
  const auto out = dir.path() / "s.h5";
  ASSERT_EQ(run_hhv("sweep " + quoted(smoke()) + " -o " + quoted(out) + " --abort-after 1 --quiet").exit_code, 137);
  std::ifstream in(smoke());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("values = [50, 90]"), 17, "values = [50, 80]");
  const auto other = dir.write("other.toml", text);
  const auto r = run_hhv("sweep " + quoted(other) + " -o " + quoted(out));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("checkpoint of a different study"));
  EXPECT_EQ(test::line_count(r.err), 1) << r.err;
}

// Issue 19, item 6: a sweep on a cycle file, killed, the file's speeds scaled, run again: the
// checkpoint's points are of another study (they were 1505-1533 g against 1095-1110 g after the
// edit), so the resumed run is refused instead of mixing them with new ones.
TEST(CmdSweep, ACycleFileEditedBetweenTheRunsIsAnotherStudy) {
  test::TempDir dir;
  const double speeds_kmh[] = {0, 20, 35, 35, 20, 0};
  const auto cycle_with = [&](double scale) {
    std::string csv = "time_s,speed_kmh\n";
    for (int i = 0; i < 6; ++i) csv += std::to_string(10 * i) + "," + std::to_string(speeds_kmh[i] * scale) + "\n";
    return dir.write("c.csv", csv);
  };
  const auto cycle = cycle_with(1.0);
  const auto study = dir.write("s.toml", "[study]\nvehicle = 'phhv'\n[[case]]\ncycle = '" + cycle.string() +
                                             "'\nmass_kg = 7000\n[dp]\ngrid_pressure = 21\ngrid_displacement = 5\n"
                                             "[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50, 70, 90]\n");
  const auto out = dir.path() / "s.h5";
  ASSERT_EQ(run_hhv("sweep " + quoted(study) + " -o " + quoted(out) + " --abort-after 1 --quiet").exit_code, 137);
  (void)cycle_with(0.7);
  const auto r = run_hhv("sweep " + quoted(study) + " -o " + quoted(out) + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("checkpoint of a different study"));
  EXPECT_EQ(test::line_count(r.err), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// objective = "rule": each point's fuel is the rule-based EMS's on the point's vehicle, exactly
// what `hhv simulate` reports for that vehicle with the same grid and schedule (one plant, one
// code path), and the table holds no DP column.
TEST(CmdSweep, RuleObjectiveGivesWhatHhvSimulateGivesForEachPoint) {
  test::TempDir dir;
  std::ifstream in(smoke());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("objective = \"dp\""), 16, "objective = \"rule\"\n[rule]\nschedule = \"economic\"");
  text.replace(text.find("values = [12, 17, 22]"), 21, "values = [12, 22]");
  text.replace(text.find("values = [50, 90]"), 17, "values = [70]");
  const auto study = dir.write("rule.toml", text);
  const auto out = dir.path() / "r.h5";
  const auto r = run_hhv("sweep " + quoted(study) + " -o " + quoted(out) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = design::read_point_table(out);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(std::count(t.columns.begin(), t.columns.end(), "nedc_7000kg.fuel_g"), 0);
  for (std::size_t i = 0; i < 2; ++i) {
    const double p0 = t.values[t.column("hpa.pressure_min_MPa")][i];
    const auto s = run_hhv(
        "simulate --cycle nedc --mass 7000 --cap-demand --schedule economic --grid-pressure 41 "
        "--grid-displacement 11 --set hpa.gas_volume_L=70 --set hpa.pressure_min_MPa=" +
        std::to_string(static_cast<int>(p0)) + " --json");
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const auto j = nlohmann::json::parse(s.out);
    EXPECT_EQ(t.values[t.column("feasible")][i], 1.0);
    EXPECT_NEAR(t.values[t.column("nedc_7000kg.rule_fuel_corrected_g")][i], j["fuel_corrected_g"].get<double>(), 1e-9);
    EXPECT_NEAR(t.values[t.column("nedc_7000kg.rule_fuel_g")][i], j["fuel_g"].get<double>(), 1e-9);
    EXPECT_NEAR(t.values[t.column("nedc_7000kg.rule_p_final_MPa")][i], j["p_final_MPa"].get<double>(), 1e-12);
    EXPECT_EQ(t.values[t.column("objective_L_per_100km")][i],
              t.values[t.column("nedc_7000kg.rule_fuel_L_per_100km")][i]);
  }
}

TEST(CmdSweep, BadStudyFilesExit2NamingFileAndKey) {
  test::TempDir dir;
  const std::string head = "[study]\nvehicle = 'phhv'\n[[case]]\ncycle = 'ece15'\nmass_kg = 7000\n";
  const struct {
    std::string body, expect;
  } cases[] = {
      {head + "[[axis]]\nkey = 'hpa.pressure_min_MPa'\nvalues = [10, -3]\n", "bad.toml:7: hpa.pressure_min_MPa = -3"},
      {head + "[[axis]]\nkey = 'hpa.no_such_key'\nvalues = [1]\n", "unknown key 'hpa.no_such_key'"},
      {head + "[[axis]]\nkey = 'hpa.gas_volume_L'\nfrom = 30\n", "needs values = [...] or from, to and points"},
      {head + "[dp]\ngrid_presure = 41\n[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50]\n",
       "bad.toml:7: unknown key 'dp.grid_presure'"},
      {head + "[rule]\nschedule = 'weekly'\n",
       "bad.toml:7: rule.schedule = 'weekly': not dp, economic, dynamic or an existing CSV file"},
      {head + "[dp]\ngrid_displacement = 10\n", "bad.toml:7: dp.grid_displacement = 10 must be odd"},
      {head + "[rule]\npressure_reserve_MPa = -1\n", "rule.pressure_reserve_MPa"},
      {"[study]\nobjective = 'fuel'\n", "bad.toml:2: study.objective = 'fuel' must be one of dp, rule, both"},
      {head + "[[case]]\ncycle = 'no_such_cycle'\n[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50]\n",
       "case.cycle = 'no_such_cycle'"},
      {head, "a sweep needs at least one [[axis]]"},
  };
  for (const auto& c : cases) {
    const auto f = dir.write("bad.toml", c.body);
    const auto out = dir.path() / "o.h5";
    const auto r = run_hhv("sweep " + quoted(f) + " -o " + quoted(out));
    EXPECT_EQ(r.exit_code, 2) << c.body << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.expect)) << c.body;
    EXPECT_THAT(r.err, HasSubstr("bad.toml")) << c.body;
    EXPECT_EQ(test::line_count(r.err), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

// `mpirun -np 2 hhv sweep …` (root or not: OpenMPI refuses root without the two variables).
test::CommandResult run_mpi(const std::string& args) {
  test::TempDir dir;
  const auto out = dir.path() / "stdout", err = dir.path() / "stderr";
  const std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
      "timeout 300 mpirun -np 2 --oversubscribe '" +
      std::string(HHV_BINARY) + "' " + args + " </dev/null >" + quoted(out) + " 2>" + quoted(err);
  const int status = std::system(cmd.c_str());
  test::CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream o(out), e(err);
  r.out.assign(std::istreambuf_iterator<char>(o), {});
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

TEST(CmdSweep, TwoMpiRanksGiveTheThreadedTableAndResumeAfterAKill) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "sanitizer build: OpenMPI's MPI_Init allocations are reported as leaks (LeakSanitizer)";
#endif
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not installed (openmpi-bin)";
  test::TempDir dir;
  const auto threaded = dir.path() / "threaded.h5", mpi = dir.path() / "mpi.h5";
  ASSERT_EQ(run_hhv("sweep " + quoted(smoke()) + " -o " + quoted(threaded) + " --quiet").exit_code, 0);
  const auto r = run_mpi("sweep " + quoted(smoke()) + " -o " + quoted(mpi) + " --json");
  if (r.err.find("built without MPI") != std::string::npos) GTEST_SKIP() << "hhv built without MPI";
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("on 2 rank(s)"));
  const auto j = nlohmann::json::parse(r.out);  // rank 0 alone prints the summary
  EXPECT_EQ(j["ranks"], 2);
  EXPECT_EQ(j["points_computed"], 6);
  expect_same_table(design::read_point_table(threaded), design::read_point_table(mpi));

  // Rank 0 killed after 2 points (mpirun then ends rank 1); the same command resumes.
  const auto part = dir.path() / "part.h5";
  const auto k = run_mpi("sweep " + quoted(smoke()) + " -o " + quoted(part) + " --abort-after 2 --quiet");
  EXPECT_NE(k.exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(part));
  ASSERT_TRUE(std::filesystem::exists(part.string() + ".checkpoint"));
  const int kept = lines_in(part.string() + ".checkpoint") - 1;
  EXPECT_GE(kept, 2);
  const auto again = run_mpi("sweep " + quoted(smoke()) + " -o " + quoted(part) + " --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto ja = nlohmann::json::parse(again.out);
  EXPECT_EQ(ja["points_resumed"], kept);
  EXPECT_EQ(ja["points_computed"], 6 - kept);
  expect_same_table(design::read_point_table(threaded), design::read_point_table(part));
}

}  // namespace
}  // namespace hhv
