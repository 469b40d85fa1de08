// A vehicle's engine and HPM excitation (vibration/excitation.hpp) against the invariants of the
// torque models it wraps: the mean engine torque is the indicated torque the heat release was solved
// for, the HPM's is its ideal torque ± its losses, and the options reach the models.
#include "vibration/excitation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.hpp"

namespace hhv::vibration {
namespace {

using ::testing::HasSubstr;

const VehicleConfig& phhv() {
  static const VehicleConfig v = load_vehicle("phhv");
  return v;
}

double mean(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

// Over a whole cycle the reciprocating masses' torque averages to zero (their kinetic energy is
// periodic), so the mean torque is the indicated torque: brake + friction at the chosen load.
TEST(Excitation, EngineMeanTorqueIsBrakePlusFrictionAtTheLoad) {
  for (const double load : {1.0, 0.4}) {
    ExcitationOptions o;
    o.engine_load = load;
    const ExcitationSignal s = compute_excitation(ExcitationSource::Engine, 1500.0, phhv(), o);
    const double indicated = s.brake_torque + s.friction_torque;
    EXPECT_NEAR(s.spectrum.mean, indicated, 1e-9 * indicated) << load;
    EXPECT_NEAR(mean(s.inertia_torque), 0.0, 1e-9 * indicated) << load;
    EXPECT_EQ(s.revolutions_per_period, 2.0);
    EXPECT_DOUBLE_EQ(s.spectrum.orders.front(), 0.5);  // a four-stroke cycle is two revolutions
  }
  const ExcitationSignal full = compute_excitation(ExcitationSource::Engine, 1500.0, phhv());
  ExcitationOptions part;
  part.engine_load = 0.4;
  EXPECT_NEAR(compute_excitation(ExcitationSource::Engine, 1500.0, phhv(), part).brake_torque, 0.4 * full.brake_torque,
              1e-12 * full.brake_torque);
}

// A four-cylinder engine fires twice per revolution: the orders below cancel between cylinders.
// Nine pistons pulse 18 times per revolution (the largest order), and order 9 (one pulse per
// piston, a quarter of order 18 at 900 rpm) is well above the 1e-3 threshold.
TEST(Excitation, LowestOrdersAreTheFiringAndPistonOrders) {
  const ExcitationSignal engine = compute_excitation(ExcitationSource::Engine, 900.0, phhv());
  EXPECT_DOUBLE_EQ(lowest_order(engine.spectrum), 2.0);
  const ExcitationSignal hpm = compute_excitation(ExcitationSource::Hpm, 900.0, phhv());
  EXPECT_DOUBLE_EQ(lowest_order(hpm.spectrum), 9.0);
  EXPECT_DOUBLE_EQ(hpm.spectrum.orders[hpm.spectrum.largest()], 18.0);
}

TEST(Excitation, HpmMotorAndPumpTorquesHaveTheIdealTorquesSign) {
  ExcitationOptions o;
  o.hpm_high_pressure = 25e6;
  o.hpm_low_pressure = 2e6;
  o.hpm_displacement_fraction = 0.5;
  const double ideal = (25e6 - 2e6) * 0.5 * phhv().hpm.displacement / (2.0 * std::numbers::pi);
  const ExcitationSignal motor = compute_excitation(ExcitationSource::Hpm, 900.0, phhv(), o);
  o.hpm_operation = HpmOperation::Pump;
  const ExcitationSignal pump = compute_excitation(ExcitationSource::Hpm, 900.0, phhv(), o);
  EXPECT_NEAR(motor.ideal_torque, ideal, 1e-9 * ideal);
  EXPECT_NEAR(pump.ideal_torque, -ideal, 1e-9 * ideal);
  EXPECT_NEAR(motor.spectrum.mean, ideal, 0.05 * ideal);
  EXPECT_NEAR(pump.spectrum.mean, -ideal, 0.05 * ideal);
}

TEST(Excitation, HpmStepSetsTheSamplesPerRevolution) {
  const ExcitationSignal fine = compute_excitation(ExcitationSource::Hpm, 900.0, phhv());
  ExcitationOptions o;
  o.hpm_step = 0.05 * std::numbers::pi / 180.0;
  const ExcitationSignal coarse = compute_excitation(ExcitationSource::Hpm, 900.0, phhv(), o);
  EXPECT_EQ(fine.torque.size(), 36000u);  // 0.01°
  EXPECT_EQ(coarse.torque.size(), 7200u);
  EXPECT_NEAR(coarse.spectrum.mean, fine.spectrum.mean, 1e-3 * fine.spectrum.mean);
}

TEST(Excitation, SourceNamesRoundTripAndDefaultOrders) {
  for (const auto s : {ExcitationSource::Engine, ExcitationSource::Hpm})
    EXPECT_EQ(parse_excitation_source(source_name(s)), s);
  EXPECT_EQ(default_max_order(ExcitationSource::Engine), 12.0);
  EXPECT_EQ(default_max_order(ExcitationSource::Hpm), 72.0);
}

TEST(Excitation, BadInputNamesTheOption) {
  try {
    compute_excitation(ExcitationSource::Hpm, -5.0, phhv());
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "speed_rpm");
    EXPECT_THAT(e.what(), HasSubstr("speed_rpm = -5 must be > 0"));
  }
  try {
    parse_excitation_source("turbine");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "source");
    EXPECT_THAT(e.what(), HasSubstr("'turbine' (valid: engine, hpm)"));
  }
  try {
    compute_excitation(ExcitationSource::Hpm, 900.0, load_vehicle("original"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("has no HPM"));
  }
}

}  // namespace
}  // namespace hhv::vibration
