// The ch. 7 runs (controllers/ev_run.hpp): the energy audit closes from independent quantities on
// shipped cycles for the three vehicles, the IHV ends in its pressure window, bad starts are refused.
#include "controllers/ev_run.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/ev_config.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::ctl {
namespace {

EvRunOptions coarse() {
  EvRunOptions o;
  o.ev.soc_points = 51;
  o.ihv.soc_points = 21;
  o.ihv.pressure_points = 33;
  o.ihv.oil_volume_points = 21;
  o.threads = 1;  // ctest runs two tests at once on two cores
  return o;
}

TEST(EvRun, EnergyAuditClosesOnShippedCyclesForTheThreeVehicles) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  for (const char* cycle : {"wltc_class3b", "udds", "nedc"}) {
    const DriveCycle c = DriveCycle::from_csv(test::shared_data_dir() / "drive_cycles" / (std::string(cycle) + ".csv"));
    for (const char* vehicle : {"suv_cev", "suv_iev", "suv_ihv"}) {
      if (std::string(vehicle) == "suv_ihv" && std::string(cycle) == "udds") continue;  // 2 cycles: its DP is 2-D
      const plant::EvPlant plant(load_ev_config(vehicle), c);
      const EvRun r = run_ev_dp(plant, coarse());
      ASSERT_TRUE(r.completed()) << vehicle << " " << cycle << ": " << r.message;
      const EvEnergyAudit& a = r.audit;
      EXPECT_LT(std::abs(a.residual_relative()), 1e-3) << vehicle << " " << cycle << " residual " << a.residual;
      EXPECT_NEAR(a.kinetic, 0.0, 1e-6);  // the cycles start and end at rest
      EXPECT_GT(a.road_load, 0.0);
      EXPECT_GT(a.battery, a.road_load) << vehicle << " " << cycle;  // losses are positive
      if (plant.kind() == EvKind::Ihv) {
        EXPECT_LE(std::abs(r.pressure_final - r.pressure_initial), r.pressure_window * (1.0 + 1e-9));
        EXPECT_GT(a.hydraulic_losses, 0.0);
      }
    }
  }
}

TEST(EvRun, ASocStartOutsideTheBatteryWindowIsRefused) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  const DriveCycle c = DriveCycle::from_csv(test::shared_data_dir() / "drive_cycles" / "nedc.csv");
  const plant::EvPlant plant(load_ev_config("suv_cev"), c);
  EvRunOptions o = coarse();
  o.soc_initial = 0.1;
  try {
    (void)run_ev_dp(plant, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "soc_initial = 0.1 must be in [battery.soc_min, battery.soc_max] = [0.2, 0.95]");
  }
}

TEST(EvRun, APackTooWeakForThePeakPowerIsInfeasibleAtTheStepItFails) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  const DriveCycle c = DriveCycle::from_csv(test::shared_data_dir() / "drive_cycles" / "wltc_class3b.csv");
  const plant::EvPlant plant(load_ev_config("suv_cev", {"battery.power_discharge_max_kW=40"}), c);
  const EvRun r = run_ev_dp(plant, coarse());
  EXPECT_FALSE(r.completed());
  EXPECT_NE(r.message.find("infeasible at step"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace hhv::ctl
