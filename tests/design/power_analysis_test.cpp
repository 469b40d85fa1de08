#include "design/power_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.hpp"

namespace hhv {
namespace {

// 0 → 10 m/s in 10 s, 20 s cruise, 10 → 0 in 5 s, 5 s standing.
DriveCycle trapezoid_cycle() {
  std::vector<double> t, v;
  for (int k = 0; k <= 40; ++k) {
    t.push_back(k);
    v.push_back(k <= 10 ? k : k <= 30 ? 10.0 : k <= 35 ? 10.0 - 2.0 * (k - 30) : 0.0);
  }
  return DriveCycle("trapezoid", t, v);
}

TEST(PowerAnalysis, NetWheelEnergyEqualsRoadLoadWorkOverAClosedCycle) {
  const auto vehicle = load_vehicle("phhv");
  const auto r = analyse_power(vehicle, trapezoid_cycle());
  // Start and end at rest: δ M a v sums to zero step by step (Σ v̄ a Δt = Δ(v²/2) = 0), so traction
  // minus braking energy is exactly the road-load work Σ F_road(v̄) v̄ Δt.
  double road_work = 0.0;
  for (const auto& s : trapezoid_cycle().steps()) {
    road_work += road_load_force(vehicle.vehicle, 7000.0, s.mean_speed_mps) * s.mean_speed_mps * s.dt_s;
  }
  EXPECT_NEAR(r.traction_energy_J - r.braking_energy_J, road_work, 1e-6 * road_work);
  // Braking energy by hand: 5 steps at a = −2, v̄ = 9, 7, 5, 3, 1.
  double braking = 0.0;
  for (double vbar : {9.0, 7.0, 5.0, 3.0, 1.0}) {
    braking -= (r.inertia_factor * 7000.0 * -2.0 + road_load_force(vehicle.vehicle, 7000.0, vbar)) * vbar;
  }
  EXPECT_NEAR(r.braking_energy_J, braking, 1e-6);
  EXPECT_NEAR(r.max_wheel_torque_Nm,
              (r.inertia_factor * 7000.0 + road_load_force(vehicle.vehicle, 7000.0, 9.5)) * 0.439, 1e-9);
}

TEST(PowerAnalysis, HpmTorqueFollowsTheDrivelineRatiosAndEfficiencies) {
  const auto vehicle = load_vehicle("phhv");
  const auto r = analyse_power(vehicle, trapezoid_cycle());
  const double t_wheel = r.wheel_torque_Nm[0];  // accelerating
  EXPECT_NEAR(r.hpm_torque_Nm[0], t_wheel / (4.55 * 0.96) / (2.0 * 0.98), 1e-9);
  const double t_brake = r.wheel_torque_Nm[31];  // braking: the HPM absorbs less than the wheel gives
  EXPECT_NEAR(r.hpm_torque_Nm[31], t_brake * 0.96 / 4.55 * 0.98 / 2.0, 1e-9);
  EXPECT_NEAR(r.hpm_speed_rad_per_s[15], 10.0 / 0.439 * 4.55 * 2.0, 1e-9);
}

TEST(PowerAnalysis, PercentileInterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0), 1.0);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 100), 4.0);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile({}, 50), 0.0);
}

TEST(PowerAnalysis, NedcAtHalfLoadMatchesTheThesisPicture) {
  const auto r = analyse_power(load_vehicle("phhv"), nedc_cycle());
  EXPECT_NEAR(r.distance_m, 10931.0, 0.003 * 10931.0);
  // Fig. 2.6's message: most of the time the power demand is below 100 kW, the torque demand is high
  // in accelerations and decelerations.
  EXPECT_LT(r.share_above_power_threshold, 0.15);
  EXPECT_GT(r.max_wheel_torque_Nm, 3000.0);
  EXPECT_LT(r.min_wheel_torque_Nm, -3000.0);
  EXPECT_GT(r.braking_energy_J, 0.15 * r.traction_energy_J);
}

}  // namespace
}  // namespace hhv
