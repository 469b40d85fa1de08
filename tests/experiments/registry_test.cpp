// The study registry (experiments/experiment.hpp): names are unique, every experiment's command
// names an hhv command and files that exist, and the cheap ones run and report every expected key
// (the report compares hhv's value with the source's; this checks that it can find it).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "experiments/experiment.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::experiments {
namespace {

const nlohmann::json* lookup(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* at = &j;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    const std::size_t dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (at->is_array()) {
      const std::size_t i = std::stoul(part);
      if (i >= at->size()) return nullptr;
      at = &(*at)[i];
    } else {
      if (!at->contains(part)) return nullptr;
      at = &(*at)[part];
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return at;
}

TEST(Registry, NamesAreUniqueAndEveryCommandNamesExistingInputs) {
  std::set<std::string> names;
  const std::set<std::string> commands{"compare", "sweep", "optimize", "modal", "dp-example", "dp", "simulate", "ihv-study"};
  for (const Experiment& e : all_experiments()) {
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_EQ(find_experiment(e.name), &e);
    ASSERT_FALSE(e.command.empty()) << e.name;
    EXPECT_TRUE(commands.count(e.command[0])) << e.name << ": " << e.command[0];
    for (const auto& arg : e.command) {
      if (!arg.ends_with(".toml")) continue;
      EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(HHV_SOURCE_DIR) / arg)) << e.name << ": " << arg;
    }
    for (const auto& f : e.expected) EXPECT_FALSE(f.source.empty()) << e.name << " " << f.key;
  }
  EXPECT_EQ(find_experiment("no_such_study"), nullptr);
}

TEST(Registry, CheapExperimentsRunAndReportEveryExpectedKey) {
  HHV_REQUIRE_SHARED_DATA("dpm_hev_example/PROBLEM.md");
  for (const char* name : {"driveline_modes_table4_3", "dpm_hev_crosscheck"}) {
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
      const nlohmann::json* v = lookup(j, f.key);
      ASSERT_NE(v, nullptr) << name << ": no " << f.key;
      EXPECT_TRUE(v->is_number()) << name << ": " << f.key;
    }
  }
}

}  // namespace
}  // namespace hhv::experiments
