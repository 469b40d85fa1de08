// Design points (design/evaluate.hpp): the design metrics follow their closed forms (eq 2.16's
// usable oil, the thin-shell mass proxy, z·M·g·R_w), the HPM's braking torque at P_min grows with
// P_min and does not depend on the gas volume; a point evaluated with a shared step table is
// bitwise the one evaluated afresh; objective "both" is exactly "dp" plus "rule"; a design whose
// start pressure lies below its P_min is infeasible, not an error; a design key that is no single
// number of the vehicle is refused when the Evaluator is made, and a point whose values make no
// vehicle is an InputError naming the point.
#include "design/evaluate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/drive_cycle.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "design/study.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::design {
namespace {

Study study(const std::string& objective, const std::string& dp_extra = "") {
  return parse_study("[study]\nvehicle = 'phhv'\nobjective = '" + objective +
                         "'\ndata_dir = '" HHV_SOURCE_DIR
                         "/data'\n[[case]]\ncycle = 'ece15'\nmass_kg = 7000\n"
                         "[dp]\ngrid_pressure = 47\ngrid_displacement = 21\n" +
                         dp_extra +
                         "[rule]\nschedule = 'economic'\n"
                         "[constraints]\nbraking_intensity = 0.1\ngas_volume_max_L = 80\n"
                         "[[axis]]\nkey = 'hpa.pressure_min_MPa'\nvalues = [12, 22]\n"
                         "[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50, 90]\n",
                     "e.toml", "sweep");
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b,
                      const std::vector<std::string>& names) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i]) && std::isnan(b[i])) continue;
    EXPECT_EQ(a[i], b[i]) << names[i];
  }
}

TEST(Evaluator, DesignMetricsFollowTheirClosedForms) {
  const Evaluator ev(study("dp"));
  const std::vector<double> x{17, 70};
  const DesignMetrics d = ev.design_metrics(x);
  EXPECT_DOUBLE_EQ(d.gas_volume_L, 70);
  EXPECT_DOUBLE_EQ(d.shell_volume_L, 70);
  // eq (2.16): oil between P0 and P_max = V0 (1 − (P0/P_max)^(1/k)), k = 1.4
  EXPECT_NEAR(d.usable_oil_L, 70 * (1 - std::pow(17.0 / 40.0, 1 / 1.4)), 1e-9);
  // thin steel shell for 40 MPa, 300 MPa allowable: 2·7850·40e6·0.070/300e6 = 146.53 kg
  EXPECT_NEAR(d.mass_proxy_kg, 2 * 7850 * 40e6 * 0.070 / 300e6, 1e-9);
  EXPECT_NEAR(d.mass_proxy_kg, 146.53, 0.01);
  // z·M·g·R_w at the wheels
  const VehicleConfig v = ev.vehicle(x, 7000);
  EXPECT_NEAR(d.brake_torque_required_Nm, 0.1 * 7000 * units::kGravity * v.vehicle.wheel_radius, 1e-9);
  EXPECT_NEAR(d.brake_margin, d.brake_torque_available_Nm / d.brake_torque_required_Nm - 1, 1e-12);
  ASSERT_EQ(d.constraints.size(), constraint_names().size());
  EXPECT_NEAR(d.constraints[0], -d.brake_margin, 1e-12);
  EXPECT_NEAR(d.constraints[1], 70.0 / 80.0 - 1, 1e-12);
  EXPECT_EQ(d.constraints[2], 0.0);  // no mass limit set
}

TEST(Evaluator, BrakingTorqueAtMinimumPressureGrowsWithItAndIgnoresGasVolume) {
  const Evaluator ev(study("dp"));
  double last = 0;
  for (double p0 = 8; p0 <= 24; p0 += 2) {
    const double t = ev.design_metrics(std::vector<double>{p0, 50}).brake_torque_available_Nm;
    EXPECT_GT(t, last) << p0;
    EXPECT_DOUBLE_EQ(ev.design_metrics(std::vector<double>{p0, 110}).brake_torque_available_Nm, t) << p0;
    last = t;
  }
  // §2.3.2's requirement (z = 0.1 at 7000 kg) is met at the high end of the box and missed at the low
  EXPECT_FALSE(ev.design_metrics(std::vector<double>{8, 50}).meets_constraints());
  EXPECT_TRUE(ev.design_metrics(std::vector<double>{24, 50}).meets_constraints());
}

TEST(Evaluator, SharedStepTableChangesNoBitOfAPoint) {
  const Study s = study("both");
  const Evaluator shared(s);
  (void)shared.evaluate(std::vector<double>{12, 50}, 1);  // builds and keeps the case's table
  const PointMetrics reused = shared.evaluate(std::vector<double>{22, 90}, 1);
  EXPECT_EQ(shared.step_tables_built(), 1u);  // the second point reused the first one's
  const PointMetrics fresh = Evaluator(s).evaluate(std::vector<double>{22, 90}, 1);
  ASSERT_TRUE(fresh.feasible);
  EXPECT_GT(fresh.fuel_g, 50.0);  // a 7 t truck over 1 km of ECE-15: a real solve
  expect_same_bits(shared.row(reused), shared.row(fresh), shared.columns());
}

TEST(Evaluator, BothObjectiveIsTheDpObjectivePlusTheRuleColumns) {
  const std::vector<double> x{17, 70};
  const Evaluator both(study("both")), dp(study("dp")), rule(study("rule"));
  const PointMetrics pb = both.evaluate(x, 1), pd = dp.evaluate(x, 1), pr = rule.evaluate(x, 1);
  ASSERT_TRUE(pd.feasible && pr.feasible && pb.feasible);
  EXPECT_EQ(pb.objective, pd.objective);
  EXPECT_EQ(pb.fuel_g, pd.fuel_g);
  EXPECT_EQ(pb.rule_objective, pr.objective);
  EXPECT_EQ(pb.rule_fuel_g, pr.fuel_g);
  EXPECT_EQ(pb.cases[0].dp.fuel_g, pd.cases[0].dp.fuel_g);
  EXPECT_EQ(pb.cases[0].rule.fuel_corrected_g, pr.cases[0].rule.fuel_corrected_g);
  // The DP is the optimum on the same plant: no practical rule does better (corrected to p0).
  EXPECT_LT(pd.fuel_g, pr.fuel_g);
  EXPECT_LT(pr.fuel_g, 1.3 * pd.fuel_g);  // and the rule is a sensible one
  EXPECT_NEAR(pd.objective, units::fuel_L_per_100km(pd.fuel_g * 1e-3, ece15_cycle().statistics().distance_m), 1e-12);
  // Columns: the rule's only where it runs.
  const auto has = [](const Evaluator& e, const std::string& c) {
    const auto cols = e.columns();
    return std::find(cols.begin(), cols.end(), c) != cols.end();
  };
  EXPECT_TRUE(has(both, "ece15_7000kg.rule_fuel_g") && has(both, "ece15_7000kg.fuel_g") && has(both, "rule_fuel_g"));
  EXPECT_FALSE(has(dp, "ece15_7000kg.rule_fuel_g"));
  EXPECT_FALSE(has(rule, "ece15_7000kg.fuel_g"));
  EXPECT_EQ(both.columns().size(), both.column_units().size());
  EXPECT_EQ(both.columns().size(), both.row(pb).size());
}

TEST(Evaluator, StartPressureBelowTheDesignsMinimumIsInfeasibleNotAnError) {
  const Evaluator ev(study("both", "p0_MPa = 15\n"));
  const PointMetrics low = ev.evaluate(std::vector<double>{12, 50}, 1);
  EXPECT_TRUE(low.feasible);
  const PointMetrics high = ev.evaluate(std::vector<double>{22, 50}, 1);  // P_min 22 > p0 15
  EXPECT_FALSE(high.feasible);
  EXPECT_TRUE(std::isnan(high.objective));
  EXPECT_TRUE(std::isnan(high.rule_objective));
  EXPECT_FALSE(high.cases.at(0).dp.feasible);
  EXPECT_FALSE(high.cases.at(0).rule.feasible);
}

TEST(Evaluator, KeysAreCheckedOnceAndAPointThatMakesNoVehicleIsNamed) {
  Study s = study("dp");
  s.axes[1].key = "driveline.gear_ratios";
  EXPECT_THAT([&] { const Evaluator ev(s); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr(
                  "e.toml: design key driveline.gear_ratios: driveline.gear_ratios is an array of numbers")));
  const Evaluator ev(study("dp"));
  EXPECT_THAT(
      [&] {
        (void)ev.vehicle(std::vector<double>{45, 70}, 7000);
      },
      ::testing::ThrowsMessage<InputError>(::testing::HasSubstr(
          "e.toml: design point hpa.pressure_min_MPa = 45, hpa.gas_volume_L = 70 (vehicle.mass_kg = 7000): "
          "hpa.pressure_max_MPa = 40 must be > hpa.pressure_min_MPa = 45")));
  // The values go in by the loader's unit conversion: the same bits as an override would give.
  const VehicleConfig v = ev.vehicle(std::vector<double>{17.3, 71.1}, 6500);
  const VehicleConfig loaded = load_vehicle(
      "phhv", {"hpa.pressure_min_MPa=17.3", "hpa.gas_volume_L=71.1", "vehicle.mass_kg=6500"}, HHV_SOURCE_DIR "/data");
  EXPECT_EQ(to_toml(v), to_toml(loaded));
  EXPECT_EQ(v.hpa.pressure_min, loaded.hpa.pressure_min);
  EXPECT_EQ(v.hpa.gas_volume, loaded.hpa.gas_volume);
}

}  // namespace
}  // namespace hhv::design
