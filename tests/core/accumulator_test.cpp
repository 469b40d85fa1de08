// Accumulators: the thesis's figures (§3.4: 0.0553 kWh between 30 and 36.42 MPa, 9.9 g by
// eq (3.17)), eq (2.16) against ∫P dV_oil, the pressure-step function, limits, the LPA model.
#include "core/accumulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"

namespace hhv {
namespace {

using units::MPa_to_Pa;

const Accumulator& hpa() {
  static const Accumulator model{AccumulatorParams{}};  // 17 MPa, 70 L, k = 1.4, max 40 MPa
  return model;
}

template <class P>
std::string validate_message(const P& p) {
  try {
    p.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Accumulator, ThesisEnergyBetween30And3642MPa) {
  // §3.4: 0.0553 kWh. Eq (2.16) gives 0.055374 kWh; the thesis's 36.42 MPa is itself rounded
  // (0.0553 kWh exactly would be 36.41 MPa), so allow 1e-4 kWh.
  const double e = units::J_to_kWh(hpa().energy_between(MPa_to_Pa(30.0), MPa_to_Pa(36.42)));
  EXPECT_NEAR(e, 0.0553, 1e-4);
  EXPECT_NEAR(e, 0.055374, 1e-6);  // closed form: 17e6·0.07/0.4·[(36.42/17)^(2/7) − (30/17)^(2/7)]
}

TEST(Accumulator, ThesisEquivalentFuelEq317) {
  const double bsfc = 232.9 * units::kGramPerKWhToKgPerJ;
  // 0.0553 kWh · 0.77 · 232.9 g/kWh = 9.917 g (thesis: 9.9 g)
  EXPECT_NEAR(equivalent_fuel(units::kWh_to_J(0.0553), 0.77, bsfc) * 1e3, 9.917, 0.001);
  const double e = hpa().energy_between(MPa_to_Pa(30.0), MPa_to_Pa(36.42));
  EXPECT_NEAR(equivalent_fuel(e, 0.77, bsfc) * 1e3, 9.9, 0.05);
  EXPECT_LT(equivalent_fuel(-e, 0.77, bsfc), 0.0);  // a discharged HPA counts against the vehicle
}

TEST(Accumulator, EnergyEqualsIntegralOfPressureOverOilVolume) {
  for (double p_end_mpa : {20.0, 30.0, 36.42, 40.0}) {
    const double v_end = hpa().oil_volume(MPa_to_Pa(p_end_mpa));
    const int n = 2000;  // Simpson over V_oil with P(V_oil) from the gas law
    const double h = v_end / n;
    double sum = hpa().pressure_from_oil_volume(0.0) + hpa().pressure_from_oil_volume(v_end);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * hpa().pressure_from_oil_volume(i * h);
    const double integral = sum * h / 3.0;
    EXPECT_NEAR(integral, hpa().energy(MPa_to_Pa(p_end_mpa)), 1e-9 * integral) << p_end_mpa << " MPa";
  }
  EXPECT_EQ(hpa().energy(MPa_to_Pa(17.0)), 0.0);
  // Capacity 17 → 40 MPa: P0·V0/(k−1)·[(40/17)^(2/7) − 1]
  EXPECT_NEAR(hpa().capacity(), 17e6 * 0.07 / 0.4 * (std::pow(40.0 / 17.0, 0.4 / 1.4) - 1.0), 1e-6);
  EXPECT_NEAR(units::J_to_kWh(hpa().capacity()), 0.2289, 1e-4);
}

TEST(Accumulator, StepsOfOilFlowConserveEnergy) {
  // Charging in 1000 small steps from 30 MPa: Σ P_mid·ΔV ≈ ΔE, and the end pressure is path-free.
  double p = MPa_to_Pa(30.0), work = 0.0;
  const double dv = 5e-6;  // 5 mL per step, 5 L in all
  for (int i = 0; i < 1000; ++i) {
    const double p_next = hpa().pressure_after_oil_flow(p, dv);
    work += 0.5 * (p + p_next) * dv;
    p = p_next;
  }
  const double p_direct = hpa().pressure_after_oil_flow(MPa_to_Pa(30.0), 5e-3);
  EXPECT_NEAR(p, p_direct, 1e-6 * p_direct);
  EXPECT_NEAR(work, hpa().energy_between(MPa_to_Pa(30.0), p_direct), 1e-6 * work);
}

TEST(Accumulator, ConversionsRoundTrip) {
  for (double mpa : {17.0, 22.5, 30.0, 40.0}) {
    const double p = MPa_to_Pa(mpa);
    EXPECT_NEAR(hpa().pressure_from_gas_volume(hpa().gas_volume(p)), p, 1e-6);
    EXPECT_NEAR(hpa().pressure_from_oil_volume(hpa().oil_volume(p)), p, 1e-6);
    EXPECT_NEAR(hpa().pressure_from_energy(hpa().energy(p)), p, 1e-6);
  }
  EXPECT_DOUBLE_EQ(hpa().gas_volume(MPa_to_Pa(17.0)), 0.07);
  // 40 MPa: V_gas = 70 L·(17/40)^(1/1.4) = 37.989 L, so 32.011 L of usable oil.
  EXPECT_NEAR(hpa().usable_oil_volume() * 1e3, 70.0 * (1.0 - std::pow(17.0 / 40.0, 1.0 / 1.4)), 1e-9);
  EXPECT_NEAR(hpa().usable_oil_volume() * 1e3, 32.011, 1e-3);
}

TEST(Accumulator, PressureAfterOilFlow) {
  const double p = MPa_to_Pa(30.0);
  EXPECT_EQ(hpa().pressure_after_oil_flow(p, 0.0), p);
  const double up = hpa().pressure_after_oil_flow(p, 2e-3);
  EXPECT_NEAR(up, hpa().pressure_from_oil_volume(hpa().oil_volume(p) + 2e-3), 1e-6);
  EXPECT_GT(up, p);
  EXPECT_NEAR(hpa().pressure_after_oil_flow(up, -2e-3), p, 1e-6);
  // Draining the usable oil from 40 MPa lands on P0; more is infeasible.
  EXPECT_NEAR(hpa().pressure_after_oil_flow(MPa_to_Pa(40.0), -hpa().usable_oil_volume()), MPa_to_Pa(17.0), 1e-5);
  EXPECT_FALSE(hpa().feasible(hpa().pressure_after_oil_flow(MPa_to_Pa(17.0), -1e-4)));
  // Pushing in more oil than there is gas: +inf, never NaN.
  EXPECT_TRUE(std::isinf(hpa().pressure_after_oil_flow(p, hpa().gas_volume(p))));
  EXPECT_TRUE(std::isinf(hpa().pressure_from_oil_volume(0.08)));
}

TEST(Accumulator, FeasibilityLimits) {
  EXPECT_TRUE(hpa().feasible(MPa_to_Pa(17.0)));
  EXPECT_TRUE(hpa().feasible(MPa_to_Pa(40.0)));
  EXPECT_FALSE(hpa().feasible(std::nextafter(MPa_to_Pa(17.0), 0.0)));
  EXPECT_FALSE(hpa().feasible(MPa_to_Pa(40.0001)));
  EXPECT_FALSE(hpa().feasible(std::nan("")));
}

TEST(Accumulator, ValidateNamesKeyValueAndRule) {
  AccumulatorParams p;
  EXPECT_EQ(validate_message(p), "");
  p.gas_volume = -2e-3;
  EXPECT_EQ(validate_message(p), "hpa.gas_volume_L = -2 must be in [0.1, 10000]");
  p = AccumulatorParams{};
  p.pressure_max = MPa_to_Pa(15.0);
  EXPECT_EQ(validate_message(p), "hpa.pressure_max_MPa = 15 must be > hpa.pressure_min_MPa = 17");
  p = AccumulatorParams{};
  p.polytropic_index = 1.0;
  EXPECT_EQ(validate_message(p), "hpa.polytropic_index = 1 must be in (1, 1.67]");
  p = AccumulatorParams{};
  p.pressure_initial = MPa_to_Pa(45.0);
  EXPECT_EQ(validate_message(p),
            "hpa.pressure_initial_MPa = 45 must lie in [17, 40] (hpa.pressure_min_MPa, hpa.pressure_max_MPa)");
  p = AccumulatorParams{};
  p.pressure_min = std::nan("");
  EXPECT_THROW(Accumulator{p}, InputError);
  LpaParams l;
  l.gas_volume = 0.0;
  EXPECT_EQ(validate_message(l), "lpa.gas_volume_L = 0 must be in [0.1, 10000]");
  l = LpaParams{};
  l.pressure_precharge = MPa_to_Pa(20.0);
  try {
    validate_accumulator_pair(AccumulatorParams{}, l);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lpa.pressure_precharge_MPa = 20 must be < hpa.pressure_min_MPa = 17");
  }
  EXPECT_NO_THROW(validate_accumulator_pair(AccumulatorParams{}, LpaParams{}));
}

TEST(LowPressureAccumulator, PolytropicPressureFollowsHpaOilVolume) {
  const LowPressureAccumulator lpa{LpaParams{}};  // 1 MPa, 150 L while the HPA is at P0
  EXPECT_DOUBLE_EQ(lpa.pressure(hpa().oil_volume(MPa_to_Pa(17.0))), 1e6);
  const double v40 = hpa().usable_oil_volume();
  EXPECT_NEAR(lpa.pressure(v40), 1e6 * std::pow(0.15 / (0.15 + v40), 1.4), 1e-6);
  EXPECT_NEAR(lpa.pressure(v40), 0.7628e6, 100.0);
  EXPECT_NEAR(pressure_difference(hpa(), lpa, MPa_to_Pa(30.0)), MPa_to_Pa(30.0 - 0.8167), 100.0);
  EXPECT_TRUE(std::isinf(lpa.pressure(-0.2)));

  LpaParams c;
  c.model = LpaModel::Constant;
  const LowPressureAccumulator constant{c};
  EXPECT_EQ(constant.pressure(v40), 1e6);
  EXPECT_EQ(pressure_difference(hpa(), constant, MPa_to_Pa(30.0)), MPa_to_Pa(29.0));
}

TEST(Accumulator, ArrayFormsMatchScalar) {
  const LowPressureAccumulator lpa{LpaParams{}};
  const std::vector<double> p{MPa_to_Pa(17.0), MPa_to_Pa(25.0), MPa_to_Pa(36.42), MPa_to_Pa(40.0)};
  const std::vector<double> dv{1e-3, -1e-3, 0.0, -3e-2};
  std::vector<double> next(4), e(4), oil(4), back(4), dp(4);
  hpa().pressure_after_oil_flow(p, dv, next);
  hpa().energy(p, e);
  hpa().oil_volume(p, oil);
  hpa().pressure_from_oil_volume(oil, back);
  pressure_difference(hpa(), lpa, p, dp);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(next[i], hpa().pressure_after_oil_flow(p[i], dv[i]));
    EXPECT_EQ(e[i], hpa().energy(p[i]));
    EXPECT_EQ(oil[i], hpa().oil_volume(p[i]));
    EXPECT_NEAR(back[i], p[i], 1e-6);
    EXPECT_EQ(dp[i], pressure_difference(hpa(), lpa, p[i]));
  }
}

}  // namespace
}  // namespace hhv
