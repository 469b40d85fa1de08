// Response over speed (vibration/speed_response.hpp): the default ranges of eq (4.27), the resonance
// of a two-inertia shaft against its closed form, and results independent of the thread count.
#include "vibration/speed_response.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "vibration/modal.hpp"

namespace hhv::vibration {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

const VehicleConfig& phhv() {
  static const VehicleConfig v = load_vehicle("phhv");
  return v;
}

Network phhv6(const std::string& mode, int gear) {
  Network n = load_driveline("phhv6");
  apply_mode(n, mode);
  set_gear(n, gear);
  return n;
}

System connected_part(const Network& n) {
  AssembleOptions o;
  o.keep_part_with = n.vehicle_node;
  return assemble(n, o);
}

// The HPM rotor (J_h) on a shaft (k, c) to a vehicle body of J_v = m r².
constexpr double kJh = 0.1, kMass = 10.0, kRadius = 0.1, kJv = kMass * kRadius * kRadius;
Network hpm_on_a_shaft(double k, double c) {
  return parse_network(
      "name = \"hpm-shaft\"\nvehicle_node = \"vehicle\"\n"
      "[[inertia]]\nname = \"hpm\"\ninertia_kg_m2 = " +
          std::to_string(kJh) +
          "\n"
          "[[inertia]]\nname = \"vehicle\"\nmass_kg = " +
          std::to_string(kMass) + "\nradius_m = " + std::to_string(kRadius) +
          "\n"
          "[[shaft]]\nname = \"s\"\nfrom = \"hpm\"\nto = \"vehicle\"\nstiffness_Nm_per_rad = " +
          std::to_string(k) + "\ndamping_Nms_per_rad = " + std::to_string(c) + "\n",
      "hpm-shaft");
}

TEST(DefaultSpeedRange, EngineExcitationSpansIdleToMaxSpeed) {
  const Network n = phhv6("hybrid", 1);
  const SpeedRange r = default_speed_range(connected_part(n), ExcitationSource::Engine, phhv());
  EXPECT_NEAR(r.min_rpm, 800.0, 1e-9);
  EXPECT_NEAR(r.max_rpm, 2600.0, 1e-9);
}

// Hybrid driving: n_h = n_e i_h / i_g (eq 4.27), i_h = 2, i_g = 6.62 in 1st gear: 241.7 rpm at idle.
TEST(DefaultSpeedRange, HpmExcitationInHybridDrivingIsTheEngineRangeReflected) {
  const SpeedRange first = default_speed_range(connected_part(phhv6("hybrid", 1)), ExcitationSource::Hpm, phhv());
  EXPECT_NEAR(first.min_rpm, 800.0 * 2.0 / 6.62, 1e-9);
  EXPECT_NEAR(first.max_rpm, 2600.0 * 2.0 / 6.62, 1e-9);
  // 5th gear (1.0): 1600 .. 5200 rpm, capped at the HPM's 3550 rpm.
  const SpeedRange fifth = default_speed_range(connected_part(phhv6("hybrid", 5)), ExcitationSource::Hpm, phhv());
  EXPECT_NEAR(fifth.min_rpm, 1600.0, 1e-9);
  EXPECT_NEAR(fifth.max_rpm, 3550.0, 1e-9);
}

TEST(DefaultSpeedRange, HpmDrivingSpansTenRpmToTheHpmMaximum) {
  const SpeedRange r = default_speed_range(connected_part(phhv6("hpm", 1)), ExcitationSource::Hpm, phhv());
  EXPECT_EQ(r.min_rpm, 10.0);
  EXPECT_NEAR(r.max_rpm, 3550.0, 1e-9);
}

// The HPM torque's largest harmonic is order 18, so the response peaks where 18 n / 60 is the
// shaft's natural frequency f = √(k (J_h + J_v) / (J_h J_v)) / 2π, here 30 Hz at n = 100 rpm
// (ζ = 0.02 moves the peak by ~ζ², far below the 0.1 % grid step; no other order resonates in range).
TEST(SpeedResponse, TwoInertiaShaftResonatesAtItsNaturalFrequencyOverTheOrder) {
  const double f = 30.0, w = 2.0 * kPi * f, mu = kJh * kJv / (kJh + kJv);
  const double k = w * w * mu, c = 2.0 * 0.02 * std::sqrt(k * mu);
  const Network n = hpm_on_a_shaft(k, c);
  const System sys = assemble(n);
  SpeedSweepOptions o;
  o.source = ExcitationSource::Hpm;
  o.speed_min_rpm = 95.0;
  o.speed_max_rpm = 106.0;
  o.points = 101;
  const SpeedResponse r = speed_response(n, sys, phhv(), o);
  ASSERT_EQ(r.speeds(), 101u);
  EXPECT_EQ(r.speeds_rpm.front(), 95.0);
  EXPECT_EQ(r.speeds_rpm.back(), 106.0);
  EXPECT_EQ(r.max_order, 72.0);
  const double resonance_rpm = 60.0 * f / 18.0;
  for (std::size_t d = 0; d < 2; ++d) EXPECT_NEAR(r.speeds_rpm[r.peak_index(d)] / resonance_rpm, 1.0, 2e-3) << d;
  // A plain shaft: the vehicle node turns at the HPM speed, v = ω r.
  for (std::size_t i = 0; i < r.speeds(); i += 25)
    EXPECT_NEAR(r.vehicle_speed_km_per_h[i], r.speeds_rpm[i] * kPi / 30.0 * kRadius * 3.6, 1e-12);
}

TEST(SpeedResponse, ResultsDoNotDependOnTheThreadCount) {
  const Network n = phhv6("hybrid", 2);
  const System sys = connected_part(n);
  SpeedSweepOptions o;
  o.source = ExcitationSource::Engine;
  o.points = 12;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const SpeedResponse one = speed_response(n, sys, phhv(), o);
  omp_set_num_threads(3);
  const SpeedResponse three = speed_response(n, sys, phhv(), o);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.amplitude, three.amplitude);
  EXPECT_EQ(one.excitation_max_harmonic_ratio, three.excitation_max_harmonic_ratio);
  EXPECT_EQ(one.vehicle_speed_km_per_h, three.vehicle_speed_km_per_h);
}

TEST(SpeedResponse, BadOptionsNameTheOptionAndTheFirstBadSpeedIsReported) {
  const Network n = phhv6("hybrid", 1);
  const System sys = connected_part(n);
  const auto key_of = [&](const SpeedSweepOptions& o) {
    try {
      speed_response(n, sys, phhv(), o);
    } catch (const ParameterError& e) {
      return e.key();
    }
    return std::string("(none)");
  };
  SpeedSweepOptions o;
  o.points = 1;
  EXPECT_EQ(key_of(o), "points");
  o = {};
  o.speed_min_rpm = 2000.0;
  o.speed_max_rpm = 1000.0;
  EXPECT_EQ(key_of(o), "speed_max_rpm");
  o = {};
  o.max_order = 0.0;
  EXPECT_EQ(key_of(o), "max_order");
  // Below idle from 700 rpm: every speed under 800 rpm fails, the lowest is named.
  o = {};
  o.speed_min_rpm = 700.0;
  o.points = 8;
  try {
    speed_response(n, sys, phhv(), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("engine speed 700 rpm"));
  }
}

}  // namespace
}  // namespace hhv::vibration
