// The study registry (experiments/experiment.hpp): names are unique, every experiment's command
// names an hhv command and files that exist, every figure says what it is, its unit and its
// tolerance or why it is not reproducible, and the cheap ones run and report every expected key
// (hhv reproduce compares hhv's value with the source's; this checks that it can find it).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "experiments/experiment.hpp"
#include "experiments/reproduce.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::experiments {
namespace {

TEST(Registry, NamesAreUniqueAndEveryCommandNamesExistingInputs) {
  std::set<std::string> names;
  const std::set<std::string> commands{"compare",    "sweep",       "optimize",  "modal",
                                       "dp-example", "excitation",  "mode-switch", "gearshift",
                                       "shift-capability", "ihv-study", "quarter-car"};
  for (const Experiment& e : all_experiments()) {
    EXPECT_TRUE(e.chapter == 0 || (e.chapter >= 2 && e.chapter <= 7)) << e.name;
    EXPECT_FALSE(e.thesis_figure.empty()) << e.name;
    EXPECT_GT(e.seconds, 0) << e.name;
    EXPECT_GT(e.quick_seconds, 0) << e.name;
    if (!e.quick_command.empty()) {
      EXPECT_EQ(e.quick_command[0], e.command[0]) << e.name;
    }
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_EQ(find_experiment(e.name), &e);
    ASSERT_FALSE(e.command.empty()) << e.name;
    EXPECT_TRUE(commands.count(e.command[0])) << e.name << ": " << e.command[0];
    std::vector<std::string> args = e.command;
    args.insert(args.end(), e.quick_command.begin(), e.quick_command.end());
    for (const auto& arg : args) {
      if (!arg.ends_with(".toml")) continue;
      EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(HHV_SOURCE_DIR) / arg)) << e.name << ": " << arg;
    }
    for (const auto& f : e.expected) {
      EXPECT_FALSE(f.source.empty()) << e.name << " " << f.key;
      EXPECT_FALSE(f.label.empty()) << e.name << " " << f.key;
      EXPECT_FALSE(f.unit.empty()) << e.name << " " << f.key;
      EXPECT_FALSE(f.key.empty()) << e.name << " " << f.label;
      // a compared figure states one tolerance: relative or absolute (0 = exactly), never both
      EXPECT_GE(f.tolerance, 0) << e.name << " " << f.key;
      EXPECT_FALSE(f.tolerance > 0 && f.tolerance_percent > 0) << e.name << " " << f.key;
      if (f.not_reproducible.empty()) {
        EXPECT_FALSE(std::isnan(f.value)) << e.name << " " << f.key;
      }
    }
  }
  EXPECT_EQ(find_experiment("no_such_study"), nullptr);
}

TEST(Registry, CheapExperimentsRunAndReportEveryExpectedKey) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  for (const char* name : {"driveline_modes_table4_3", "driveline_modes_table4_6", "mode_switch_fig5_7",
                           "shift_capability_fig6_13", "dpm_hev_crosscheck"}) {
    const Experiment* e = find_experiment(name);
    ASSERT_NE(e, nullptr) << name;
    std::string args;
    for (const auto& a : e->command) args += a + " ";
    if (e->command[0] == "dp-example")
      args += "--data-dir '" + (test::shared_data_dir() / "dpm_hev_example").string() + "' ";
    const auto r = test::run_hhv(args + "--json");
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    for (const auto& f : e->expected) {
      const nlohmann::json* v = find_summary_value(j, f.key);
      ASSERT_NE(v, nullptr) << name << ": no " << f.key;
      EXPECT_TRUE(v->is_number()) << name << ": " << f.key;
    }
  }
}

}  // namespace
}  // namespace hhv::experiments
