// `hhv reproduce` (experiments/cli/cmd_reproduce.cpp) on two cheap experiments: the page and
// results.json are written with each figure's agreement; bad input exits 2 before anything runs.
// The whole quick run in a browser: tests/experiments/reproduce_page_test.py.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/test_support.hpp"

namespace hhv::cli {
namespace {

using ::testing::HasSubstr;

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CmdReproduce, WritesThePageAndEachFiguresAgreement) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  test::TempDir dir;
  const auto out = dir.path() / "report";
  const auto r = test::run_hhv("reproduce --only dpm_hev_crosscheck,driveline_modes_table4_6 --json --quiet -o " +
                               test::quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["experiments"].get<int>(), 2);
  EXPECT_EQ(j["experiments_failed"].get<int>(), 0);
  // DPM's optimum within 0.1 % (hhv +0.06 %), the HPM-driving modes 12.88 / 15.05 Hz within 5 % of 12.8 / 15
  EXPECT_EQ(j["agreement_counts"]["agrees"].get<int>(), 3);
  EXPECT_EQ(j["agreement_counts"]["differs"].get<int>(), 0);

  const auto results = nlohmann::json::parse(read(out / "results.json"));
  ASSERT_EQ(results["experiments"].size(), 2u);
  const auto& modal = results["experiments"][0];
  EXPECT_EQ(modal["name"], "driveline_modes_table4_6");
  EXPECT_EQ(modal["exit_code"], 0);
  EXPECT_NEAR(modal["figures"][0]["hhv"].get<double>(), 12.88, 0.01);
  EXPECT_EQ(modal["figures"][0]["agreement"], "agrees");
  EXPECT_TRUE(std::filesystem::exists(out / modal["result_file"].get<std::string>()));

  const std::string page = read(out / "index.html");
  EXPECT_THAT(page, HasSubstr("Chapter 4: Powertrain vibration analysis"));
  EXPECT_THAT(page, HasSubstr("Cross-checks with other tools"));
  EXPECT_THAT(page, HasSubstr("<svg"));
  EXPECT_THAT(page, HasSubstr("hhv modal --model phhv6 --mode hpm --gear 1 --json -o driveline_modes_table4_6.h5"));
  EXPECT_FALSE(std::filesystem::exists(out / "index.html.tmp-1"));
}

TEST(CmdReproduce, UnknownExperimentOrAFileAsTheDirectoryExitsTwoBeforeAnythingRuns) {
  test::TempDir dir;
  const auto bad = test::run_hhv("reproduce --only no_such_study -o " + test::quoted(dir.path() / "r"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--only no_such_study: not a registered experiment"));
  EXPECT_EQ(test::line_count(bad.err), 1);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "r"));

  const auto file = dir.write("plain", "x");
  const auto onto_file = test::run_hhv("reproduce --only dpm_hev_crosscheck -o " + test::quoted(file));
  EXPECT_EQ(onto_file.exit_code, 2);
  EXPECT_THAT(onto_file.err, HasSubstr("is a directory; this is a file"));
}

}  // namespace
}  // namespace hhv::cli
