#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using test::line_count;
using test::quoted;
using test::run_hhv;
using ::testing::HasSubstr;

// Bad input: exit code 2, nothing on stdout, one line on stderr naming what `expect` names.
void expect_rejected(const std::string& args, const std::string& expect) {
  const auto r = run_hhv(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(expect));
  EXPECT_EQ(r.out, "");
}

TEST(CycleInfo, NedcJsonHas1180SecondsAnd10_931Km) {
  const auto r = run_hhv("cycle info nedc --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["name"], "nedc");
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 1180.0);
  EXPECT_NEAR(j["distance_km"].get<double>(), 10.931, 10.931 * 0.003);
  EXPECT_DOUBLE_EQ(j["max_speed_kmh"].get<double>(), 120.0);
  EXPECT_NEAR(j["mean_speed_kmh"].get<double>(), 33.35, 0.01);
  EXPECT_NEAR(j["mean_moving_speed_kmh"].get<double>(), 43.72, 0.01);
  EXPECT_NEAR(j["idle_share"].get<double>(), 280.0 / 1180.0, 1e-9);
  EXPECT_EQ(j["stops"].get<int>(), 13);
  EXPECT_NEAR(j["max_accel_mps2"].get<double>(), 15.0 / 3.6 / 4.0, 1e-9);
  EXPECT_NEAR(j["max_decel_mps2"].get<double>(), -50.0 / 3.6 / 10.0, 1e-9);
  EXPECT_EQ(j["samples"].get<int>(), 1181);
}

TEST(CycleInfo, AStandardOutputThatCannotBeWrittenIsExitFourWithOneLine) {
  test::TempDir dir;
  const auto err = dir.path() / "stderr";
  for (const char* redirect : {">/dev/full", ">&-"}) {
    const std::string command =
        std::string("'") + HHV_BINARY + "' cycle info nedc --json </dev/null " + redirect + " 2>" + test::quoted(err);
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << redirect;
    EXPECT_EQ(WEXITSTATUS(status), 4) << redirect;
    std::ifstream in(err);
    const std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(test::line_count(message), 1) << message;
    EXPECT_NE(message.find("cannot write to standard output"), std::string::npos) << message;
  }
}

TEST(CycleInfo, HumanLineNamesTheCycleAndItsDistance) {
  const auto r = run_hhv("cycle info ece15");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(line_count(r.out), 1);
  EXPECT_THAT(r.out, HasSubstr("cycle ece15: name ece15, duration_s 195, distance_km 0.994028"));
}

TEST(CycleInfo, UddsFromReferenceDataIs11_99Km) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/udds.csv");
  const auto r = run_hhv("cycle info udds --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["distance_km"].get<double>(), 11.99, 11.99 * 0.005);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 1369.0);
  EXPECT_EQ(j["samples"].get<int>(), 1370);
}

TEST(CycleInfo, ReadsAFileOrANameFromDataDirAndResamples) {
  test::TempDir dir;
  const auto file = dir.write("ramp.csv", "time_s,speed_mps\n0,0\n10,10\n20,0\n");
  for (const std::string& args :
       {"cycle info " + quoted(file) + " --json", "cycle info ramp --data-dir " + quoted(dir.path()) + " --json"}) {
    const auto r = run_hhv(args);
    ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["name"], "ramp");
    EXPECT_DOUBLE_EQ(j["distance_km"].get<double>(), 0.1);
    EXPECT_EQ(j["samples"].get<int>(), 3);
  }
  const auto r = run_hhv("cycle info ramp --data-dir " + quoted(dir.path()) + " --step 0.5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["samples"].get<int>(), 41);
  EXPECT_DOUBLE_EQ(j["distance_km"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["max_speed_kmh"].get<double>(), 36.0);
}

TEST(CycleInfo, RejectsABadResamplingStep) {
  expect_rejected("cycle info nedc --step 0", "resampling step 0 s must be > 0");
  expect_rejected("cycle info nedc --step 5000", "resampling step 5000 s");
}

TEST(CycleInfo, UnknownNameListsTheSearchedPlacesAndAvailableNames) {
  test::TempDir dir;
  dir.write("mine.csv", "time_s,speed_kmh\n0,0\n1,1\n");
  expect_rejected("cycle info no_such_cycle --data-dir " + quoted(dir.path()),
                  "unknown cycle 'no_such_cycle': no no_such_cycle.csv in " + dir.path().string());
  const auto r = run_hhv("cycle info no_such_cycle --data-dir " + quoted(dir.path()));
  EXPECT_THAT(r.err, HasSubstr("available: "));
  EXPECT_THAT(r.err, HasSubstr("mine"));
  EXPECT_THAT(r.err, HasSubstr("nedc"));
}

// Each malformed cycle CSV → exit 2, one line naming file (and line) and the rule.
class BadCycleFile : public ::testing::Test {
 protected:
  void expect_bad(const std::string& content, const std::string& where_and_rule) {
    const auto file = dir_.write("bad.csv", content);
    expect_rejected("cycle info " + quoted(file), file.string() + where_and_rule);
  }
  test::TempDir dir_;
};

TEST_F(BadCycleFile, NonNumericFieldNamesTheLineAndColumn) {
  expect_bad("time_s,speed_kmh\n0,0\n1,abc\n", ":3: column 'speed_kmh': 'abc' is not a finite number");
}

TEST_F(BadCycleFile, NanAndInfAreRejectedNamingTheLine) {
  expect_bad("time_s,speed_kmh\n0,0\n1,NaN\n", ":3: column 'speed_kmh': 'NaN' is not a finite number");
  expect_bad("time_s,speed_kmh\n0,0\ninf,1\n", ":3: column 'time_s': 'inf' is not a finite number");
}

TEST_F(BadCycleFile, NegativeSpeedIsRejectedNamingTheLine) {
  expect_bad("time_s,speed_kmh\n0,0\n1,5\n2,-1\n", ":4: speed_kmh = -1 is negative");
}

TEST_F(BadCycleFile, AbsurdSpeedIsRejectedNamingTheLine) {
  expect_bad("time_s,speed_kmh\n0,0\n1,5000\n", ":3: speed_kmh = 5000 is above the plausible limit of 200 km/h");
}

TEST_F(BadCycleFile, NonMonotonicTimeIsRejectedNamingTheLine) {
  expect_bad("time_s,speed_kmh\n0,0\n2,1\n1,2\n", ":4: time_s = 1 is before the previous sample's 2");
}

TEST_F(BadCycleFile, DuplicatedTimeIsRejectedNamingTheLine) {
  expect_bad("time_s,speed_kmh\n0,0\n1,1\n1,2\n", ":4: time_s = 1 duplicates the previous sample");
}

TEST_F(BadCycleFile, EmptyFileIsRejected) { expect_bad("", ": empty file"); }

TEST_F(BadCycleFile, MissingHeaderIsRejectedNamingLineOne) { expect_bad("0,0\n1,1\n", ":1: missing header line"); }

TEST_F(BadCycleFile, WrongColumnsAreRejectedNamingTheHeader) {
  expect_bad("time,speed\n0,0\n1,1\n", ":1: a cycle needs columns time_s and speed_kmh or speed_mps");
}

TEST_F(BadCycleFile, SingleSampleIsRejected) {
  expect_bad("time_s,speed_kmh\n0,0\n", ":2: 1 sample(s); a driving cycle needs at least 2");
}

TEST_F(BadCycleFile, RaggedRowIsRejectedNamingTheLine) {
  expect_bad("time_s,speed_kmh\n0,0\n1,1,1\n", ":3: 3 fields, header has 2");
}

TEST_F(BadCycleFile, HundredMegabyteFileIsRefusedBeforeReading) {
  const auto file = dir_.write("huge.csv", "time_s,speed_kmh\n0,0\n");
  std::filesystem::resize_file(file, 100u << 20);  // sparse: costs no disk
  expect_rejected("cycle info " + quoted(file), file.string() + ": file is 104857600 bytes, more than the limit");
}

TEST_F(BadCycleFile, MissingFileIsRejected) {
  expect_rejected("cycle info " + quoted(dir_.path() / "absent.csv"), "absent.csv: no such file");
}

}  // namespace
}  // namespace hhv
