// The vehicle plant (core/plant/vehicle_plant.hpp): the idle HPM declutched (Table 4.1), the
// capability check, option checks, step tables shared between accumulator designs, and the engine's
// fuel between its drag torque and 0 N·m.
#include "core/plant/vehicle_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "core/drive_cycle.hpp"
#include "core/error.hpp"
#include "core/plant/batch.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::plant {
namespace {

VehicleConfig vehicle(const char* name, std::vector<std::string> set = {}) {
  set.insert(set.begin(), "vehicle.mass_kg=7000");
  return load_vehicle(name, set, HHV_SOURCE_DIR "/data");
}

// Table 4.1: in engine driving mode the HPM clutch is open. At x = 0 the HPM therefore neither
// drags (no torque), nor leaks (no flow: the pressure stays), nor adds its inertia to δ; at any
// x ≠ 0 it is engaged and does all three.
TEST(VehiclePlant, IdleHpmIsDeclutchedWithoutDragLeakOrInertia) {
  const DriveCycle nedc = nedc_cycle();
  const VehicleConfig v = vehicle("phhv");
  const VehiclePlant p(v, nedc);
  std::size_t k = 0;  // a moving step at 50 km/h cruise, within the HPM's speed range
  while (!(std::abs(p.steps()[k].mean_speed_mps - 50 / 3.6) < 0.01 && p.steps()[k].accel_mps2 == 0.0)) ++k;
  const StepPhysics s = p.step(k);
  const OperatingPoint idle = p.operating_point(s, 30e6, 0.0, 4);
  ASSERT_TRUE(idle.feasible) << idle.reason;
  EXPECT_FALSE(idle.hpm_engaged);
  EXPECT_EQ(idle.hpm_torque, 0.0);
  EXPECT_EQ(idle.hpm_flow, 0.0);
  EXPECT_EQ(idle.pressure_next, 30e6);
  EXPECT_EQ(idle.mode, DriveMode::EngineOnly);
  EXPECT_DOUBLE_EQ(idle.delta, rotational_inertia_factor(v.vehicle, v.driveline, 7000, 3, true, 0.0));
  const OperatingPoint working = p.operating_point(s, 30e6, 0.2, 4);
  ASSERT_TRUE(working.feasible) << working.reason;
  EXPECT_TRUE(working.hpm_engaged);
  EXPECT_GT(working.hpm_torque, 0.0);
  EXPECT_LT(working.pressure_next, 30e6);
  EXPECT_GT(working.delta, idle.delta);  // + (i_h i_f)² J_h / (M R_w²)
}

// A coupled engine asked for a torque between its drag T_drag(ω) and 0 runs at that torque and burns
// the Willans-line fuel ṁ_f(ω, 0)·(T_e − T_drag)/(−T_drag) (friction is not free), in the scalar
// and the batched form alike; the batched fuel is continuous where the fuel cut starts (T_drag).
// The original vehicle idles while declutched, so on a light deceleration the coupled engine that
// burns less than idle is the cheaper option: one-step cycles from 40, 60 and 80 km/h at −0.02 …
// −0.6 m/s².
TEST(VehiclePlant, CoupledEngineBetweenDragAndZeroTorqueBurnsTheWillansFuel) {
  const VehicleConfig v = vehicle("original");
  int found = 0;
  for (double kmh : {40.0, 60.0, 80.0})
    for (double a = -0.02; a > -0.6; a -= 0.02) {
      const VehiclePlant p(v, DriveCycle("coast", {0, 1}, {units::kmh_to_mps(kmh), units::kmh_to_mps(kmh) + a}));
      const EngineModel& e = p.engine();
      const StepPhysics s = p.step(0);
      for (std::size_t g = 0; g < p.gears(); ++g) {
        const OperatingPoint o = p.operating_point(s, 0.0, 0.0, static_cast<int>(g + 1));
        const double drag = s.engine_drag[g];
        if (!o.feasible || !o.engine_coupled || !(o.engine_torque < 0.0 && o.engine_torque > drag)) continue;
        ++found;
        ASSERT_GT(s.engine_speed[g], e.idle_speed()) << kmh << " km/h, a = " << a;
        const double willans = e.fuel_table()(s.engine_speed[g], 0.0) * ((o.engine_torque - drag) / -drag);
        EXPECT_GT(o.cost, 0.0) << kmh << " km/h, a = " << a;
        EXPECT_NEAR(o.fuel_rate, willans, 1e-12 * willans) << kmh << " km/h, a = " << a;
        const double hpm_wheel = 0.0;
        double fuel = 0.0;
        p.engine_fuel(s, g, false, 1, &hpm_wheel, &fuel);
        EXPECT_NEAR(fuel, o.cost, 1e-12 * o.cost) << kmh << " km/h, a = " << a << ", gear " << g + 1;
        // wheel torques that put the engine 1e-9 of its drag either side of T_drag
        const double demand = s.wheel_demand(g, true, false), overrun = s.wheel_to_engine_overrun[g];
        const double around[2] = {demand - drag * (1.0 - 1e-9) / overrun, demand - drag * (1.0 + 1e-9) / overrun};
        double cut[2];
        p.engine_fuel(s, g, false, 2, around, cut);
        EXPECT_NEAR(cut[0], 0.0, 1e-8 * e.fuel_table()(s.engine_speed[g], 0.0) * s.dt);
        EXPECT_EQ(cut[1], 0.0);
      }
    }
  EXPECT_GE(found, 20);
}

TEST(VehiclePlant, CapabilityCheckNamesTheFirstStepBeyondEnginePlusHpm) {
  // 0 → 50 km/h in 2 s (7 m/s²) is beyond engine + HPM
  const DriveCycle hard("hard", {0, 1, 2, 3, 4},
                        {0, 0, units::kmh_to_mps(25), units::kmh_to_mps(50), units::kmh_to_mps(50)});
  const auto why = VehiclePlant(vehicle("phhv"), hard).capability_check();
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("step 1 "), std::string::npos) << *why;
  EXPECT_NE(why->find("above the engine + HPM capability"), std::string::npos) << *why;
  EXPECT_FALSE(VehiclePlant(vehicle("phhv"), ece15_cycle()).capability_check().has_value());
}

TEST(VehiclePlant, RejectsAnEmptyPressureRange) {
  PlantOptions o;
  o.pressure_min = 40e6;
  o.pressure_max = 17e6;
  try {
    VehiclePlant(vehicle("phhv"), ece15_cycle(), o);
    ADD_FAILURE() << "no error for P_min > P_max";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "pressure_min = 40 MPa must be < pressure_max = 17 MPa");
  }
}

// A StepTable shared between accumulator designs (design/evaluate.cpp) changes no bit of the step
// physics or of an operating point, and is refused for a vehicle whose physics would differ.
TEST(VehiclePlant, SharedStepTableGivesTheSameBitsAndIsRefusedForAnotherVehicle) {
  const DriveCycle nedc = nedc_cycle();
  PlantOptions o;
  o.cap_demand = true;
  const VehiclePlant first(vehicle("phhv"), nedc, o);
  const auto table = first.step_table();
  EXPECT_GT(first.capped_steps().size(), 10u);
  const VehicleConfig other_hpa = vehicle("phhv", {"hpa.pressure_min_MPa=12", "hpa.gas_volume_L=90"});
  const VehiclePlant fresh(other_hpa, nedc, o);
  const VehiclePlant shared(other_hpa, nedc, o, table);
  EXPECT_EQ(shared.step_table(), table);
  EXPECT_EQ(shared.capped_steps(), fresh.capped_steps());
  for (std::size_t k = 0; k < nedc.steps().size(); ++k) {
    const StepPhysics a = fresh.step(k), b = shared.step(k);
    ASSERT_EQ(std::memcmp(a.demand, b.demand, sizeof a.demand), 0) << "step " << k;
    ASSERT_EQ(std::memcmp(a.fuel_row, b.fuel_row, sizeof a.fuel_row), 0) << "step " << k;
    ASSERT_EQ(std::memcmp(a.engine_torque_max, b.engine_torque_max, sizeof a.engine_torque_max), 0) << "step " << k;
    ASSERT_EQ(a.accel, b.accel);
    ASSERT_EQ(a.hpm_speed, b.hpm_speed);
    const OperatingPoint oa = fresh.operating_point(a, 25e6, -0.3, 3), ob = shared.operating_point(b, 25e6, -0.3, 3);
    ASSERT_EQ(oa.cost, ob.cost);
    ASSERT_EQ(oa.pressure_next, ob.pressure_next);
  }
  EXPECT_THROW(VehiclePlant(vehicle("phhv", {"vehicle.mass_kg=9000"}), nedc, o, table), std::invalid_argument);
  EXPECT_THROW(VehiclePlant(other_hpa, nedc, PlantOptions{}, table), std::invalid_argument);
  EXPECT_THROW(VehiclePlant(other_hpa, ece15_cycle(), o, table), std::invalid_argument);
  EXPECT_THROW(VehiclePlant(vehicle("phhv", {"hpm.gear_ratio=2.2"}), nedc, o, table), std::invalid_argument);
  PlantOptions idle = o;
  idle.engine_stop = EngineStopPolicy::Idle;
  EXPECT_THROW(VehiclePlant(other_hpa, nedc, idle, table), std::invalid_argument);
}

}  // namespace
}  // namespace hhv::plant
