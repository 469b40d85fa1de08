// HPM model: Table 2.2 figures, the loss model against an independent evaluation of the
// Pourmovahed et al. (1992b) loss terms, power balance, edge cases, Fig. 2.7 trends, the inverse.
// The loss-term reference values come from tests/core/generate_hpm_reference.py (NumPy, from the
// equations and the coefficient file, not from the C++); regenerate them from the repository root:
//   /usr/bin/python3 tests/core/generate_hpm_reference.py [DATA_DIR]
#include "core/hpm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"

namespace hhv {
namespace {

using units::MPa_to_Pa;
using units::rpm_to_rad_per_s;

const Hpm& hpm() {
  static const Hpm model{HpmParams{}};
  return model;
}

std::string validate_message(const HpmParams& p) {
  try {
    p.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(HpmParams, IdealTorqueAtNominalPressureIsTable22Value) {
  // 107e-6 · 40e6 / 2π = 681.18 N·m (Table 2.2: 681 N·m).
  EXPECT_NEAR(HpmParams{}.torque_nominal(), 681.18, 0.01);
  EXPECT_NEAR(hpm().torque_ideal(1.0, MPa_to_Pa(40.0)), 681.18, 0.01);
  EXPECT_NEAR(hpm().torque_ideal(-0.5, MPa_to_Pa(40.0)), -340.59, 0.01);
  // 681 N·m at 3550 rpm is the 253 kW of Table 2.2.
  EXPECT_NEAR(HpmParams{}.torque_nominal() * HpmParams{}.speed_max / 1e3, 253.2, 0.1);
}

TEST(HpmParams, MinimumSpeedAtEngineIdleInFirstGear) {
  // §4.5.3: engine idle 800 rpm, 1st gear 6.62, HPM gear 2 → 241.7 rpm.
  const double driveshaft = rpm_to_rad_per_s(800.0) / 6.62;
  EXPECT_NEAR(units::rad_per_s_to_rpm(hpm().speed_from_driveshaft(driveshaft)), 241.69, 0.01);
  EXPECT_DOUBLE_EQ(hpm().driveshaft_torque(100.0), 200.0);
}

TEST(HpmParams, ClutchOpensAboveMaximumSpeed) {
  EXPECT_TRUE(hpm().clutch_engaged(rpm_to_rad_per_s(3550.0)));
  EXPECT_TRUE(hpm().clutch_engaged(rpm_to_rad_per_s(-3000.0)));
  EXPECT_FALSE(hpm().clutch_engaged(rpm_to_rad_per_s(3551.0)));
}

TEST(HpmParams, ValidateNamesKeyValueAndRule) {
  HpmParams p;
  EXPECT_EQ(validate_message(p), "");
  p.displacement = -3e-6;
  EXPECT_EQ(validate_message(p), "hpm.displacement_cc = -3 must be in [1, 2000]");
  p = HpmParams{};
  p.pressure_peak = MPa_to_Pa(35.0);
  EXPECT_EQ(validate_message(p), "hpm.pressure_peak_MPa = 35 must be >= hpm.pressure_nominal_MPa = 40");
  p = HpmParams{};
  p.coeff_coulomb = -0.1;
  EXPECT_EQ(validate_message(p), "hpm.loss_coulomb_Cf = -0.1 must be in [0, 1)");
  p = HpmParams{};
  p.oil_kinematic_viscosity = std::nan("");
  EXPECT_EQ(validate_message(p), "hpm.oil_viscosity_cSt = nan must be in [1, 10000]");
  p = HpmParams{};
  p.speed_max = 0.0;
  EXPECT_THROW(Hpm{p}, InputError);
}

// Reference values from generate_hpm_reference.py: the loss terms as written in
// ../shared/data/hydraulics/pump_motor_loss_coefficients.csv, evaluated in NumPy.
TEST(Hpm, DisplacementForFlowInvertsTheFlowOnBothSidesOfZero) {
  const Hpm h(HpmParams{});
  for (double dp : {2e6, 17e6, 40e6})
    for (double w : {50.0, 150.0, 370.0})
      for (double x : {-1.0, -0.63, -0.05, 0.02, 0.4, 1.0}) {
        const double q = h.flow_from_hpa(x, dp, w);
        const HpmDisplacement d = h.displacement_for_flow(q, dp, w);
        EXPECT_FALSE(d.saturated);
        EXPECT_NEAR(d.x, x, 1e-12) << dp << " " << w;
      }
  // beyond full displacement: saturated at x = ±1; no speed, no displaced flow
  const double q_max = h.flow_from_hpa(1.0, 20e6, 200.0);
  EXPECT_TRUE(h.displacement_for_flow(1.5 * q_max, 20e6, 200.0).saturated);
  EXPECT_EQ(h.displacement_for_flow(1.5 * q_max, 20e6, 200.0).x, 1.0);
  EXPECT_TRUE(h.displacement_for_flow(1e-3, 20e6, 0.0).saturated);
}

TEST(Hpm, MotorPointMatchesLossTerms) {
  const HpmPoint p = hpm().evaluate(0.6, MPa_to_Pa(20.0), rpm_to_rad_per_s(1500.0));
  EXPECT_EQ(p.mode, HpmMode::Motor);
  EXPECT_NEAR(p.torque_ideal, 204.354947, 1e-5);
  EXPECT_NEAR(p.torque_loss, 23.930773, 1e-5);
  EXPECT_NEAR(p.torque_shaft, 180.424174, 1e-5);
  EXPECT_NEAR(p.flow_ideal, 1.605000000e-3, 1e-12);
  EXPECT_NEAR(p.flow_loss, 7.099873668e-5, 1e-13);
  EXPECT_NEAR(p.flow_from_hpa, 1.675998737e-3, 1e-12);
  EXPECT_NEAR(p.eta_mech, 0.882896, 1e-6);
  EXPECT_NEAR(p.eta_vol, 0.957638, 1e-6);
  EXPECT_NEAR(p.eta, 0.845495, 1e-6);
}

TEST(Hpm, PumpPointMatchesLossTerms) {
  const HpmPoint p = hpm().evaluate(-0.6, MPa_to_Pa(20.0), rpm_to_rad_per_s(1500.0));
  EXPECT_EQ(p.mode, HpmMode::Pump);
  EXPECT_NEAR(p.torque_shaft, -228.285720, 1e-5);        // |x|·d·Δp + T_loss absorbed
  EXPECT_NEAR(p.flow_from_hpa, -1.534001263e-3, 1e-12);  // HPA charges by |x·d·ω| − Q_loss
  EXPECT_NEAR(p.eta_mech, 0.895172, 1e-6);
  EXPECT_NEAR(p.eta_vol, 0.955764, 1e-6);
  EXPECT_NEAR(p.eta, 0.855573, 1e-6);
}

TEST(Hpm, ReverseRotationSwapsModeWithSignOfSpeed) {
  const double dp = MPa_to_Pa(20.0), w = rpm_to_rad_per_s(1500.0);
  const HpmPoint fwd = hpm().evaluate(0.6, dp, w);
  const HpmPoint rev = hpm().evaluate(-0.6, dp, -w);  // x·ω > 0: still motoring, backwards
  EXPECT_EQ(rev.mode, HpmMode::Motor);
  EXPECT_NEAR(rev.torque_shaft, -fwd.torque_shaft, 1e-9);
  EXPECT_NEAR(rev.flow_from_hpa, fwd.flow_from_hpa, 1e-15);
  EXPECT_NEAR(rev.eta, fwd.eta, 1e-12);
  EXPECT_EQ(hpm().evaluate(0.6, dp, -w).mode, HpmMode::Pump);
}

TEST(Hpm, PowerBalanceHoldsInBothModes) {
  for (double x : {-1.0, -0.6, -0.2, -0.03, 0.03, 0.2, 0.6, 1.0}) {
    for (double dp_mpa : {1.0, 10.0, 17.0, 30.0, 45.0}) {
      for (double n : {-2000.0, 0.0, 241.7, 1500.0, 3550.0}) {
        const double dp = MPa_to_Pa(dp_mpa), w = rpm_to_rad_per_s(n);
        const HpmPoint p = hpm().evaluate(x, dp, w);
        const double loss = p.torque_loss * std::abs(w) + dp * std::abs(p.flow_loss);
        const double hyd_in = p.power_hydraulic(dp), shaft_out = p.power_shaft(w);
        SCOPED_TRACE(testing::Message() << "x=" << x << " dp=" << dp_mpa << " n=" << n);
        EXPECT_NEAR(hyd_in - shaft_out, loss, 1e-9 * (std::abs(hyd_in) + std::abs(shaft_out) + 1.0));
        EXPECT_GE(loss, 0.0);
        if (p.mode == HpmMode::Motor && n != 0.0) {
          EXPECT_GT(hyd_in, 0.0);
        }
        if (p.mode == HpmMode::Motor && p.eta > 0.0) {
          EXPECT_GT(hyd_in, 0.0);
          EXPECT_NEAR(shaft_out, p.eta * hyd_in, 1e-9 * hyd_in);  // motor: P_shaft = η·P_hyd
        }
        if (p.mode == HpmMode::Pump && p.eta > 0.0) {
          EXPECT_LT(shaft_out, 0.0);
          EXPECT_NEAR(-hyd_in, p.eta * -shaft_out, 1e-9 * -shaft_out);  // pump: P_hyd = η·P_shaft
        }
        EXPECT_DOUBLE_EQ(p.eta, p.eta_mech * p.eta_vol);
      }
    }
  }
}

TEST(Hpm, EfficienciesStayInUnitIntervalAtEveryEdge) {
  for (bool isolate : {true, false}) {
    HpmParams params;
    params.isolate_at_zero_displacement = isolate;
    const Hpm model{params};
    for (double x : {-1.0, -0.01, 0.0, 1e-9, 0.01, 1.0}) {
      for (double dp : {0.0, 1.0, 1e5, 4.5e7}) {
        for (double w : {-400.0, 0.0, 1e-9, 1.0, 372.0}) {
          const HpmPoint p = model.evaluate(x, dp, w);
          for (double e : {p.eta, p.eta_mech, p.eta_vol}) {
            EXPECT_TRUE(e >= 0.0 && e <= 1.0) << "x=" << x << " dp=" << dp << " w=" << w << " eta=" << e;
          }
          EXPECT_TRUE(std::isfinite(p.torque_shaft) && std::isfinite(p.flow_from_hpa));
        }
      }
    }
  }
}

TEST(Hpm, ZeroDisplacementIsolatedOnlyDrags) {
  const double dp = MPa_to_Pa(30.0), w = rpm_to_rad_per_s(2000.0);
  const HpmPoint p = hpm().evaluate(0.0, dp, w);
  EXPECT_EQ(p.mode, HpmMode::Idle);
  EXPECT_EQ(p.flow_from_hpa, 0.0);
  // viscous drag Cv·μ·d·ω = 23.5e3 · 0.02784 · 1.70296e-5 · 209.44 = 2.3335 N·m
  EXPECT_NEAR(p.torque_shaft, -2.3335, 1e-4);
  EXPECT_EQ(p.eta, 0.0);
}

TEST(Hpm, ZeroDisplacementConnectedLeaksAndCarriesCoulombFriction) {
  HpmParams params;
  params.isolate_at_zero_displacement = false;
  const Hpm model{params};
  const double dp = MPa_to_Pa(30.0), w = rpm_to_rad_per_s(2000.0);
  const HpmPoint p = model.evaluate(0.0, dp, w);
  EXPECT_EQ(p.mode, HpmMode::Idle);
  // laminar leakage Cs·d·Δp/μ = 4.26e-9 · 1.70296e-5 · 30e6 / 0.02784 = 7.8175e-5 m³/s
  EXPECT_NEAR(p.flow_from_hpa, 7.8175e-5, 1e-8);
  // viscous 2.3335 + Coulomb Cf·d·Δp = 53.7e-3 · 1.70296e-5 · 30e6 = 27.435 N·m
  EXPECT_NEAR(p.torque_shaft, -(2.3335 + 27.4347), 1e-3);
  EXPECT_EQ(p.eta, 0.0);
}

TEST(Hpm, StandstillGivesBreakawayTorqueAndNoDisplacedFlow) {
  const double dp = MPa_to_Pa(20.0);
  const double t_coul = 53.7e-3 * 107e-6 / (2.0 * units::kPi) * dp;  // 18.29 N·m
  const HpmPoint p = hpm().evaluate(1.0, dp, 0.0);
  EXPECT_EQ(p.mode, HpmMode::Motor);
  EXPECT_NEAR(p.torque_shaft, p.torque_ideal - t_coul, 1e-9);
  EXPECT_EQ(p.flow_ideal, 0.0);
  EXPECT_GT(p.flow_from_hpa, 0.0);  // leakage only
  EXPECT_EQ(p.eta_vol, 0.0);
  EXPECT_EQ(p.eta, 0.0);
  const HpmPoint neg = hpm().evaluate(-1.0, dp, 0.0);
  EXPECT_NEAR(neg.torque_shaft, -(p.torque_ideal - t_coul), 1e-9);
  // Static friction larger than the hydraulic torque: the shaft stays put, no reversal.
  const HpmPoint tiny = hpm().evaluate(0.01, dp, 0.0);
  EXPECT_EQ(tiny.torque_shaft, 0.0);
  EXPECT_EQ(tiny.eta_mech, 0.0);
}

TEST(Hpm, ZeroPressureDifferenceOnlyDrags) {
  const double w = rpm_to_rad_per_s(3000.0);
  const HpmPoint p = hpm().evaluate(0.5, 0.0, w);
  EXPECT_EQ(p.mode, HpmMode::Idle);
  EXPECT_EQ(p.torque_ideal, 0.0);
  EXPECT_LT(p.torque_shaft, 0.0);
  EXPECT_EQ(p.flow_loss, 0.0);
  EXPECT_DOUBLE_EQ(p.flow_from_hpa, p.flow_ideal);
  EXPECT_EQ(p.eta, 0.0);
}

TEST(Hpm, LossesLargerThanIdealOutputClampEfficiencyAtZero) {
  // 2 % displacement, 5 MPa, 3550 rpm: ideal 1.7 N·m, losses ≈ 13 N·m.
  const HpmPoint p = hpm().evaluate(0.02, MPa_to_Pa(5.0), rpm_to_rad_per_s(3550.0));
  EXPECT_EQ(p.mode, HpmMode::Motor);
  EXPECT_LT(p.torque_shaft, 0.0);
  EXPECT_EQ(p.eta_mech, 0.0);
  EXPECT_EQ(p.eta, 0.0);
  // Pumping against leakage larger than the displaced flow: the HPA still discharges.
  const HpmPoint q = hpm().evaluate(-0.005, MPa_to_Pa(45.0), rpm_to_rad_per_s(300.0));
  EXPECT_EQ(q.mode, HpmMode::Pump);
  EXPECT_GT(q.flow_from_hpa, 0.0);
  EXPECT_EQ(q.eta_vol, 0.0);
  EXPECT_EQ(q.eta, 0.0);
}

// Fig. 2.7: efficiency rises with displacement and is poor at small displacement.
TEST(Hpm, EfficiencyRisesWithDisplacement) {
  for (double sign : {1.0, -1.0}) {
    for (double dp_mpa : {10.0, 17.0, 30.0, 40.0}) {
      for (double n : {500.0, 1500.0, 3000.0}) {
        double prev = 0.0;
        for (int i = 1; i <= 20; ++i) {
          const double e = hpm().efficiency(sign * 0.05 * i, MPa_to_Pa(dp_mpa), rpm_to_rad_per_s(n));
          // a pump whose leakage exceeds its displaced flow delivers nothing (η = 0) until x grows
          if (prev > 0.0) {
            EXPECT_GT(e, prev) << "x=" << sign * 0.05 * i << " dp=" << dp_mpa << " n=" << n;
          } else {
            EXPECT_GE(e, prev) << "x=" << sign * 0.05 * i << " dp=" << dp_mpa << " n=" << n;
          }
          prev = e;
        }
        EXPECT_GT(prev, 0.75) << "full displacement, dp=" << dp_mpa << " n=" << n;
      }
    }
  }
  const double dp = MPa_to_Pa(20.0), w = rpm_to_rad_per_s(1500.0);  // generate_hpm_reference.py
  EXPECT_NEAR(hpm().efficiency(0.2, dp, w), 0.619, 0.001);
  EXPECT_NEAR(hpm().efficiency(0.6, dp, w), 0.845, 0.001);
  EXPECT_NEAR(hpm().efficiency(1.0, dp, w), 0.894, 0.001);
}

// Fig. 2.7 / §2.3.2: the best efficiency sits in a mid-pressure band (thesis: 10–18 MPa). With
// this loss model the best pressure grows with speed (viscous/churning vs leakage); at 1000–1500
// rpm it is 10–18.5 MPa.
TEST(Hpm, EfficiencyPeaksAtMidPressure) {
  for (double x : {0.2, 0.6, 1.0}) {
    for (double n : {1000.0, 1500.0}) {
      double best = 0.0, best_mpa = 0.0;
      for (int i = 0; i <= 176; ++i) {
        const double mpa = 1.0 + 0.25 * i;  // 1 … 45 MPa
        const double e = hpm().efficiency(x, MPa_to_Pa(mpa), rpm_to_rad_per_s(n));
        if (e > best) best = e, best_mpa = mpa;
      }
      SCOPED_TRACE(testing::Message() << "x=" << x << " n=" << n << " best at " << best_mpa << " MPa");
      EXPECT_GE(best_mpa, 9.5);
      EXPECT_LE(best_mpa, 19.0);
      EXPECT_GT(best, hpm().efficiency(x, MPa_to_Pa(1.0), rpm_to_rad_per_s(n)) + 0.05);
      EXPECT_GT(best, hpm().efficiency(x, MPa_to_Pa(45.0), rpm_to_rad_per_s(n)) + 0.01);
    }
  }
}

TEST(Hpm, DisplacementForTorqueRoundTrips) {
  HpmParams params;
  for (bool isolate : {true, false}) {  // x = 0 is never asked back here, so both agree
    params.isolate_at_zero_displacement = isolate;
    const Hpm model{params};
    for (double x : {-1.0, -0.73, -0.2, -0.01, 0.01, 0.2, 0.55, 1.0}) {
      for (double dp_mpa : {5.0, 17.0, 30.0, 40.0}) {
        for (double n : {-1500.0, 241.7, 1000.0, 3550.0}) {
          const double dp = MPa_to_Pa(dp_mpa), w = rpm_to_rad_per_s(n);
          const double t = model.torque_shaft(x, dp, w);
          const HpmDisplacement r = model.displacement_for_torque(t, dp, w);
          EXPECT_NEAR(r.x, x, 1e-12) << "x=" << x << " dp=" << dp_mpa << " n=" << n;
          EXPECT_FALSE(r.saturated);
        }
      }
    }
  }
  // Standstill: round trip wherever the hydraulic torque beats static friction.
  const double dp = MPa_to_Pa(20.0);
  for (double x : {-1.0, -0.3, 0.3, 1.0}) {
    EXPECT_NEAR(hpm().displacement_for_torque(hpm().torque_shaft(x, dp, 0.0), dp, 0.0).x, x, 1e-12);
  }
}

TEST(Hpm, DisplacementForTorqueSaturatesOutOfReach) {
  const double dp = MPa_to_Pa(17.0), w = rpm_to_rad_per_s(1000.0);
  const double t_max = hpm().torque_shaft(1.0, dp, w), t_min = hpm().torque_shaft(-1.0, dp, w);
  HpmDisplacement r = hpm().displacement_for_torque(t_max + 1.0, dp, w);
  EXPECT_EQ(r.x, 1.0);
  EXPECT_TRUE(r.saturated);
  r = hpm().displacement_for_torque(t_min - 1.0, dp, w);
  EXPECT_EQ(r.x, -1.0);
  EXPECT_TRUE(r.saturated);
  // No pressure: nothing to push with.
  r = hpm().displacement_for_torque(100.0, 0.0, w);
  EXPECT_EQ(r.x, 0.0);
  EXPECT_TRUE(r.saturated);
  // Zero torque while spinning needs a little motoring to cover the unit's own friction.
  r = hpm().displacement_for_torque(0.0, dp, w);
  EXPECT_GT(r.x, 0.0);
  EXPECT_LT(r.x, 0.1);
  EXPECT_NEAR(hpm().torque_shaft(r.x, dp, w), 0.0, 1e-9);
}

TEST(Hpm, ArrayFormsMatchScalar) {
  const std::vector<double> x{-1.0, -0.4, 0.0, 0.3, 1.0};
  const std::vector<double> dp{MPa_to_Pa(17.0), MPa_to_Pa(25.0), MPa_to_Pa(30.0), MPa_to_Pa(40.0), 0.0};
  const std::vector<double> w{300.0, 0.0, 200.0, -100.0, 372.0};
  std::vector<double> t(5), q(5), e(5), t2(5), q2(5), xs(5);
  hpm().torque_shaft(x, dp, w, t);
  hpm().flow_from_hpa(x, dp, w, q);
  hpm().efficiency(x, dp, w, e);
  hpm().torque_and_flow(x, dp, w, t2, q2);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const HpmPoint p = hpm().evaluate(x[i], dp[i], w[i]);
    EXPECT_EQ(t[i], p.torque_shaft);
    EXPECT_EQ(q[i], p.flow_from_hpa);
    EXPECT_EQ(e[i], p.eta);
    EXPECT_EQ(t2[i], p.torque_shaft);
    EXPECT_EQ(q2[i], p.flow_from_hpa);
  }
  bool sat[5]{};
  hpm().displacement_for_torque(t, dp, w, xs, sat);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const HpmDisplacement r = hpm().displacement_for_torque(t[i], dp[i], w[i]);
    EXPECT_EQ(xs[i], r.x);
    EXPECT_EQ(sat[i], r.saturated);
  }
  EXPECT_NEAR(xs[1], -0.4, 1e-12);
  EXPECT_NEAR(xs[3], 0.3, 1e-12);
}

TEST(Hpm, EfficiencyTableHoldsModelValuesOnItsGrid) {
  const Table3 table = hpm().efficiency_table(HpmEfficiency::Overall, {0.2, 0.6, 1.0},
                                              {MPa_to_Pa(10.0), MPa_to_Pa(20.0), MPa_to_Pa(40.0)},
                                              {rpm_to_rad_per_s(500.0), rpm_to_rad_per_s(1500.0)});
  EXPECT_EQ(table.axis(0).name(), "displacement_fraction");
  EXPECT_EQ(table.axis(1).name(), "pressure_difference_Pa");
  EXPECT_EQ(table.axis(2).name(), "speed_rad_per_s");
  EXPECT_EQ(table.values().size(), 18u);
  EXPECT_DOUBLE_EQ(table(0.6, MPa_to_Pa(20.0), rpm_to_rad_per_s(1500.0)),
                   hpm().efficiency(0.6, MPa_to_Pa(20.0), rpm_to_rad_per_s(1500.0)));
  // between grid points: linear interpolation of the neighbours
  const double mid = table(0.4, MPa_to_Pa(20.0), rpm_to_rad_per_s(1500.0));
  EXPECT_NEAR(mid,
              0.5 * (hpm().efficiency(0.2, MPa_to_Pa(20.0), rpm_to_rad_per_s(1500.0)) +
                     hpm().efficiency(0.6, MPa_to_Pa(20.0), rpm_to_rad_per_s(1500.0))),
              1e-12);
  EXPECT_THROW(table(0.6, MPa_to_Pa(45.0), 100.0), std::out_of_range);

  const Table3 mech = hpm().efficiency_table(HpmEfficiency::Mechanical);
  const Table3 vol = hpm().efficiency_table(HpmEfficiency::Volumetric);
  const Table3 all = hpm().efficiency_table();
  EXPECT_EQ(all.values().size(), 20u * 45u * 24u);
  EXPECT_DOUBLE_EQ(all.axis(2).hi(), HpmParams{}.speed_max);
  EXPECT_DOUBLE_EQ(all.axis(1).hi(), HpmParams{}.pressure_peak);
  for (std::size_t i = 0; i < all.values().size(); ++i) {
    EXPECT_NEAR(all.values()[i], mech.values()[i] * vol.values()[i], 1e-15);
  }
  EXPECT_THROW(hpm().efficiency_table(HpmEfficiency::Overall, {0.0, 1.5}, {1e6, 2e6}, {10.0, 20.0}), InputError);
}

}  // namespace
}  // namespace hhv
