// --quiet on every command (issue 18, conventions): no progress on stderr.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

// The subcommands a --help lists (the names under "Subcommands:").
std::vector<std::string> subcommands(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool listing = false;
  while (std::getline(in, line)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      listing = true;
      continue;
    }
    if (!listing || line.size() < 3 || line[0] != ' ') continue;
    names.push_back(line.substr(2, line.find(' ', 2) - 2));
  }
  return names;
}

TEST(Quiet, EveryCommandTakesQuiet) {
  int leaves = 0;
  for (const std::string& name : subcommands(test::run_hhv("--help").out)) {
    const std::string help = test::run_hhv(name + " --help").out;
    std::vector<std::string> commands;
    for (const std::string& sub : subcommands(help)) commands.push_back(name + " " + sub);
    if (commands.empty()) commands.push_back(name);
    for (const std::string& c : commands) {
      ++leaves;
      EXPECT_NE(test::run_hhv(c + " --help").out.find("--quiet"), std::string::npos) << "hhv " << c;
    }
  }
  EXPECT_GE(leaves, 25);  // cycle info, vehicle show, excitation engine|hpm, dp-example dpm-hev, reproduce and the rest
}

TEST(Quiet, QuietSilencesTheProgressLinesOfAMassSweep) {
  const std::string args =
      "compare --cycle ece15 --mass-sweep 7000:7000:1 --grid-pressure 21 --grid-displacement 11 --threads 1";
  const auto loud = test::run_hhv(args);
  ASSERT_EQ(loud.exit_code, 0) << loud.err;
  EXPECT_NE(loud.err.find("hhv compare: ece15 at 7000 kg done (1/1)"), std::string::npos) << loud.err;
  const auto quiet = test::run_hhv(args + " --quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, loud.out);
}

}  // namespace
}  // namespace hhv
