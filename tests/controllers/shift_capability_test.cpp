// The HPM's torque-compensation capability during power-on gear shifts (controllers/
// shift_capability.hpp, thesis §6.2, Fig. 6.11–6.13): the available force against a hand
// calculation from the HPM formula, zero above the HPM's maximum speed, schedule points monotone in
// pressure, a run's gear changes and shares on a hand-made run, and the rule-based run of a cycle.
#include "controllers/shift_capability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "controllers/run_evaluation.hpp"
#include "core/drive_cycle.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::ctl {
namespace {

struct Fixture {
  VehicleConfig v = load_vehicle("phhv", {}, HHV_SOURCE_DIR "/data");
  VehiclePlant plant{v, ece15_cycle()};
};

// F_avail by hand from data/vehicles/phhv.toml and core/hpm.hpp's formulas (not the model's code):
// Δp = P − P_LPA, the LPA compressed by the oil the HPA holds; T = dΔp − (Cv μ d ω + Cf d Δp +
// Ch ρ d^(5/3) ω²/2); F = T i_h i_f η_h η_f / R_w.
double force_by_hand(double p_hpa, double v) {
  const double pi = 3.14159265358979323846;
  const double v_oil = 70e-3 * (1.0 - std::pow(17e6 / p_hpa, 1.0 / 1.4));  // HPA: P0 17 MPa, 70 L, k 1.4
  const double p_lpa = 1e6 * std::pow(150e-3 / (150e-3 + v_oil), 1.4);     // LPA: 1 MPa, 150 L, k 1.4
  const double dp = p_hpa - p_lpa;
  const double d = 107e-6 / (2.0 * pi), mu = 32e-6 * 870.0, rho = 870.0;
  const double w = 2.0 * 4.55 * v / 0.439;  // i_h i_f v / R_w
  const double loss = 23.5e3 * mu * d * w + 53.7e-3 * d * dp + 53.6 * rho * std::pow(d, 5.0 / 3.0) * w * w / 2.0;
  return (d * dp - loss) * 2.0 * 4.55 * 0.98 * 0.96 / 0.439;
}

TEST(ShiftCapability, AvailableForceIsTheHpmFormulaAtFullDisplacementWithItsLosses) {
  Fixture f;
  for (double p_MPa : {17.0, 25.0, 40.0}) {
    for (double v_kmh : {5.0, 30.0, 60.0}) {
      const double p = units::MPa_to_Pa(p_MPa), v = units::kmh_to_mps(v_kmh);
      EXPECT_NEAR(hpm_available_force(f.plant, p, v), force_by_hand(p, v), 1e-9 * force_by_hand(p, v))
          << p_MPa << " MPa, " << v_kmh << " km/h";
    }
  }
  // the figures at 30 km/h: 4.84 kN at 17 MPa (Δp 16 MPa), 12.14 kN at 40 MPa (Δp 39.24 MPa)
  EXPECT_NEAR(hpm_available_force(f.plant, 17e6, units::kmh_to_mps(30.0)), 4837.89, 0.01);
  EXPECT_NEAR(hpm_available_force(f.plant, 40e6, units::kmh_to_mps(30.0)), 12140.72, 0.01);
}

TEST(ShiftCapability, NothingAboveTheHpmMaximumSpeedWhereItsClutchOpens) {
  Fixture f;
  const double v_max = 3550.0 * 2.0 * 3.14159265358979323846 / 60.0 * 0.439 / (2.0 * 4.55);  // 64.6 km/h
  EXPECT_GT(hpm_available_force(f.plant, 40e6, 0.999 * v_max), 5000.0);
  EXPECT_EQ(hpm_available_force(f.plant, 40e6, 1.001 * v_max), 0.0);
  EXPECT_EQ(hpm_available_force(f.plant, 17e6, 1.001 * v_max), 0.0);
}

TEST(ShiftCapability, SchedulePointsAreMonotoneInPressureAndTheirDemandIsThePedalOverTheEnvelope) {
  Fixture f;
  const ShiftSchedule s = economic_schedule(f.plant);
  const std::vector<double> p{17e6, 25e6, 32e6, 40e6};
  const auto points = schedule_capability(f.plant, s, p);
  ASSERT_EQ(points.size(), 2 * (f.plant.gears() - 1) * s.pedal().size());  // 110
  std::vector<int> count(p.size(), 0);
  for (const auto& q : points) {
    const double demand = q.pedal * f.plant.envelope_force(q.speed);
    EXPECT_DOUBLE_EQ(q.required_force, std::min(demand, f.plant.gear_force_max(q.from_gear, q.speed)));
    for (std::size_t i = 0; i < p.size(); ++i) {
      count[i] += q.compensable(i);
      if (i == 0) continue;
      EXPECT_GE(q.available_force[i], q.available_force[i - 1]);
      EXPECT_TRUE(!q.compensable(i - 1) || q.compensable(i));
    }
  }
  EXPECT_GT(count[3], count[0]);                         // more at 40 MPa than at 17 MPa
  EXPECT_LT(count[3], static_cast<int>(points.size()));  // the 1→2 shift at full pedal is beyond the HPM
  // the first point: upshift 1→2 at pedal 0, nothing to replace
  EXPECT_EQ(points[0].from_gear, 1);
  EXPECT_EQ(points[0].to_gear, 2);
  EXPECT_EQ(points[0].required_force, 0.0);
  EXPECT_TRUE(points[0].compensable(0));
  EXPECT_THROW(schedule_capability(f.plant, s, std::vector<double>{17e6, -1.0}), InputError);
}

// A hand-made run over 0, 3, 6, 0, 0, 3, 6 m/s: 1st gear engine 2000 N·m at the wheels, an upshift to
// 2nd (power on, 4.56 kN: compensable, 5.00 kN at 17 MPa), the engine 30 kN·m, an upshift to 3rd while braking starts
// (power on, 68.3 kN: not compensable), a standstill (keeps the gear), a launch in 1st (a change 3→1
// with nothing to replace).
TEST(ShiftCapability, GearChangesOfAHandMadeRunAndTheirShares) {
  const VehicleConfig v = load_vehicle("phhv", {}, HHV_SOURCE_DIR "/data");
  const DriveCycle cycle("hand", {0, 1, 2, 3, 4, 5, 6}, {0, 3, 6, 0, 0, 3, 6});
  const VehiclePlant plant(v, cycle);
  ctl::Run run;
  const int gear[] = {1, 2, 3, 1, 1, 1};
  const double engine[] = {2000, 30000, 0, 0, 1500, 1500};  // N·m at the wheels
  for (std::size_t k = 0; k < 6; ++k) {
    OperatingPoint o;
    o.feasible = true;
    o.gear = gear[k];
    o.speed = plant.steps()[k].mean_speed_mps;
    o.accel = plant.steps()[k].accel_mps2;
    o.engine_coupled = engine[k] > 0;
    o.engine_wheel_torque = engine[k];
    o.mode = k == 3 ? DriveMode::Standstill : (engine[k] > 0 ? DriveMode::EngineOnly : DriveMode::MechanicalBraking);
    run.points.push_back(o);
  }
  run.pressure = {30e6, 29e6, 28e6, 28e6, 28e6, 27e6, 26e6};
  const std::vector<double> p{17e6, 40e6};
  const RunShiftCapability r = run_capability(plant, run, p);
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.power_on_events, 2u);
  const ShiftEventCapability& a = r.events[0];
  EXPECT_EQ(a.step, 1u);
  EXPECT_EQ(a.from_gear, 1);
  EXPECT_EQ(a.to_gear, 2);
  EXPECT_DOUBLE_EQ(a.speed, 3.0);
  EXPECT_EQ(a.pressure, 29e6);
  EXPECT_DOUBLE_EQ(a.required_force, 2000 / 0.439);
  EXPECT_NEAR(a.available_force[0], force_by_hand(17e6, 3.0), 1e-6);
  EXPECT_NEAR(a.available_force_actual, force_by_hand(29e6, 3.0), 1e-6);
  EXPECT_TRUE(a.compensable(0) && a.compensable(1) && a.compensable_actual());
  EXPECT_DOUBLE_EQ(r.events[1].required_force, 30000 / 0.439);
  EXPECT_FALSE(r.events[1].compensable(1));
  EXPECT_EQ(r.events[2].step, 4u);  // 3 → 1 across the standstill
  EXPECT_EQ(r.events[2].from_gear, 3);
  EXPECT_EQ(r.events[2].required_force, 0.0);
  EXPECT_FALSE(r.events[2].power_on());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_DOUBLE_EQ(r.share[i], 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(r.power_on_share[i], 0.5);
  }
  EXPECT_DOUBLE_EQ(r.share_actual, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.power_on_share_actual, 0.5);
  EXPECT_TRUE(std::isnan(run_capability(plant, ctl::Run{}, p).share[0]));  // no event, no share
}

TEST(ShiftCapability, RuleBasedRunOfACycleCountsEveryShiftAndItsSharesGrowWithPressure) {
  const VehicleConfig v = load_vehicle("phhv", {}, HHV_SOURCE_DIR "/data");
  EmsOptions o;
  o.problem.pressure_points = 61;
  o.problem.displacement_points = 21;
  const std::vector<double> p{17e6, 40e6};
  const CycleShiftCapability c = cycle_shift_capability(v, ece15_cycle(), o, p);
  ASSERT_TRUE(c.run.ok()) << c.run.run.message;
  EXPECT_EQ(c.schedule.name(), "dp");
  EXPECT_EQ(c.schedule_points.size(), 110u);
  const RunShiftCapability& r = c.shifts;
  EXPECT_EQ(static_cast<int>(r.events.size()), c.run.metrics.shift_count);
  ASSERT_GT(r.power_on_events, 0u);
  for (const auto& e : r.events) {
    const OperatingPoint& before = c.run.run.points[e.step - 1];
    EXPECT_DOUBLE_EQ(e.required_force, before.engine_coupled ? std::max(0.0, before.engine_wheel_torque) / 0.439 : 0);
    EXPECT_EQ(e.pressure, c.run.run.pressure[e.step]);
    EXPECT_GE(e.pressure, 17e6);
    EXPECT_LE(e.pressure, 40e6);
    // the run's pressure lies between the two bounds, and so does its force
    EXPECT_GE(e.available_force_actual, e.available_force[0]);
    EXPECT_LE(e.available_force_actual, e.available_force[1]);
  }
  for (double s :
       {r.share[0], r.share[1], r.share_actual, r.power_on_share[0], r.power_on_share[1], r.power_on_share_actual}) {
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, 1.0);
  }
  EXPECT_LE(r.power_on_share[0], r.power_on_share_actual);
  EXPECT_LE(r.power_on_share_actual, r.power_on_share[1]);
}

}  // namespace
}  // namespace hhv::ctl
