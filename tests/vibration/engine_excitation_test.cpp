// Engine excitation (eq 4.17–4.18): pressure cycle against closed forms, mean torque against the
// indicated work, inertia-torque orders, and the idle excitation frequency.
#include "vibration/engine_excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/vehicle_config.hpp"
#include "vibration/spectrum.hpp"

namespace hhv::vibration {
namespace {

constexpr double kPi = std::numbers::pi;
double rpm(double n) { return n * kPi / 30.0; }

EngineExcitationParams project_engine() { return EngineExcitationParams::from_engine(load_vehicle("phhv").engine); }

TEST(EngineExcitation, GeometryIsTheProjectEngine) {
  const EngineExcitationParams p = project_engine();
  EXPECT_EQ(p.cylinders, 4);
  EXPECT_NEAR(p.swept_volume() * p.cylinders, 5.20e-3, 0.01e-3);  // 112 x 132 mm, 4 cylinders
  EXPECT_DOUBLE_EQ(p.compression_ratio, 17.5);
}

// Motored (Q = 0): polytropic compression to p_int r^γ at TDC and back to p_int at BDC
// (reversible), so the only work is the gas-exchange loop (p_int − p_exh) V_d.
TEST(EngineExcitation, MotoredCycleIsPolytropicAndReversible) {
  const EngineExcitationParams p = project_engine();
  const std::vector<double> pr = cylinder_pressure(p, 0.0);
  const int n = p.samples_per_cycle;
  EXPECT_NEAR(pr[static_cast<std::size_t>(n / 2)], p.intake_pressure * std::pow(p.compression_ratio, p.gamma),
              1e-6 * pr[static_cast<std::size_t>(n / 2)]);
  EXPECT_NEAR(pr[static_cast<std::size_t>(3 * n / 4)], p.intake_pressure, 1e-6 * p.intake_pressure);
  const EngineTorque t = engine_torque_for_heat(p, rpm(900), 0.0);
  const OrderSpectrum s = order_spectrum(t.gas_torque, 2.0);
  const double pumping = (p.intake_pressure - p.exhaust_pressure) * p.swept_volume();
  EXPECT_NEAR(s.mean, p.cylinders * pumping / (4.0 * kPi), 1e-3);
}

// Fired: ∮ T dζ from eq (4.17) is ∮ p dV, so the mean torque is cylinders × W / 4π with W the
// closed form of the cycle integral (first law over the closed part plus the pumping loop).
TEST(EngineExcitation, MeanTorqueIsTheIndicatedWorkOfThePressureCycle) {
  const EngineExcitationParams p = project_engine();
  for (double q : {800.0, 3000.0, 5000.0}) {
    const EngineTorque t = engine_torque_for_heat(p, rpm(1500), q);
    const double expected = p.cylinders * t.indicated_work / (4.0 * kPi);
    const OrderSpectrum s = order_spectrum(t.torque, 2.0);
    EXPECT_NEAR(s.mean, expected, 1e-5 * expected) << q;
    // Indicated efficiency of a real-looking cycle: between 35 % and the air-standard Otto limit.
    const double eta = t.indicated_work / q;
    EXPECT_GT(eta, 0.35) << q;
    EXPECT_LT(eta, 1.0 - std::pow(p.compression_ratio, 1.0 - p.gamma)) << q;
  }
}

// Four cylinders 180° apart: the inertia torque of eq (4.18) keeps only its sin 2ζ and sin 4ζ terms,
// 4 × ½ m r² ω² at order 2 and 4 × λ²/4 m r² ω² at order 4, and has zero mean.
TEST(EngineExcitation, InertiaTorqueOfFourCylindersHasOrdersTwoAndFourOnly) {
  const EngineExcitationParams p = project_engine();
  const double w = rpm(2000), r = p.crank_radius(), lam = r / p.conrod_length;
  const EngineTorque t = engine_torque_for_heat(p, w, 1000.0);
  const OrderSpectrum s = order_spectrum(t.inertia_torque, 2.0);
  const double base = p.reciprocating_mass * r * r * w * w;
  EXPECT_NEAR(s.mean, 0.0, 1e-9 * base);
  EXPECT_NEAR(s.amplitudes[3], 2.0 * base, 1e-9 * base);        // order 2
  EXPECT_NEAR(s.amplitudes[7], lam * lam * base, 1e-9 * base);  // order 4
  for (std::size_t k = 0; k < 12; ++k) {
    if (k != 3 && k != 7) {
      EXPECT_LT(s.amplitudes[k], 1e-9 * base) << "order " << s.orders[k];
    }
  }
}

// The gas torque of four equal cylinders repeats every 180°: orders 0.5, 1, 1.5 cancel, so the
// lowest excitation is order 2 — 2 × 800/60 = 26.7 Hz at idle, the thesis's figure (§4.5.3).
TEST(EngineExcitation, LowestOrderIsTwoAndGivesTheThesisIdleFrequency) {
  const VehicleConfig v = load_vehicle("phhv");
  const EngineModel engine(v.engine);
  const EngineTorque t = engine_torque(project_engine(), engine, v.engine, v.engine.idle_speed, 1.0);
  const OrderSpectrum s = order_spectrum(t.torque, 2.0);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_LT(s.amplitudes[k], 1e-9 * s.amplitudes[3]);
  EXPECT_DOUBLE_EQ(s.orders[s.largest()], 2.0);
  EXPECT_NEAR(s.orders[s.largest()] * v.engine.idle_speed / (2.0 * kPi), 26.67, 0.01);
}

// The heat release is solved so that the mean torque is the map's brake torque plus its friction.
TEST(EngineExcitation, LoadSetsTheMeanTorqueFromTheEngineMap) {
  const VehicleConfig v = load_vehicle("phhv");
  const EngineModel engine(v.engine);
  const EngineExcitationParams p = project_engine();
  for (double load : {0.2, 1.0}) {
    const EngineTorque t = engine_torque(p, engine, v.engine, rpm(900), load);
    EXPECT_NEAR(t.brake_torque, load * engine.max_torque(rpm(900)), 1e-9);
    const OrderSpectrum s = order_spectrum(t.torque, 2.0);
    EXPECT_NEAR(s.mean, t.brake_torque + t.friction_torque, 1e-6 * s.mean);
    EXPECT_GT(t.peak_pressure, 9e6);   // compression alone gives p_int r^γ ≈ 10.5 MPa
    EXPECT_LT(t.peak_pressure, 20e6);  // below a truck diesel's structural limit
  }
  EXPECT_THROW(engine_torque(p, engine, v.engine, rpm(300), 1.0), InputError);  // below idle
  EXPECT_THROW(engine_torque(p, engine, v.engine, rpm(900), 1.5), InputError);
}

}  // namespace
}  // namespace hhv::vibration
