// `-o` of every command: an empty path, a device node or an input of the run is refused (exit 2)
// and nothing is overwritten; size flags beyond core/limits.hpp are refused before anything is
// allocated (issue 19).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(OutputOption, AnEmptyOutputPathIsRefusedNotTakenAsNoOutput) {
  const auto r = test::run_hhv("launch --end-time 1 -o ''");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::line_count(r.err), 1);
  EXPECT_NE(r.err.find("--output: must not be empty"), std::string::npos) << r.err;
}

TEST(OutputOption, ADeviceNodeIsRefusedAndStaysADevice) {
  const auto r = test::run_hhv("quarter-car -o /dev/null");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
}

TEST(OutputOption, AnInputOfTheRunIsRefusedAndLeftAsItWasThroughALinkToo) {
  test::TempDir dir;
  const std::string cycle = "time_s,speed_kmh\n0,0\n1,5\n2,10\n3,10\n4,5\n5,0\n";
  const auto c = dir.write("c.csv", cycle);
  const auto r = test::run_hhv("dp --grid-pressure 21 --grid-displacement 11 --threads 1 --cycle " + test::quoted(c) +
                               " -o " + test::quoted(c));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("the output is the run's input --cycle"), std::string::npos) << r.err;
  EXPECT_EQ(read(c), cycle);
  const auto link = dir.path() / "link.h5";
  std::filesystem::create_hard_link(c, link);
  EXPECT_EQ(test::run_hhv("dp --grid-pressure 21 --grid-displacement 11 --threads 1 --cycle " + test::quoted(c) +
                          " -o " + test::quoted(link))
                .exit_code,
            2);
  EXPECT_EQ(read(c), cycle);
  const auto vehicle = dir.write("v.toml", read(std::filesystem::path(HHV_SOURCE_DIR) / "data/vehicles/phhv.toml"));
  EXPECT_EQ(test::run_hhv("launch --end-time 1 --vehicle " + test::quoted(vehicle) + " -o " + test::quoted(vehicle))
                .exit_code,
            2);
  EXPECT_NE(read(vehicle).find("[vehicle]"), std::string::npos);
}

TEST(SizeFlags, GridsPointsAndThreadsBeyondTheLimitsExitTwoBeforeAnyAllocation) {
  test::expect_failure("dp --cycle ece15 --grid-pressure -5", 2,
                       "--grid-pressure: = -5 must be a whole number in [2, 100000]");
  test::expect_failure("dp --cycle ece15 --grid-pressure 1000000000000", 2, "must be a whole number in [2, 100000]");
  test::expect_failure("dp --cycle ece15 --threads 2147483647", 2,
                       "--threads: = 2147483647 must be a whole number in [0, 4096]");
  test::expect_failure("dp --cycle ece15 --threads -1", 2, "--threads: = -1");
  test::expect_failure("frf --model phhv6 --points 2000000000", 2, "--points: = 2000000000");
}

}  // namespace
}  // namespace hhv
