// Shift schedules (controllers/shift_schedule.hpp, thesis §3.3.3): hysteresis against hunting,
// the economic (Fig. 3.6) and dynamic (eq 3.16, Fig. 3.7) constructions checked against the engine
// map directly, extraction from a gear distribution (Fig. 3.8–3.9), CSV round trip.
#include "controllers/shift_schedule.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "controllers/rule_based.hpp"
#include "controllers/run_evaluation.hpp"
#include "controllers/simulator.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"
#include "core/vehicle_config.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::ctl {
namespace {

struct Fixture {
  VehicleConfig v = load_vehicle("phhv", {}, HHV_SOURCE_DIR "/data");
  VehiclePlant plant{v, ece15_cycle()};
};

double kmh(double v) { return units::mps_to_kmh(v); }

TEST(ShiftSchedule, NoHuntingOnASlowRampWithRipple) {
  Fixture f;
  for (const ShiftSchedule& s : {economic_schedule(f.plant), dynamic_schedule(f.plant)}) {
    for (double pedal : {0.05, 0.3, 0.8}) {
      int g = 1, shifts = 0, prev = 1;
      // 0 → 100 km/h in 0.01 km/h steps with a ±1 km/h ripple (below the 3 km/h hysteresis)
      for (int i = 0; i <= 10000; ++i) {
        const double v = units::kmh_to_mps(0.01 * i + 1.0 * std::sin(0.05 * i));
        g = s.next_gear(g, std::max(v, 0.0), pedal);
        EXPECT_GE(g, prev) << s.name() << " pedal " << pedal << " at " << 0.01 * i << " km/h";
        shifts += g != prev;
        prev = g;
      }
      EXPECT_EQ(shifts, g - 1) << s.name() << " " << pedal;
      EXPECT_GE(g, 5) << s.name();
    }
    for (std::size_t i = 0; i < s.up().size(); ++i)
      for (std::size_t j = 0; j < s.pedal().size(); ++j)
        EXPECT_GE(s.up()[i][j] - s.down()[i][j], units::kmh_to_mps(3.0) - 1e-9) << s.name() << " " << i << " " << j;
  }
}

TEST(ShiftSchedule, SimulatorOnASlowSpeedRampShiftsOnlyUp) {
  Fixture f;
  std::vector<double> t, v;
  for (int i = 0; i <= 900; ++i) {  // 0 → 90 km/h at 0.1 km/h per second
    t.push_back(i);
    v.push_back(units::kmh_to_mps(0.1 * i));
  }
  const DriveCycle ramp("ramp", t, v);
  for (const char* name : {"original", "phhv"}) {
    const VehicleConfig cfg = load_vehicle(name, {}, HHV_SOURCE_DIR "/data");
    const VehiclePlant plant(cfg, ramp);
    RuleBasedStrategy s(economic_schedule(plant));
    const ctl::Run r = simulate(plant, s);
    int top = 1;
    for (std::size_t k = 1; k < r.points.size(); ++k) {
      EXPECT_GE(r.points[k].gear, r.points[k - 1].gear) << name << " step " << k;
      top = std::max(top, r.points[k].gear);
    }
    EXPECT_EQ(evaluate_run(plant, r).shift_count, top - 1) << name;
    EXPECT_EQ(top, 6) << name;
  }
}

TEST(ShiftSchedule, EconomicUpshiftIsWhereTheHigherGearBurnsLess) {
  Fixture f;
  const ShiftSchedule s = economic_schedule(f.plant);
  const auto& dl = f.v.driveline;
  const EngineModel& e = f.plant.engine();
  const auto fuel = [&](int g, double v, double force) {
    const double w = v / f.v.vehicle.wheel_radius * dl.final_drive_ratio * dl.gear_ratios[g - 1];
    const double t =
        force * f.v.vehicle.wheel_radius /
        (dl.gear_ratios[g - 1] * dl.final_drive_ratio * dl.gear_efficiencies[g - 1] * dl.final_drive_efficiency);
    if (w < e.idle_speed() || w > e.max_speed() || t > e.max_torque(w)) return kInf;
    return e.fuel_rate(w, t);
  };
  int interior = 0;
  for (std::size_t i = 0; i + 1 < s.gears(); ++i) {
    const int g = static_cast<int>(i) + 1;
    for (std::size_t j = 1; j < s.pedal().size(); ++j) {
      const double a = s.pedal()[j], vu = s.up()[i][j];
      const double lo_limit = units::kmh_to_mps(3.0) +
                              e.idle_speed() * f.v.vehicle.wheel_radius / (dl.final_drive_ratio * dl.gear_ratios[g]);
      if (vu <= lo_limit + 1e-9 ||
          vu >= 0.97 * e.max_speed() * f.v.vehicle.wheel_radius / (dl.final_drive_ratio * dl.gear_ratios[g - 1]))
        continue;  // held at a drivability limit, not at the fuel crossing
      ++interior;
      const double just_above = vu + 0.1 / 3.6, just_below = vu - 0.1 / 3.6;
      if (fuel(g, just_below, a * f.plant.envelope_force(just_below)) == kInf) continue;  // g cannot: forced
      EXPECT_LE(fuel(g + 1, just_above, a * f.plant.envelope_force(just_above)),
                fuel(g, just_above, a * f.plant.envelope_force(just_above)))
          << "pair " << g << " pedal " << a << " at " << kmh(vu);
      EXPECT_GT(fuel(g + 1, just_below, a * f.plant.envelope_force(just_below)),
                fuel(g, just_below, a * f.plant.envelope_force(just_below)))
          << "pair " << g << " pedal " << a << " at " << kmh(vu);
    }
  }
  EXPECT_GT(interior, 3);
}

TEST(ShiftSchedule, DynamicUpshiftIsWhereTheHigherGearAcceleratesMore) {
  // Eq (3.16) at full throttle. The thesis's engine made 1st gear always the faster one (shift at
  // top speed); this project's engine loses torque between rated (2300 rpm) and governor speed
  // (2600 rpm), so the curves cross just below the lower gear's top speed.
  Fixture f;
  const ShiftSchedule s = dynamic_schedule(f.plant);
  const auto& dl = f.v.driveline;
  const EngineModel& e = f.plant.engine();
  const auto accel = [&](int g, double v) {
    const double w = v / f.v.vehicle.wheel_radius * dl.final_drive_ratio * dl.gear_ratios[g - 1];
    if (w > e.max_speed()) return -kInf;
    const double fw = e.max_torque(std::max(w, e.idle_speed())) * dl.gear_ratios[g - 1] * dl.final_drive_ratio *
                      dl.gear_efficiencies[g - 1] * dl.final_drive_efficiency / f.v.vehicle.wheel_radius;
    const double delta = rotational_inertia_factor(f.v.vehicle, dl, f.v.vehicle.mass, g - 1, true, f.v.hpm.gear_ratio);
    return (fw - road_load_force(f.v.vehicle, f.v.vehicle.mass, v)) / (delta * f.v.vehicle.mass);
  };
  for (std::size_t i = 0; i + 1 < s.gears(); ++i) {
    const int g = static_cast<int>(i) + 1;
    const double vu = s.up_speed(i, 1.0);
    const double vmax = e.max_speed() * f.v.vehicle.wheel_radius / (dl.final_drive_ratio * dl.gear_ratios[i]);
    EXPECT_GT(vu, 0.8 * vmax) << g;  // the lower gear is used up to near its top speed
    EXPECT_GT(accel(g, vu - 0.2 / 3.6), accel(g + 1, vu - 0.2 / 3.6)) << g << " at " << kmh(vu);
    EXPECT_GE(accel(g + 1, vu + 0.2 / 3.6), accel(g, vu + 0.2 / 3.6)) << g << " at " << kmh(vu);
  }
  const ShiftSchedule eco = economic_schedule(f.plant);
  for (std::size_t i = 0; i + 1 < s.gears(); ++i)  // at light pedal the dynamic schedule holds gears longer
    EXPECT_GT(s.up_speed(i, 0.1), eco.up_speed(i, 0.1)) << i;
}

TEST(ShiftSchedule, ExtractedFromAGearDistributionRecoversItsBoundaries) {
  Fixture f;
  // synthetic "DP" distribution: gear 1 below 10 km/h, 2 up to 17, 3 up to 28, 4 up to 42, 5 up
  // to 60, then 6 (at low pedal); at pedal ≥ 0.5 every boundary 2 km/h later
  std::vector<GearSample> s;
  const double b[] = {10, 17, 28, 42, 60};  // inside each pair's idle/top-speed limits
  for (double pedal : {0.05, 0.1, 0.2, 0.6, 0.7}) {
    for (double v = 1; v < 90; v += 0.5) {
      int g = 1;
      for (double x : b) g += v > x + (pedal >= 0.5 ? 2 : 0);
      s.push_back({units::kmh_to_mps(v), pedal, 1.0, g, {}});
    }
  }
  const ShiftSchedule sch = schedule_from_samples(f.plant, s);
  EXPECT_EQ(sch.name(), "dp");
  for (std::size_t i = 0; i < 5; ++i) {
    // pedal 0.1 (bin with data): boundary ± half the 3 km/h hysteresis (sample spacing 0.5)
    EXPECT_NEAR(kmh(sch.up_speed(i, 0.1)), b[i] + 1.5, 0.3) << i;
    EXPECT_NEAR(kmh(sch.down_speed(i, 0.1)), b[i] - 1.5, 0.3) << i;
    EXPECT_NEAR(kmh(sch.up_speed(i, 0.6)), b[i] + 2 + 1.5, 0.3) << i;
    EXPECT_GE(sch.up_speed(i, 0.9), sch.up_speed(i, 0.6));  // held beyond the data, never lower
  }
}

TEST(ShiftSchedule, CsvRoundTripAndBadFiles) {
  Fixture f;
  const ShiftSchedule s = economic_schedule(f.plant);
  test::TempDir dir;
  const auto file = dir.path() / "eco.csv";
  s.write_csv(file);
  const ShiftSchedule r = ShiftSchedule::read_csv(file);
  ASSERT_EQ(r.gears(), s.gears());
  for (std::size_t i = 0; i + 1 < s.gears(); ++i)
    for (std::size_t j = 0; j < s.pedal().size(); ++j) {
      EXPECT_NEAR(r.up()[i][j], s.up()[i][j], 1e-8);
      EXPECT_NEAR(r.down()[i][j], s.down()[i][j], 1e-8);
    }
  const auto bad = dir.write("bad.csv", "pedal,up_1_2_kmh,down_2_1_kmh\n0,10,12\n1,20,15\n");
  try {
    ShiftSchedule::read_csv(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("down_2_1_kmh must not exceed up_1_2_kmh"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ShiftSchedule::read_csv(dir.write("none.csv", "pedal,x\n0,1\n")), InputError);
}

}  // namespace
}  // namespace hhv::ctl
