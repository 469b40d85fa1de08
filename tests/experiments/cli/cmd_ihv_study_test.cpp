// `hhv ihv-study`: the JSON keys per vehicle and the comparisons, the HDF5 series, and bad
// input (one line, exit 2 or 3, no file).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

TEST(IhvStudyCommand, JsonHasEachVehiclesEnergyAndTheComparisonsAndWritesTheSeries) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  test::TempDir dir;
  const auto out = dir.path() / "ihv.h5";
  const auto r = test::run_hhv("ihv-study --cycle nedc --grid-soc 21 --grid-pressure 33 --oil-volume-points 21 --threads 1 --json -o " +
                               test::quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* v : {"cev", "iev", "ihv"})
    for (const char* key : {"energy_kWh", "energy_kWh_per_100km", "soc_initial", "soc_final", "energy_audit"})
      ASSERT_TRUE(j[v].contains(key)) << v << " " << key;
  EXPECT_TRUE(j["ihv"].contains("p_initial_MPa"));
  EXPECT_TRUE(j["ihv"].contains("p_final_MPa"));
  for (const char* key : {"ihv_vs_cev", "ihv_vs_iev", "iev_vs_cev"}) ASSERT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["ihv_vs_cev"].get<double>(),
              j["ihv"]["energy_kWh"].get<double>() / j["cev"]["energy_kWh"].get<double>() - 1.0, 1e-12);
  EXPECT_GT(j["ihv_vs_cev"].get<double>(), 0.0);  // the hydraulic round trip costs energy (§7.4.4)
  EXPECT_LT(j["cev"]["soc_final"].get<double>(), j["cev"]["soc_initial"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(IhvStudyCommand, BadInputIsOneLineWithTheRightExitCodeAndNoFile) {
  test::expect_failure("ihv-study --cycle nedc --set cev:battery.soc_min=1.5", 2, "battery.soc_min");
  test::expect_failure("ihv-study --cycle nedc --set truck:battery.soc_min=0.3", 2, "not cev, iev or ihv");
  test::expect_failure("ihv-study --cycle nedc --oil-volume-points 10", 2, "--oil-volume-points = 10 must be odd");
  test::expect_failure("ihv-study --cycle nedc --set cev:front.machine=no_such_motor", 2, "no_such_motor");
}

TEST(IhvStudyCommand, AGridBeyondTheMachinesMemoryExitsTwoSayingWhatItNeeds) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  // 10^5 SoC x 10^5 pressure nodes: refused from the sizes, in well under a second, not bad_alloc
  test::expect_failure("ihv-study --cycle nedc --grid-soc 100000 --grid-pressure 100000 --threads 1", 2,
                       "nodes x 2 axes needs 149 GiB, more than the ");
}

TEST(IhvStudyCommand, APackThatCannotDeliverTheCyclesPeakPowerExitsThreeNamingTheStep) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  test::expect_failure("ihv-study --cycle wltc_class3b --grid-soc 11 --grid-pressure 17 --oil-volume-points 9 --threads 1 "
                       "--set cev:battery.power_discharge_max_kW=40",
                       3, "infeasible at step");
}

}  // namespace
}  // namespace hhv
