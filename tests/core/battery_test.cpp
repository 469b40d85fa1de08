#include "core/battery.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

// A module with constant U and R: the closed forms hold exactly.
BatteryModuleData constant_module(double u, double r_dis, double r_chg, double ah = 10.0, double eta_c = 1.0) {
  BatteryModuleData m;
  m.name = "constant";
  m.soc = {0.0, 1.0};
  m.voc_V = {u, u};
  m.r_discharge_ohm = {r_dis, r_dis};
  m.r_charge_ohm = {r_chg, r_chg};
  m.capacity_Ah = ah;
  m.coulombic_efficiency = eta_c;
  m.mass_kg = 1.0;
  return m;
}

BatteryPackParams pack_params(int ns = 1, int np = 1) {
  BatteryPackParams p;
  p.modules_in_series = ns;
  p.strings_in_parallel = np;
  p.power_discharge_max = 5e6;  // the largest limits allowed: out of the way of these packs
  p.power_charge_max = 5e6;
  return p;
}

TEST(Battery, CurrentIsTheQuadraticRootOfPowerEqualsUiMinusRi2) {
  const BatteryPack pack(constant_module(400.0, 0.1, 0.08), pack_params());
  for (double p : {1.0, 1e3, 50e3, 200e3, 399e3, -1.0, -30e3, -150e3}) {
    const auto s = pack.evaluate(0.5, p);
    ASSERT_TRUE(s.feasible) << p;
    const double r = p >= 0 ? 0.1 : 0.08;
    EXPECT_NEAR(400.0 * s.current_A - r * s.current_A * s.current_A, p, 1e-9 * std::max(1.0, std::abs(p))) << p;
    EXPECT_NEAR(s.current_A, (400.0 - std::sqrt(400.0 * 400.0 - 4 * r * p)) / (2 * r), 1e-9 * std::abs(s.current_A) + 1e-12);
    EXPECT_NEAR(s.loss, r * s.current_A * s.current_A, 1e-9 * std::max(1.0, s.loss));
    EXPECT_NEAR(s.chemical_power, p + s.loss, 1e-9 * std::max(1.0, std::abs(p)));
    EXPECT_NEAR(s.soc_rate, -s.current_A / (10.0 * 3600.0), 1e-15);
  }
}

TEST(Battery, PowerBeyondTheMatchedLoadIsInfeasibleNotNan) {
  const BatteryPack pack(constant_module(400.0, 0.1, 0.08), pack_params());
  const double p_max = 400.0 * 400.0 / (4 * 0.1);  // U²/4R = 400 kW
  EXPECT_TRUE(pack.evaluate(0.5, p_max).feasible);
  const auto s = pack.evaluate(0.5, p_max * 1.001);
  EXPECT_FALSE(s.feasible);
  EXPECT_FALSE(std::isnan(s.current_A));
  EXPECT_FALSE(std::isnan(s.soc_rate));
  EXPECT_FALSE(pack.evaluate(0.5, std::nan("")).feasible);
  // The configured limits bind before the chemistry does.
  auto limited = pack_params();
  limited.power_discharge_max = 100e3;
  limited.power_charge_max = 50e3;
  const BatteryPack small(constant_module(400.0, 0.1, 0.08), limited);
  EXPECT_TRUE(small.evaluate(0.5, 100e3).feasible);
  EXPECT_FALSE(small.evaluate(0.5, 100.001e3).feasible);
  EXPECT_TRUE(small.evaluate(0.5, -50e3).feasible);
  EXPECT_FALSE(small.evaluate(0.5, -50.001e3).feasible);
}

TEST(Battery, ConstantPowerRoundTripLosesExactlyI2RtPlusTheCoulombicLoss) {
  const double u = 350.0, rd = 0.12, rc = 0.09, eta = 0.98, p = 40e3, t = 600.0;
  const BatteryPack pack(constant_module(u, rd, rc, 50.0, eta), pack_params());
  const auto dis = pack.evaluate(0.5, p);
  const auto chg = pack.evaluate(0.5, -p);
  ASSERT_TRUE(dis.feasible && chg.feasible);
  const double i_d = (u - std::sqrt(u * u - 4 * rd * p)) / (2 * rd);
  const double i_c = (u - std::sqrt(u * u + 4 * rc * p)) / (2 * rc);  // < 0
  EXPECT_NEAR(dis.loss * t, i_d * i_d * rd * t, 1e-6);
  EXPECT_NEAR(chg.loss * t, (i_c * i_c * rc + u * std::abs(i_c) * (1 - eta)) * t, 1e-6);
  // Energy: what the chemistry gave minus what it got back is the terminal round trip's loss.
  const double drawn = dis.chemical_power * t, stored = -chg.chemical_power * t;
  EXPECT_NEAR(drawn - stored, (dis.loss + chg.loss) * t, 1e-6);
  // SoC: down by I_d t / Q, up by η I_c t / Q; the stored-energy change matches the chemical energy.
  const double q = 50.0 * 3600.0;
  EXPECT_NEAR(dis.soc_rate * t, -i_d * t / q, 1e-15);
  EXPECT_NEAR(chg.soc_rate * t, -eta * i_c * t / q, 1e-15);
  EXPECT_NEAR(pack.stored_energy_between(0.5, 0.5 + dis.soc_rate * t), -drawn, 1e-6 * drawn);
  EXPECT_NEAR(pack.stored_energy_between(0.5, 0.5 + chg.soc_rate * t), stored, 1e-6 * stored);
}

TEST(Battery, StoredEnergyBetweenMatchesNumericIntegration) {
  BatteryModuleData m = constant_module(10.0, 0.01, 0.01, 7.0);
  m.soc = {0.0, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0};
  m.voc_V = {9.372, 10.047, 10.299, 10.554, 10.848, 11.256, 11.694};
  m.r_discharge_ohm.assign(7, 0.02);
  m.r_charge_ohm.assign(7, 0.02);
  const BatteryPack pack(m, pack_params(36, 3));
  for (auto [a, b] : {std::pair{0.0, 1.0}, {0.23, 0.87}, {0.9, 0.15}, {0.41, 0.41}, {0.05, 0.07}}) {
    const int n = 200000;
    double sum = 0.0;  // midpoint rule
    for (int k = 0; k < n; ++k) sum += pack.open_circuit_voltage(a + (b - a) * (k + 0.5) / n);
    const double numeric = pack.capacity_As() * sum * (b - a) / n;
    EXPECT_NEAR(pack.stored_energy_between(a, b), numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << a << " " << b;
  }
  EXPECT_DOUBLE_EQ(pack.energy_capacity(), pack.stored_energy_between(0.0, 1.0));
}

TEST(Battery, SeriesMultipliesVoltageAndParallelDividesResistance) {
  const auto m = constant_module(10.0, 0.02, 0.015, 7.0);
  const BatteryPack one(m, pack_params(1, 1));
  const BatteryPack pack(m, pack_params(36, 33));
  EXPECT_DOUBLE_EQ(pack.open_circuit_voltage(0.5), 36 * one.open_circuit_voltage(0.5));
  EXPECT_DOUBLE_EQ(pack.resistance(0.5, false), 0.02 * 36 / 33);
  EXPECT_DOUBLE_EQ(pack.resistance(0.5, true), 0.015 * 36 / 33);
  EXPECT_DOUBLE_EQ(pack.capacity_As(), 33 * 7.0 * 3600.0);
  EXPECT_NEAR(pack.energy_capacity(), 36 * 33 * one.energy_capacity(), 1e-6);
  EXPECT_DOUBLE_EQ(pack.mass(), 36 * 33 * 1.0);
  // The same power per module gives the same module current share.
  const auto s1 = one.evaluate(0.5, 1000.0);
  const auto sp = pack.evaluate(0.5, 1000.0 * 36 * 33);
  EXPECT_NEAR(sp.current_A, 33 * s1.current_A, 1e-9);
  EXPECT_NEAR(sp.soc_rate, s1.soc_rate, 1e-15);
}

TEST(Battery, LoadsTheSaftModuleAt25C) {
  HHV_REQUIRE_SHARED_DATA("batteries/advisor_ESS_LI7_saft_liion.toml");
  const auto file = test::shared_data_dir() / "batteries" / "advisor_ESS_LI7_saft_liion.toml";
  const auto m = load_battery_module(file);
  EXPECT_EQ(m.name, "advisor_ESS_LI7_saft_liion");
  EXPECT_EQ(m.soc, (std::vector<double>{0, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0}));
  EXPECT_DOUBLE_EQ(m.voc_V[4], 10.848);           // 25,0.6 row: voc_module_V
  EXPECT_DOUBLE_EQ(m.r_discharge_ohm[2], 0.02517);  // 25,0.2: r_dis_module_ohm
  EXPECT_DOUBLE_EQ(m.r_charge_ohm[6], 0.01749);     // 25,1: r_chg_module_ohm
  EXPECT_DOUBLE_EQ(m.capacity_Ah, 7.035);
  EXPECT_DOUBLE_EQ(m.coulombic_efficiency, 0.99);
  EXPECT_DOUBLE_EQ(m.mass_kg, 1.13472);
  const auto cold = load_battery_module(file, 0.0);
  EXPECT_DOUBLE_EQ(cold.capacity_Ah, 5.943);
  EXPECT_DOUBLE_EQ(cold.voc_V[0], 10.32);
  // The cell energy the data's computed check quotes: 25.1 Wh per cell.
  const BatteryPack module(m, pack_params());
  EXPECT_NEAR(module.energy_capacity() / 3600.0 / 3.0, 25.1, 0.05);
  // Found by name along the data path.
  EXPECT_EQ(find_battery_module("advisor_ESS_LI7_saft_liion", test::shared_data_dir()), file);
}

std::string error_of(const BatteryPackParams& p) {
  try {
    p.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Battery, BadInputNamesTheKeyOrTheFile) {
  BatteryPackParams p;
  p.soc_min = 0.9;
  p.soc_max = 0.8;
  EXPECT_THAT(error_of(p), HasSubstr("battery.soc_min = 0.9 must be < battery.soc_max = 0.8"));
  p = {};
  p.soc_initial = 0.1;
  EXPECT_THAT(error_of(p), HasSubstr("battery.soc_initial = 0.1 must be in [0.2, 0.95]"));
  p = {};
  p.soc_max = 1.2;
  EXPECT_THAT(error_of(p), HasSubstr("battery.soc_max = 1.2 must be in [0, 1]"));
  p = {};
  p.power_charge_max = -10e3;
  EXPECT_THAT(error_of(p), HasSubstr("battery.power_charge_max_kW = -10 must be in (0, 5000]"));
  p = {};
  p.modules_in_series = 0;
  EXPECT_THAT(error_of(p), HasSubstr("battery.modules_in_series = 0 must be >= 1"));

  HHV_REQUIRE_SHARED_DATA("batteries/advisor_ESS_LI7_saft_liion.toml");
  const auto file = test::shared_data_dir() / "batteries" / "advisor_ESS_LI7_saft_liion.toml";
  try {
    load_battery_module(file, 30.0);
    ADD_FAILURE() << "no error for a missing temperature";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("advisor_ESS_LI7_saft_liion_soc_table.csv: no rows at temperature_C = 30"));
    EXPECT_THAT(e.what(), HasSubstr("the table has 0, 25, 41"));
  }
}

}  // namespace
}  // namespace hhv
