// `hhv calibrate-rule` (experiments/cli/cmd_calibrate_rule.cpp) and the strategy it freezes,
// `rule-opt`, in `hhv simulate` and `hhv compare`, on the ECE-15: the file it writes is the one
// `--rule-params` reads; a bad value in it exits 2 naming the key, before any run and with no
// result file; compare reports gap_rule-opt and its energy audit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using test::expect_failure;
using test::quoted;
using test::run_hhv;
using ::testing::HasSubstr;

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CmdCalibrateRule, WritesTheFileRuleOptReads) {
  test::TempDir dir;
  const auto params = dir.path() / "rule.toml";
  const auto r = run_hhv("calibrate-rule --cycles ece15 --mass 7000 --cap-demand --global-evaluations 12 "
                         "--local-evaluations 6 --json -o " + quoted(params));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["evaluations"], 19);
  EXPECT_LE(j["objective"].get<double>(), j["objective_thesis"].get<double>());
  const std::string text = read(params);
  EXPECT_THAT(text, HasSubstr("# rule-opt: the thresholds"));
  EXPECT_THAT(text, HasSubstr("cycles = ['ece15']"));
  EXPECT_FALSE(std::filesystem::exists(params.string() + ".tmp-" + std::to_string(getpid())));

  const auto s = run_hhv("simulate --strategy rule-opt --rule-params " + quoted(params) +
                         " --cycle ece15 --mass 7000 --cap-demand --schedule economic --json");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(s.out)["strategy"], "rule-opt");
}

TEST(CmdCalibrateRule, ABadValueInTheFrozenFileExits2NamingTheKey) {
  test::TempDir dir;
  std::string text = read(HHV_SOURCE_DIR "/data/ems/rule_opt.toml");
  const auto at = text.find("regen_share = ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "regen_share = 1.5");
  const auto bad = dir.path() / "bad.toml";
  std::ofstream(bad) << text;
  expect_failure("simulate --strategy rule-opt --rule-params " + quoted(bad) + " --cycle ece15", 2,
                 "rule.regen_share = 1.5");
  expect_failure("compare --strategies rule,rule-opt --rule-params " + quoted(bad) + " --cycle ece15", 2,
                 "bad.toml:");
  expect_failure("calibrate-rule --cycles ece15,no_such_cycle", 2, "no_such_cycle");
}

TEST(CmdCompare, RuleOptReportsItsGapAndEnergyAudit) {
  const auto r = run_hhv(
      "compare --cycle ece15 --mass 7000 --cap-demand --braking bd --strategies rule,rule-opt --grid-pressure 61 "
      "--grid-displacement 41 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["gap_rule-opt"].get<double>(), -0.05);
  EXPECT_LT(std::abs(j["energy_audit.phhv_rule-opt"]["residual_relative"].get<double>()), 1e-3);
}

}  // namespace
}  // namespace hhv
