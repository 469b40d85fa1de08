#include "core/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hhv {
namespace {

TEST(Vehicle, RoadLoadMatchesEquation2_2ByHand) {
  const VehicleParams v;
  // 50 km/h on the flat at 7000 kg: aero ½·1.2255·5.63·0.7·13.889² = 465.8 N, rolling 7000·9.81·0.018 = 1236.1 N.
  const double speed = 50.0 / 3.6;
  const double aero = 0.5 * 1.2255 * 5.63 * 0.7 * speed * speed;
  EXPECT_NEAR(aero, 465.83, 0.01);
  EXPECT_NEAR(road_load_force(v, 7000.0, speed), aero + 1236.06, 0.01);
  EXPECT_DOUBLE_EQ(road_load_force(v, 7000.0, 0.0), 0.0);  // standstill: brakes hold, no rolling loss
  // 2 % grade adds M g sin φ and scales rolling resistance by cos φ.
  const double phi = std::atan(0.02);
  EXPECT_NEAR(road_load_force(v, 7000.0, speed, phi) - road_load_force(v, 7000.0, speed),
              7000 * 9.81 * (std::sin(phi) + 0.018 * (std::cos(phi) - 1.0)), 1e-9);
}

TEST(Vehicle, InertiaFactorFollowsGearAndClutchStates) {
  const VehicleParams v;
  const DrivelineParams d;
  const double first = rotational_inertia_factor(v, d, 7000.0, 0, true, 2.0);
  const double fifth = rotational_inertia_factor(v, d, 7000.0, 4, true, 2.0);
  // Hand computation with Table 4.4 inertias: wheels 39, driveshaft group (0.4959 + 0.2203 + 0.126·4)·4.55²,
  // engine group (0.7927 + 0.03 + 0.03567)·6.62²·4.55², over 7000·0.439².
  const double i_f2 = 4.55 * 4.55;
  const double j1 = 39.0 + (0.4959 + 0.2203 + 0.126 * 4) * i_f2 + (0.7927 + 0.03 + 0.03567) * 6.62 * 6.62 * i_f2;
  EXPECT_NEAR(first, 1.0 + j1 / (7000.0 * 0.439 * 0.439), 1e-12);
  EXPECT_NEAR(first, 1.63, 0.01);
  EXPECT_NEAR(fifth, 1.06, 0.01);
  EXPECT_LT(rotational_inertia_factor(v, d, 7000.0, 0, false, 2.0), first);  // engine declutched
  EXPECT_LT(rotational_inertia_factor(v, d, 7000.0, 4, true, 0.0), fifth);   // HPM declutched
  EXPECT_GT(rotational_inertia_factor(v, d, 3300.0, 0, true, 2.0), first);   // lighter truck
}

TEST(Vehicle, EfficiencyConventionIsSymmetricAndInverts) {
  EXPECT_DOUBLE_EQ(machine_to_wheel_torque(100.0, 10.0, 0.9), 900.0);
  EXPECT_DOUBLE_EQ(machine_to_wheel_torque(-100.0, 10.0, 0.9), -1000.0 / 0.9);
  for (double t : {-250.0, -1.0, 0.0, 3.0, 400.0}) {
    EXPECT_NEAR(wheel_to_machine_torque(machine_to_wheel_torque(t, 30.121, 0.9216), 30.121, 0.9216), t, 1e-12);
  }
}

TEST(Vehicle, SlippingClutchTorqueIsEquation2_18) {
  const ClutchParams c;
  EXPECT_DOUBLE_EQ(clutch_friction_torque(c, 10000.0, 5.0), 10000.0 * 2 * 0.3 * 0.14);
  EXPECT_DOUBLE_EQ(clutch_friction_torque(c, 10000.0, -5.0), -10000.0 * 2 * 0.3 * 0.14);
  EXPECT_DOUBLE_EQ(clutch_friction_torque(c, 10000.0, 0.0), 0.0);
}

}  // namespace
}  // namespace hhv
