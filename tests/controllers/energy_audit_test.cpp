// The energy audit of a run (controllers/energy_audit.hpp) on hand-built runs whose every term
// follows from the thesis's equations by hand: a cruise costs road load and mesh losses, a coast-down
// on the brakes turns kinetic energy into road load and brake work, a declutched flywheel gives back
// its rotating energy, a fuel-cut engine above its drag torque is a motoring deficit.
#include "controllers/energy_audit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/drive_cycle.hpp"
#include "core/units.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::ctl {
namespace {

VehicleConfig original() { return load_vehicle("original", {}, HHV_SOURCE_DIR "/data"); }

// Hand formulas from the parameters (not the code under test): eq (2.2) on the level and the mass
// of the vehicle with the inertias that always turn with its wheels.
double road_force(const VehicleConfig& c, double v) {
  const VehicleParams& p = c.vehicle;
  return p.mass * units::kGravity * p.rolling_resistance +
         0.5 * p.air_density * p.frontal_area * p.drag_coefficient * v * v;
}
double equivalent_mass(const VehicleConfig& c) {
  const DrivelineParams& d = c.driveline;
  const double R = c.vehicle.wheel_radius, i_f = d.final_drive_ratio;
  return c.vehicle.mass +
         (c.vehicle.wheels_inertia + (d.driveshaft_inertia + d.final_drive_inertia) * i_f * i_f) / (R * R);
}
double engine_speed(const VehicleConfig& c, int gear, double v) {
  return c.driveline.gear_ratios[static_cast<std::size_t>(gear - 1)] * c.driveline.final_drive_ratio * v /
         c.vehicle.wheel_radius;
}

OperatingPoint coupled(const VehicleConfig& c, int gear, double v, double torque, double fuel_rate) {
  OperatingPoint o;
  o.feasible = true;
  o.mode = DriveMode::EngineOnly;
  o.speed = v;
  o.gear = gear;
  o.engine_coupled = o.engine_running = true;
  o.engine_speed = engine_speed(c, gear, v);
  o.engine_torque = torque;
  o.fuel_rate = fuel_rate;
  return o;
}

Run run_of(std::vector<OperatingPoint> points) {
  Run r;
  r.pressure.assign(points.size() + 1, 0.0);
  r.points = std::move(points);
  return r;
}

TEST(EnergyAudit, ACruiseInDirectGearCostsRoadLoadAndMeshLossesOnly) {
  const VehicleConfig c = original();
  const double v = 15.0;
  const VehiclePlant plant(c, DriveCycle("cruise", {0, 1, 2}, {v, v, v}));
  const double F = road_force(c, v), R = c.vehicle.wheel_radius;
  const double eta = c.driveline.gear_efficiencies[4] * c.driveline.final_drive_efficiency;
  const double Te = F * R / (c.driveline.gear_ratios[4] * c.driveline.final_drive_ratio * eta);
  const OperatingPoint o = coupled(c, 5, v, Te, 1e-3);
  const EnergyAudit a = energy_audit(plant, run_of({o, o}));
  const double road = F * v * 2.0;
  EXPECT_NEAR(a.road_load_work, road, 1e-9 * road);
  EXPECT_NEAR(a.engine_shaft_work, road / eta, 1e-9 * road);
  EXPECT_NEAR(a.mesh_losses, road / eta - road, 1e-9 * road);
  EXPECT_EQ(a.kinetic_energy_change, 0.0);
  EXPECT_EQ(a.rotating_energy_change, 0.0);  // same gear and speed at the start and the end
  EXPECT_EQ(a.mechanical_brake_work, 0.0);
  EXPECT_NEAR(a.slip_losses, 0.0, 1e-12 * road);  // the clutch does not slip (rounding of ω_e only)
  EXPECT_EQ(a.accumulator_release, 0.0);
  EXPECT_NEAR(a.energy_cycled, road / eta, 1e-9 * road);
  EXPECT_NEAR(a.residual, 0.0, 1e-9 * road);
  EXPECT_EQ(a.engine_motoring_deficit, 0.0);  // fuelled
}

TEST(EnergyAudit, ACoastDownOnTheBrakesTurnsKineticEnergyIntoRoadLoadAndBrakeWork) {
  const VehicleConfig c = original();
  const VehiclePlant plant(c, DriveCycle("coast", {0, 1, 2, 3, 4}, {8, 6, 4, 2, 0}));
  const double Meq = equivalent_mass(c), R = c.vehicle.wheel_radius, a_decel = -2.0;
  std::vector<OperatingPoint> points;
  double road = 0.0;
  for (double v : {7.0, 5.0, 3.0, 1.0}) {  // mean speeds, declutched, the brakes take the rest
    OperatingPoint o;
    o.feasible = true;
    o.mode = DriveMode::MechanicalBraking;
    o.speed = v;
    o.brake_torque = -(Meq * a_decel + road_force(c, v)) * R;
    points.push_back(o);
    road += road_force(c, v) * v;
  }
  const EnergyAudit a = energy_audit(plant, run_of(points));
  const double kinetic = 0.5 * Meq * 8.0 * 8.0;
  EXPECT_NEAR(a.kinetic_energy_change, -kinetic, 1e-9 * kinetic);
  EXPECT_NEAR(a.road_load_work, road, 1e-9 * kinetic);
  EXPECT_NEAR(a.mechanical_brake_work, kinetic - road, 1e-9 * kinetic);
  EXPECT_EQ(a.engine_shaft_work, 0.0);
  EXPECT_EQ(a.mesh_losses, 0.0);
  EXPECT_NEAR(a.energy_cycled, kinetic, 1e-9 * kinetic);  // the only source: ½ (|ΔKE| + road + brakes)
  EXPECT_NEAR(a.residual, 0.0, 1e-9 * kinetic);
}

TEST(EnergyAudit, AFlywheelDeclutchedAtTheEndGivesBackItsRotatingEnergy) {
  const VehicleConfig c = original();
  const double v = 10.0;
  const VehiclePlant plant(c, DriveCycle("cruise", {0, 1, 2}, {v, v, v}));
  OperatingPoint declutched;
  declutched.feasible = true;
  declutched.mode = DriveMode::MechanicalBraking;
  declutched.speed = v;
  const EnergyAudit a = energy_audit(plant, run_of({coupled(c, 3, v, 0.0, 1e-3), declutched}));
  const DrivelineParams& d = c.driveline;
  const double we = engine_speed(c, 3, v);
  const double flywheel = 0.5 * (d.engine_inertia + d.clutch_inertia + d.gearbox_input_inertia) * we * we;
  const double road = road_force(c, v) * v * 2.0;
  EXPECT_NEAR(a.rotating_energy_change, -flywheel, 1e-9 * flywheel);
  EXPECT_NEAR(a.road_load_work, road, 1e-9 * road);
  // nothing drives: the flywheel's energy is all there is against the road load
  EXPECT_NEAR(a.residual, flywheel - road, 1e-9 * road);
}

TEST(EnergyAudit, AFuelCutEngineTurningAboveItsDragTorqueIsAMotoringDeficit) {
  const VehicleConfig c = original();
  const double v = 10.0;
  const VehiclePlant plant(c, DriveCycle("overrun", {0, 1, 2, 3}, {v, v, v, v}));
  const double we = engine_speed(c, 4, v);
  ASSERT_GT(we, plant.engine().idle_speed());
  const double drag = plant.engine().drag_torque(we);
  ASSERT_LT(drag, 0.0);
  const EnergyAudit a = energy_audit(plant, run_of({coupled(c, 4, v, 0.5 * drag, 0.0),      // half its drag, no fuel
                                                    coupled(c, 4, v, drag, 0.0),            // at its drag: paid
                                                    coupled(c, 4, v, 0.5 * drag, 1e-4)}));  // fuelled: no fuel cut
  const double deficit = -0.5 * drag * we * 1.0;
  EXPECT_NEAR(a.engine_motoring_deficit, deficit, 1e-12 * deficit);
  EXPECT_NEAR(a.engine_shaft_work, 2.0 * drag * we, 1e-12 * deficit);  // net: motoring counts negative
}

}  // namespace
}  // namespace hhv::ctl
