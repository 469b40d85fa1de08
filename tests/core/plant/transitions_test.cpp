// The plant's mode transitions (core/plant/transitions.cpp): where a gear change, a clutch closing,
// an engine start or an HPM engagement makes an inertia's speed jump, the plant charges that
// energy (½ J ω² of the driveline's own inertias, closed form here) instead of creating it. (Before
// the mode state, a DP run on UDDS gained 0.32 kWh from such jumps: the energy audit of every
// shipped cycle, tests/controllers/energy_audit_test.cpp, holds the runs to 1e-3 now.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/drive_cycle.hpp"
#include "core/plant/vehicle_plant.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::plant {
namespace {

VehicleConfig vehicle(const char* name) { return load_vehicle(name, {"vehicle.mass_kg=7000"}, HHV_SOURCE_DIR "/data"); }

// ω of the engine group coupled in gear g (1-based) at v, at least idle.
double engine_speed(const VehicleConfig& c, const VehiclePlant& p, int g, double v) {
  const DrivelineParams& d = c.driveline;
  return std::max(d.gear_ratios[static_cast<std::size_t>(g - 1)] * d.final_drive_ratio * v / c.vehicle.wheel_radius,
                  p.engine().idle_speed());
}

const double kV0 = units::kmh_to_mps(40.0);

TEST(PlantTransitions, ADownshiftChargesTheEngineGroupsRotatingEnergyAtTheBestBsfc) {
  const VehicleConfig c = vehicle("phhv");
  const VehiclePlant p(c, DriveCycle("brake", {0, 1}, {kV0, kV0 - 1.0}));
  const StepPhysics s = p.step(0);
  const double J = engine_group_inertia(c.driveline);
  const double w4 = engine_speed(c, p, 4, kV0), w2 = engine_speed(c, p, 2, kV0);
  const Transition down = p.transition(s, Mode{4, false}, Mode{2, false});
  const double rise = 0.5 * J * (w2 * w2 - w4 * w4);
  EXPECT_GT(rise, 1e3);  // J: a 4 → 2 downshift at 40 km/h
  EXPECT_NEAR(down.work, rise, 1e-9 * rise);
  EXPECT_EQ(down.loss, 0.0);
  EXPECT_NEAR(down.fuel, rise * p.sync_fuel_per_joule(), 1e-12);
  // the way back up loses it: nothing is credited
  const Transition up = p.transition(s, Mode{2, false}, Mode{4, false});
  EXPECT_EQ(up.work, 0.0);
  EXPECT_EQ(up.fuel, 0.0);
  EXPECT_NEAR(up.loss, rise, 1e-9 * rise);
  // the best BSFC of a diesel map: 190 … 230 g/kWh
  EXPECT_GT(p.sync_fuel_per_joule() / units::kGramPerKWhToKgPerJ, 190.0);
  EXPECT_LT(p.sync_fuel_per_joule() / units::kGramPerKWhToKgPerJ, 230.0);
}

TEST(PlantTransitions, AnEngineStartCostsItsCrankingEnergyThroughTheStarterAndTheStartFuel) {
  const VehicleConfig c = vehicle("phhv");
  const VehiclePlant p(c, DriveCycle("brake", {0, 1}, {kV0, kV0 - 1.0}));
  ASSERT_EQ(p.engine_stop(), EngineStopPolicy::StartStop);
  const StepPhysics s = p.step(0);
  const DrivelineParams& d = c.driveline;
  const double idle = p.engine().idle_speed(), w3 = engine_speed(c, p, 3, kV0);
  const double crank = 0.5 * (d.engine_inertia + d.clutch_inertia) * idle * idle;
  const double sync = 0.5 * engine_group_inertia(d) * w3 * w3 - crank;
  const Transition start = p.transition(s, Mode{0, false}, Mode{3, false});
  EXPECT_NEAR(start.work, crank + sync, 1e-9 * (crank + sync));
  EXPECT_NEAR(start.fuel, (crank / 0.5 + sync) * p.sync_fuel_per_joule() + c.engine.start_fuel, 1e-12);
  EXPECT_EQ(c.engine.start_fuel, 0.5e-3);
  // stopping loses the group's energy
  const Transition stop = p.transition(s, Mode{3, false}, Mode{0, false});
  EXPECT_NEAR(stop.loss, crank + sync, 1e-9 * (crank + sync));
  EXPECT_EQ(stop.fuel, 0.0);
  // the original truck's engine idles while declutched: closing the clutch synchronizes from idle
  const VehicleConfig o = vehicle("original");
  const VehiclePlant q(o, DriveCycle("brake", {0, 1}, {kV0, kV0 - 1.0}));
  const Transition close = q.transition(q.step(0), Mode{0, false}, Mode{3, false});
  EXPECT_NEAR(close.work, sync, 1e-9 * sync);
  EXPECT_NEAR(close.fuel, sync * q.sync_fuel_per_joule(), 1e-12);
}

TEST(PlantTransitions, HpmEngagementSuppliesTwiceTheUnitsEnergyHalfOfItSlip) {
  const VehicleConfig c = vehicle("phhv");
  const VehiclePlant p(c, DriveCycle("brake", {0, 1}, {kV0, kV0 - 1.0}));
  const StepPhysics s = p.step(0);
  const double wh = c.hpm.gear_ratio * c.driveline.final_drive_ratio * s.speed_start / c.vehicle.wheel_radius;
  const double e = 0.5 * c.driveline.hpm_inertia * wh * wh;
  const Transition engage = p.transition(s, Mode{4, false}, Mode{4, true});
  EXPECT_NEAR(engage.work, 2 * e, 1e-9 * e);
  EXPECT_NEAR(engage.loss, e, 1e-9 * e);
  const Transition open = p.transition(s, Mode{4, true}, Mode{4, false});
  EXPECT_NEAR(open.loss, e, 1e-9 * e);
  EXPECT_EQ(open.work, 0.0);
  EXPECT_EQ(p.transition(s, Mode{4, true}, Mode{4, true}).fuel, 0.0);
}

// The scalar plant charges the transition from the step before, and it counts in the choice
// between the coupled and the declutched engine.
TEST(PlantTransitions, OperatingPointChargesTheTransitionFromThePreviousMode) {
  const VehicleConfig c = vehicle("phhv");
  const VehiclePlant p(c, DriveCycle("cruise", {0, 1}, {kV0, kV0}));
  const StepPhysics s = p.step(0);
  const OperatingPoint same = p.operating_point_in(s, 30e6, 0.0, Mode{4, false}, Mode{4, false});
  const OperatingPoint down = p.operating_point_in(s, 30e6, 0.0, Mode{4, false}, Mode{6, false});
  ASSERT_TRUE(same.feasible && down.feasible);
  EXPECT_EQ(same.transition_fuel, 0.0);
  EXPECT_GT(down.transition_fuel, 0.0);
  EXPECT_NEAR(down.cost, same.cost + down.transition_fuel, 1e-15);
  EXPECT_NEAR(down.transition_work, p.transition(s, Mode{6, false}, Mode{4, false}).work, 1e-9);
}

}  // namespace
}  // namespace hhv::plant
