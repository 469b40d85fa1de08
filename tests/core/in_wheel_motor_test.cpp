#include "core/in_wheel_motor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using units::rpm_to_rad_per_s;

TEST(InWheelMotor, LimitsAreTable72) {
  const InWheelMotorParams p;
  const ElectricMachine m(in_wheel_motor_data(p));
  const double corner = 80e3 / 1250.0;  // 64 rad/s, 611 rpm
  EXPECT_DOUBLE_EQ(m.max_torque(0.0), 1250.0);
  EXPECT_DOUBLE_EQ(m.max_torque(corner), 1250.0);
  EXPECT_DOUBLE_EQ(m.max_torque(0.5 * corner), 1250.0);
  EXPECT_DOUBLE_EQ(m.min_torque(0.5 * corner), -1250.0);
  EXPECT_NEAR(m.max_torque(rpm_to_rad_per_s(1600.0)) * rpm_to_rad_per_s(1600.0), 80e3, 1e-6);
  EXPECT_NEAR(m.max_torque(rpm_to_rad_per_s(1000.0)) * rpm_to_rad_per_s(1000.0), 80e3, 80e3 * 0.005);  // chord of P/ω
  EXPECT_NEAR(m.power_peak(), 80e3, 1e-6);
  EXPECT_NEAR(m.speed_max(), rpm_to_rad_per_s(1600.0), 1e-12);
  EXPECT_EQ(m.electric_power(rpm_to_rad_per_s(1601.0), 10.0), std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(m.mass(), 36.0);
}

TEST(InWheelMotor, LossIsTheClosedFormOfItsMechanisms) {
  const InWheelMotorParams p;
  const ElectricMachine m(in_wheel_motor_data(p));
  const double k_cu = 6500.0 / (650.0 * 650.0);
  const double w = rpm_to_rad_per_s(800.0), t = 500.0;  // 800 rpm is a node (50 rpm grid), 500 N·m too (25 N·m grid)
  const double x = w / rpm_to_rad_per_s(1600.0);
  const double expected = k_cu * t * t + 2.5 * t + 750.0 * x + 680.0 * x * x + 1.0 * w;
  EXPECT_NEAR(p.loss(w, t), expected, 1e-9);
  EXPECT_NEAR(m.loss_power(w, t), expected, 1e-9);
  EXPECT_NEAR(m.electric_power(w, -t), -t * w + expected, 1e-9);
  // Between nodes the map's linear interpolation stays within a few watts of the closed form.
  const double w2 = rpm_to_rad_per_s(777.0), t2 = 612.0;
  EXPECT_NEAR(m.loss_power(w2, t2), p.loss(w2, t2), 5.0);
}

// Best efficiency over the map, and where.
struct Best {
  double eta = 0, rpm = 0, torque = 0;
};
Best best_efficiency(const ElectricMachine& m) {
  Best b;
  for (double rpm = 10; rpm <= 1600; rpm += 10) {
    const double w = rpm_to_rad_per_s(rpm);
    for (double t = 5; t <= m.max_torque(w); t += 5) {
      const double e = m.efficiency(w, t);
      if (e > b.eta) b = {e, rpm, t};
    }
  }
  return b;
}

TEST(InWheelMotor, PeakEfficiencyIsProteanLike) {
  const auto best = best_efficiency(ElectricMachine(in_wheel_motor_data({})));
  EXPECT_GE(best.eta, 0.91);
  EXPECT_LE(best.eta, 0.935);
  EXPECT_GE(best.rpm, 1200.0);  // high speed, moderate torque
  RecordProperty("peak_efficiency", std::to_string(best.eta));
  RecordProperty("at", std::to_string(best.rpm) + " rpm, " + std::to_string(best.torque) + " N·m");
}

TEST(InWheelMotor, PoorAtLowSpeedAndHighTorqueAgainstTheScaledCentralMotor) {
  HHV_REQUIRE_SHARED_DATA("electric_machines/advisor_MC_PM100_UQM.toml");
  const ElectricMachine iem(in_wheel_motor_data({}));
  const ElectricMachine cem(
      load_advisor_machine(test::shared_data_dir() / "electric_machines" / "advisor_MC_PM100_UQM.toml"), 147e3);
  // The wheel at 200 rpm asking 600 N·m from one IEM; the CEV's CEM drives two wheels through
  // 3.95 at 0.97 (data/vehicles/suv_cev.toml): 1200 N·m at the axle.
  const double w_wheel = rpm_to_rad_per_s(200.0);
  const double eta_iem = iem.efficiency(w_wheel, 600.0);
  const double eta_cem = cem.efficiency(3.95 * w_wheel, 1200.0 / (3.95 * 0.97));
  const double eta_cem_drive = eta_cem * 0.97;  // with its reducer
  EXPECT_LT(eta_iem, eta_cem_drive - 0.1);
  EXPECT_NEAR(eta_iem, 0.64, 0.01);
  RecordProperty("iem_200rpm_600Nm", std::to_string(eta_iem));
  RecordProperty("cem_equivalent", std::to_string(eta_cem));
}

TEST(InWheelMotor, BadParametersNameTheKey) {
  InWheelMotorParams p;
  p.torque_continuous = 1300.0;
  try {
    in_wheel_motor_data(p);
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "iem.torque_continuous_Nm");
    EXPECT_THAT(e.what(), ::testing::HasSubstr("iem.torque_continuous_Nm = 1300 must be <= iem.torque_max_Nm = 1250"));
  }
}

}  // namespace
}  // namespace hhv
