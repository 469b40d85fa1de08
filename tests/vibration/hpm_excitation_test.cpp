// HPM excitation (eq 4.19–4.21): geometry, mean torque against Δp D / 2π, piston orders, timing.
#include "vibration/hpm_excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "vibration/spectrum.hpp"

namespace hhv::vibration {
namespace {

constexpr double kPi = std::numbers::pi;

HpmExcitationParams coarse() {
  HpmExcitationParams p = HpmExcitationParams::from_hpm(HpmParams{});
  p.step = 0.05 * kPi / 180.0;
  return p;
}

TEST(HpmExcitation, GeometryGivesTheDisplacementOfTable22) {
  const HpmExcitationParams p = HpmExcitationParams::from_hpm(HpmParams{});
  EXPECT_EQ(p.pistons, 9);
  EXPECT_NEAR(2.0 * p.pistons * p.piston_area() * p.pitch_radius() * std::tan(p.max_swash_angle), 107e-6, 1e-12);
  EXPECT_NEAR(p.pitch_radius(), 0.0430, 0.0005);
  EXPECT_EQ(p.samples_per_revolution() % p.pistons, 0);
}

TEST(HpmExcitation, ValvePlatePortsNeverOverlapAndSealAtTheDeadCentres) {
  const HpmExcitationParams p = HpmExcitationParams::from_hpm(HpmParams{});
  for (int d = 0; d < 3600; ++d) {
    const double phi = d * 0.1 * kPi / 180.0;
    const double a = p.port_a(phi), b = p.port_b(phi);
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, 1.0);
    EXPECT_TRUE(a == 0.0 || b == 0.0) << d * 0.1 << " deg";
  }
  EXPECT_EQ(p.port_a(0.0), 0.0);
  EXPECT_EQ(p.port_b(kPi), 0.0);
  EXPECT_EQ(p.port_a(kPi / 2), 1.0);
  EXPECT_EQ(p.port_b(3 * kPi / 2), 1.0);
}

// The mean of eq (4.21) is the ideal torque Δp x D / 2π less the throttling and compression losses
// of the port transitions (a few tenths of a percent here), motor positive, pump negative.
TEST(HpmExcitation, MeanTorqueIsDeltaPTimesDisplacementOverTwoPi) {
  const HpmExcitationParams p = coarse();
  for (auto op : {HpmOperation::Motor, HpmOperation::Pump}) {
    for (double x : {1.0, 0.5}) {
      HpmOperatingPoint o;
      o.speed = 900 * kPi / 30;
      o.high_pressure = 30e6;
      o.low_pressure = 1e6;
      o.displacement_fraction = x;
      o.operation = op;
      const HpmTorque t = hpm_torque(p, o);
      const OrderSpectrum s = order_spectrum(t.torque, 1.0);
      const double ideal = 29e6 * x * 107e-6 / (2 * kPi);
      EXPECT_NEAR(t.ideal_torque, op == HpmOperation::Motor ? ideal : -ideal, 1e-9);
      EXPECT_NEAR(s.mean, t.ideal_torque, 0.02 * ideal) << x;
      // A motor delivers a little less than ideal, a pump absorbs a little more.
      if (op == HpmOperation::Motor) {
        EXPECT_LT(s.mean, ideal);
      } else {
        EXPECT_LT(s.mean, -ideal + 0.02 * ideal);
      }
    }
  }
}

// Nine identical pistons 40° apart: only multiples of order 9 survive; the largest is order 18
// (an odd z gives 2z pulses per revolution), 18 × 241.7 rpm / 60 = 72.5 Hz at engine idle in 1st
// gear (thesis §4.5.3); its size is of the order of the kinematic 2/(4z² − 1) = 0.62 %.
TEST(HpmExcitation, NinePistonsExciteMultiplesOfOrderNineAndMostlyEighteen) {
  HpmOperatingPoint o;
  o.speed = 241.7 * kPi / 30;
  const HpmTorque t = hpm_torque(coarse(), o);
  const OrderSpectrum s = order_spectrum(t.torque, 1.0);
  for (std::size_t k = 0; k < 80; ++k) {
    if ((k + 1) % 9 != 0) {
      EXPECT_LT(s.amplitudes[k], 1e-9 * s.mean) << "order " << k + 1;
    }
  }
  EXPECT_DOUBLE_EQ(s.orders[s.largest()], 18.0);
  EXPECT_NEAR(18.0 * 241.7 / 60.0, 72.5, 0.01);
  EXPECT_GT(s.max_harmonic_ratio(), 2.0 / (4.0 * 81 - 1));  // compressibility adds to the kinematic ripple
  EXPECT_LT(s.max_harmonic_ratio(), 0.03);
}

// Away from the transitions the cylinder sits at its port's pressure.
TEST(HpmExcitation, CylinderPressureFollowsThePortItIsConnectedTo) {
  HpmOperatingPoint o;
  o.speed = 1500 * kPi / 30;
  o.high_pressure = 20e6;
  o.low_pressure = 1e6;
  const HpmTorque t = hpm_torque(coarse(), o);
  const std::size_t n = t.pressure.size();
  EXPECT_NEAR(t.pressure[n / 4], 1e6, 0.05e6);      // φ = 90°: motor exhausts to low pressure
  EXPECT_NEAR(t.pressure[3 * n / 4], 20e6, 0.2e6);  // φ = 270°: high-pressure inlet
}

TEST(HpmExcitation, RejectsBadOperatingPoints) {
  const HpmExcitationParams p = coarse();
  HpmOperatingPoint o;
  o.speed = 0.0;
  EXPECT_THROW(hpm_torque(p, o), InputError);
  o.speed = 100.0;
  o.high_pressure = 0.5e6;  // below the low side
  EXPECT_THROW(hpm_torque(p, o), InputError);
  o.high_pressure = 30e6;
  o.displacement_fraction = 1.5;
  EXPECT_THROW(hpm_torque(p, o), InputError);
}

}  // namespace
}  // namespace hhv::vibration
