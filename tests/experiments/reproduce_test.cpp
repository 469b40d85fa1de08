// hhv reproduce's library part (experiments/reproduce.hpp): finding a figure's key in a summary,
// comparing it within its tolerance, and the child's arguments.
#include "experiments/reproduce.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::experiments {
namespace {

TEST(Reproduce, FindsNestedKeysArrayIndicesAndKeysThatContainDots) {
  const auto j = nlohmann::json::parse(R"({
      "fuel_g": 12.5,
      "grid": {"pressure": 231},
      "damped_natural_frequencies_Hz": [0, 4.7, 14.2],
      "best_design": {"hpa.pressure_min_MPa": 18, "hpa.gas_volume_L": 90},
      "cycles": [{"compensable_share": {"40_MPa": 0.97}}]})");
  EXPECT_EQ(find_summary_value(j, "fuel_g")->get<double>(), 12.5);
  EXPECT_EQ(find_summary_value(j, "grid.pressure")->get<double>(), 231);
  EXPECT_EQ(find_summary_value(j, "damped_natural_frequencies_Hz.2")->get<double>(), 14.2);
  EXPECT_EQ(find_summary_value(j, "best_design.hpa.pressure_min_MPa")->get<double>(), 18);
  EXPECT_EQ(find_summary_value(j, "cycles.0.compensable_share.40_MPa")->get<double>(), 0.97);
  EXPECT_EQ(find_summary_value(j, "damped_natural_frequencies_Hz.3"), nullptr);
  EXPECT_EQ(find_summary_value(j, "damped_natural_frequencies_Hz.x"), nullptr);
  EXPECT_EQ(find_summary_value(j, "best_design.hpa"), nullptr);
  EXPECT_EQ(find_summary_value(j, ""), nullptr);
}

TEST(Reproduce, AgreesExactlyWithinTheToleranceAndDiffersBeyondIt) {
  const auto j = nlohmann::json::parse(R"({"f": 14.9, "share": 0.285, "all": 0.99, "flag": true})");
  // 5 % of 14.2 is 0.71: 14.9 is 0.7 away
  EXPECT_EQ(compare_figure(within_percent("f", 14.2, "Hz", 5, "l", "s"), &j).agreement, Agreement::kAgrees);
  EXPECT_EQ(compare_figure(within_percent("f", 14.1, "Hz", 5, "l", "s"), &j).agreement, Agreement::kDiffers);
  // 1 percentage point: 0.285 against 0.275 is at the limit, against 0.274 beyond it
  EXPECT_EQ(compare_figure(within("share", 0.2751, "1", 0.01, "l", "s"), &j).agreement, Agreement::kAgrees);
  EXPECT_EQ(compare_figure(within("share", 0.274, "1", 0.01, "l", "s"), &j).agreement, Agreement::kDiffers);
  // "all of them": exactly
  EXPECT_EQ(compare_figure(within("all", 1, "1", 0, "l", "s"), &j).agreement, Agreement::kDiffers);
  EXPECT_EQ(compare_figure(within("flag", 1, "1", 0, "l", "s"), &j).agreement, Agreement::kAgrees);
  const FigureComparison c = compare_figure(within("f", 14.2, "Hz", 1, "l", "s"), &j);
  ASSERT_TRUE(c.hhv.has_value());
  EXPECT_EQ(*c.hhv, 14.9);
}

TEST(Reproduce, NotReproducibleKeepsHhvsValueAndAFailedRunIsMissing) {
  const auto j = nlohmann::json::parse(R"({"fuel_g": 1620})");
  const ExpectedFigure lost = not_reproducible("fuel_g", 776.4, "g", "the CTUDC is lost", "l", "s");
  const FigureComparison c = compare_figure(lost, &j);
  EXPECT_EQ(c.agreement, Agreement::kNotReproducible);
  EXPECT_EQ(*c.hhv, 1620);
  EXPECT_EQ(compare_figure(within("fuel_g", 1620, "g", 1, "l", "s"), nullptr).agreement, Agreement::kMissing);
  EXPECT_EQ(compare_figure(within("no_key", 1, "g", 1, "l", "s"), &j).agreement, Agreement::kMissing);
  EXPECT_STREQ(agreement_name(Agreement::kNotReproducible), "not_reproducible");
}

TEST(Reproduce, ChildArgumentsFindTheStudyFileAndAddJsonAndTheResultFile) {
  const Experiment* e = find_experiment("hpa_design_fig2_8");
  ASSERT_NE(e, nullptr);
  const auto args = child_arguments(*e, true, "/tmp/out/x.h5");
  ASSERT_EQ(args.size(), 5u);
  EXPECT_EQ(args[0], "sweep");
  EXPECT_TRUE(std::filesystem::equivalent(args[1], std::filesystem::path(HHV_SOURCE_DIR) / "data/studies/fig2_8_quick.toml"))
      << args[1];
  EXPECT_EQ(args[2], "--json");
  EXPECT_EQ(args[3], "-o");
  EXPECT_EQ(args[4], "/tmp/out/x.h5");
  EXPECT_EQ(child_arguments(*e, false, "x.h5")[1].ends_with("fig2_8.toml"), true);
}

TEST(Reproduce, UnknownExperimentIsBadInput) {
  EXPECT_THROW(selected_experiments({"dpm_hev_crosscheck", "no_such_study"}), InputError);
  const auto two = selected_experiments({"dpm_hev_crosscheck", "hpa_design_fig2_8"});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0]->name, "hpa_design_fig2_8");  // registry order
  EXPECT_EQ(selected_experiments({}).size(), all_experiments().size());
}

}  // namespace
}  // namespace hhv::experiments
