// The energy audit of a run (controllers/energy_audit.hpp): on hand-built runs every term follows
// from the thesis's equations by hand (a cruise costs road load and mesh losses, a coast-down on the
// brakes turns kinetic energy into road load and brake work, a declutched flywheel gives back its
// rotating energy, a fuel-cut engine above its drag torque is a motoring deficit); and on every
// shipped cycle the DP's and the rule-based EMS's runs conserve energy to 1e-3 with no motoring
// deficit.
//
// EnergyAuditOnShippedCycles failed on the plant before issue 13's fixes (a fuel-cut engine
// absorbing less than its drag torque, free flywheel energy at gear changes and clutch closings,
// the HPA step at its start-of-step pressure); its output decomposes each run's residual into
// those defects.
#include "controllers/energy_audit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include "controllers/ems_case.hpp"
#include "core/drive_cycle.hpp"
#include "core/units.hpp"
#include "core/vehicle_config.hpp"
#include "tests/support/test_support.hpp"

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
  // declutched, the original truck's engine idles (J_e + J_c at idle) and the AMT input stands
  const double idle = plant.engine().idle_speed();
  const double flywheel = 0.5 * (d.engine_inertia + d.clutch_inertia + d.gearbox_input_inertia) * we * we -
                          0.5 * (d.engine_inertia + d.clutch_inertia) * idle * idle;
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

// Every cycle the project ships: the built-in ones and the CSV files of the shared data.
std::set<std::string> shipped_cycles(const std::filesystem::path& dir) {
  std::set<std::string> names(builtin_cycle_names().begin(), builtin_cycle_names().end());
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".csv" && e.path().stem() != "cycle_statistics") names.insert(e.path().stem().string());
  return names;
}

TEST(EnergyAuditOnShippedCycles, DpAndRuleRunsConserveEnergyAndNoFuelCutEngineMotorsBelowItsDrag) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles");
  const std::filesystem::path dir = test::shared_data_dir() / "drive_cycles";
  EmsOptions o;
  o.plant.cap_demand = true;
  o.problem.pressure_points = 61;  // coarse: the audit's meaning does not depend on the grid
  o.problem.displacement_points = 41;
  o.threads = 1;
  // kWh: the audit's residual and motoring deficit; the residual's parts: the bookkeeping residual,
  // hpa_step_defect, the flywheel remainder (Σ T_w ω_w Δt − kinetic − rotating − road load) and the
  // transitions' work − loss
  std::printf("%-18s %-13s %11s %11s %11s %11s %11s %11s %11s\n", "cycle", "run", "residual", "relative", "motoring",
              "bookkeeping", "hpa_step", "flywheel", "transitions");
  for (const char* vehicle : {"phhv", "original"}) {
    const VehicleConfig v = load_vehicle(vehicle, {"vehicle.mass_kg=7000"}, HHV_SOURCE_DIR "/data");
    for (const std::string& name : shipped_cycles(dir)) {
      const DriveCycle cycle = load_drive_cycle(name, dir);
      EmsCase c(v, cycle, o);
      const EvaluatedRun dp = solve_dp(c, o);
      ASSERT_TRUE(dp.ok()) << name << ": " << dp.run.message;
      const EvaluatedRun rule = simulate_rule(c, o, make_schedule(c, o, &dp));
      ASSERT_TRUE(rule.ok()) << name << ": " << rule.run.message;
      for (const EvaluatedRun* e : {&dp, &rule}) {
        const EnergyAudit& a = e->metrics.audit;
        const BookkeepingBalance& b = e->metrics.bookkeeping;
        // what the per-step δ carries vs the trace's kinetic and the switched inertias' energy
        const double flywheel = b.wheel - (a.kinetic_energy_change + a.rotating_energy_change + a.road_load_work);
        const std::string run = std::string(vehicle) + "_" + (e == &dp ? "dp" : "rule");
        const auto kWh = [](double J) { return units::J_to_kWh(J); };
        std::printf("%-18s %-13s %11.5f %11.2e %11.5f %11.5f %11.5f %11.5f %11.5f\n", name.c_str(), run.c_str(),
                    kWh(a.residual), a.residual_relative, kWh(a.engine_motoring_deficit), kWh(b.residual),
                    kWh(b.hpa_step_defect), kWh(flywheel), kWh(a.transition_work - a.transition_loss));
        EXPECT_LE(std::abs(a.residual_relative), 1e-3) << name << " " << run << ": residual " << kWh(a.residual)
                                                       << " kWh of " << kWh(a.energy_cycled) << " kWh cycled";
        // the residual is the plant's defects and nothing else (energy_audit.hpp, "Relation")
        EXPECT_NEAR(a.residual, b.residual + b.hpa_step_defect + a.transition_work - a.transition_loss + flywheel,
                    1e-9 * a.energy_cycled)
            << name << " " << run;
        EXPECT_NEAR(a.engine_motoring_deficit, 0.0, 1e-6 * a.energy_cycled)
            << name << " " << run << ": " << kWh(a.engine_motoring_deficit) << " kWh of friction unpaid";
      }
    }
  }
}

}  // namespace
}  // namespace hhv::ctl
