// The one evaluation of a run (controllers/run_evaluation.hpp) on hand-built runs whose figures
// follow from the definitions by hand: shifts between moving steps only, gear shares over the
// moving time with the engine coupled, fuel and distance sums, eq (3.17) and the recovery rate.
#include "controllers/run_evaluation.hpp"

#include <gtest/gtest.h>

#include "core/drive_cycle.hpp"
#include "core/units.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::ctl {
namespace {

OperatingPoint point(DriveMode mode, int gear, bool coupled, double speed, double fuel) {
  OperatingPoint o;
  o.feasible = true;
  o.mode = mode;
  o.gear = gear;
  o.engine_coupled = coupled;
  o.speed = speed;
  o.cost = fuel;
  return o;
}

TEST(RunEvaluation, ShiftsCountBetweenMovingStepsAndGearSharesAreOverCoupledMovingTime) {
  // a 1 Hz cycle of 6 steps; the evaluation reads only dt from the plant's steps
  const DriveCycle cycle("six", {0, 1, 2, 3, 4, 5, 6}, {0, 5, 5, 0, 0, 5, 5});
  const VehicleConfig v = load_vehicle("original", {}, HHV_SOURCE_DIR "/data");
  const VehiclePlant plant(v, cycle);
  ctl::Run r;
  r.points = {point(DriveMode::EngineOnly, 1, true, 2.5, 1e-4),
              point(DriveMode::EngineOnly, 2, true, 5.0, 2e-4),
              point(DriveMode::MechanicalBraking, 2, false, 2.5, 0.0),
              point(DriveMode::Standstill, 1, false, 0.0, 0.3e-4),  // standstill keeps gear 2
              point(DriveMode::EngineOnly, 2, true, 2.5, 1e-4),
              point(DriveMode::EngineOnly, 3, true, 5.0, 2e-4)};
  r.pressure.assign(7, 0.0);
  const RunMetrics m = evaluate_run(plant, r);
  EXPECT_EQ(m.shift_count, 2);  // 1→2, then 2→3 after the stop; 2→1→2 through standstill is none
  ASSERT_EQ(m.gear_share.size(), 6u);
  EXPECT_DOUBLE_EQ(m.gear_share[0], 1.0 / 4);  // 4 coupled moving steps: gear 1 once, 2 twice, 3 once
  EXPECT_DOUBLE_EQ(m.gear_share[1], 2.0 / 4);
  EXPECT_DOUBLE_EQ(m.gear_share[2], 1.0 / 4);
  EXPECT_DOUBLE_EQ(m.mode_share[static_cast<int>(DriveMode::Standstill)], 1.0 / 6);
  EXPECT_DOUBLE_EQ(m.mode_share[static_cast<int>(DriveMode::EngineOnly)], 4.0 / 6);
  EXPECT_DOUBLE_EQ(m.fuel, 6.3e-4);
  EXPECT_DOUBLE_EQ(m.distance, 17.5);
  EXPECT_EQ(m.fuel_corrected, m.fuel);  // no HPA: no eq (3.17) correction
}

TEST(RunEvaluation, SummaryKeysCarryTheirUnitsAndTheCorrectedFuelVolume) {
  RunMetrics m;
  m.fuel = 1.0;
  m.fuel_corrected = 0.835;
  m.distance = 10e3;
  m.mode_share.assign(kDriveModeCount, 0.0);
  m.gear_share.assign(6, 0.0);
  Summary s;
  add_run_summary(s, m, true);
  const auto value = [&](const std::string& key) {
    for (const auto& item : s.items())
      if (item.key == key) return std::get<double>(item.value);
    ADD_FAILURE() << key << " missing";
    return 0.0;
  };
  EXPECT_DOUBLE_EQ(value("fuel_g"), 1000.0);
  EXPECT_DOUBLE_EQ(value("fuel_corrected_g"), 835.0);
  EXPECT_DOUBLE_EQ(value("fuel_L_per_100km"), 10.0);  // 0.835 kg = 1 L of diesel over 10 km
  EXPECT_DOUBLE_EQ(value("distance_km"), 10.0);
}

}  // namespace
}  // namespace hhv::ctl
