// The ECMS and A-ECMS (controllers/ecms.hpp) on UDDS at 7000 kg: both come closer to the DP than
// the thesis's rule on the same plant, the A-ECMS's feedback keeps a too-high starting factor from
// filling the HPA (where the fixed-factor ECMS loses), and their runs close the energy audit.
#include "controllers/ecms.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "controllers/ems_case.hpp"
#include "core/units.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::ctl {
namespace {

struct Udds {
  EmsOptions o;
  VehicleConfig v;
  DriveCycle cycle;
  Udds()
      : v(load_vehicle("phhv", {"vehicle.mass_kg=7000"}, HHV_SOURCE_DIR "/data")),
        cycle(load_drive_cycle("udds", test::shared_data_dir() / "drive_cycles")) {
    o.plant.cap_demand = true;
    o.problem.pressure_points = 61;
    o.problem.displacement_points = 41;
    o.threads = 1;
  }
  EvaluatedRun run(const std::string& strategy, double factor_g_per_kWh = 0.0) {
    EmsOptions e = o;
    e.ecms.equivalence_factor = factor_g_per_kWh * units::kGramPerKWhToKgPerJ;
    EmsCase c(v, cycle, e);
    return simulate_strategy(c, e, strategy, nullptr);
  }
};

TEST(Ecms, ComesCloserToTheDpThanTheRuleOnUdds) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles");
  Udds u;
  EmsCase c(u.v, u.cycle, u.o);
  const EvaluatedRun dp = solve_dp(c, u.o);
  ASSERT_TRUE(dp.ok()) << dp.run.message;
  const EvaluatedRun rule = simulate_rule(c, u.o, make_schedule(c, u.o, &dp));
  const EvaluatedRun ecms = u.run("ecms"), aecms = u.run("aecms");
  ASSERT_TRUE(rule.ok() && ecms.ok() && aecms.ok()) << ecms.run.message << aecms.run.message;
  const double f_dp = dp.metrics.fuel_corrected;
  EXPECT_LT(ecms.metrics.fuel_corrected, rule.metrics.fuel_corrected);
  EXPECT_LT(aecms.metrics.fuel_corrected, rule.metrics.fuel_corrected);
  EXPECT_GT(ecms.metrics.fuel_corrected, f_dp);  // causal strategies cannot beat the optimum
  EXPECT_GT(aecms.metrics.fuel_corrected, f_dp);
  for (const EvaluatedRun* e : {&ecms, &aecms})
    EXPECT_LE(std::abs(e->metrics.audit.residual_relative), 1e-3) << e->run.source;
}

TEST(Ecms, AdaptiveFactorIsRobustToATooHighStartWhereTheFixedOneFillsTheHpa) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles");
  Udds u;
  const EvaluatedRun e150 = u.run("ecms", 150), e250 = u.run("ecms", 250);
  const EvaluatedRun a150 = u.run("aecms", 150), a250 = u.run("aecms", 250);
  ASSERT_TRUE(e150.ok() && e250.ok() && a150.ok() && a250.ok());
  // the fixed factor 250 g/kWh fills the HPA to its maximum and costs > 10 %
  EXPECT_NEAR(e250.metrics.p_final, u.v.hpa.pressure_max, 1e3);
  EXPECT_GT(e250.metrics.fuel_corrected, 1.10 * e150.metrics.fuel_corrected);
  // the adaptive one, started as high, stays within 3 % of its nominal run
  EXPECT_LT(a250.metrics.fuel_corrected, 1.03 * a150.metrics.fuel_corrected);
  EXPECT_LT(a250.metrics.p_final, u.v.hpa.pressure_max - 5e6);
}

TEST(Ecms, AdaptiveTargetHoldsItsShareOfTheUsableEnergyAtStandstill22MpaOnTheDefaultHpa) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles");
  Udds u;
  EmsCase c(u.v, u.cycle, u.o);
  EcmsOptions o = u.o.ecms;
  o.adaptive = true;
  EcmsStrategy a(o);
  const ctl::Run r = simulate(c.plant, a);
  ASSERT_TRUE(r.ok()) << r.message;
  // the target is highest at the lowest speed: E(P_ref) − η ½ M v², E(P_ref) = 0.276 E(P_max)
  const Accumulator& hpa = c.plant.hpa();
  const double e_ref = 0.276 * (hpa.energy(u.v.hpa.pressure_max) - hpa.energy(u.v.hpa.pressure_min));
  double highest = 0.0;
  ASSERT_EQ(r.extra_names.at(1), "energy_target");
  for (std::size_t k = 0; k < r.points.size(); ++k) highest = std::max(highest, r.extra[k * 2 + 1]);
  EXPECT_LE(highest, e_ref);
  EXPECT_GT(highest, 0.99 * e_ref);
  EXPECT_NEAR(hpa.pressure_from_energy(e_ref), 22.0e6, 0.05e6);  // the calibrated P_ref (header)
}

TEST(Ecms, OptionsNameTheRuleTheyBreak) {
  EcmsOptions o;
  o.adaptation_gain = -1;
  try {
    o.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "adaptation_gain = -1 must be >= 0");
  }
  o = EcmsOptions{};
  o.target_energy_share = 1.5;
  try {
    o.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "target_energy_share = 1.5 must be in [0, 1]");
  }
}

}  // namespace
}  // namespace hhv::ctl
