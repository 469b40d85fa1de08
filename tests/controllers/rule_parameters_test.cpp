// The rule's thresholds (controllers/rule_based.hpp, RuleParameters) and their frozen file
// (controllers/rule_parameters_file.hpp): the thesis's values reproduce the rule as it was before
// they became parameters, bit for bit; the braking share reaches the rear-lock line exactly; the
// shift offsets move the lines; the file round-trips and names a bad key; a calibrated rule closes
// the energy audit.
#include "controllers/rule_based.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "controllers/ems_case.hpp"
#include "controllers/rule_parameters_file.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::ctl {
namespace {

struct UddsRule {
  EmsOptions o;
  VehicleConfig v;
  DriveCycle cycle;
  UddsRule()
      : v(load_vehicle("phhv", {"vehicle.mass_kg=7000"}, HHV_SOURCE_DIR "/data")),
        cycle(load_drive_cycle("udds", test::shared_data_dir() / "drive_cycles")) {
    o.plant.cap_demand = true;
    o.plant.braking = BrakingConstraint::kRearLock;
    o.rule.schedule = "economic";  // no DP: the rule alone, ~10 ms
  }
  EvaluatedRun run(const RuleParameters& p) {
    EmsCase c(v, cycle, o);
    return simulate_rule(c, make_schedule(c, o, nullptr), p, "rule-opt");
  }
};

// `hhv simulate --strategy rule --cycle udds --mass 7000 --schedule economic --cap-demand --braking bd`
// before the thresholds were parameters (commit 2e23185): fuel_g 1745.0076626381442, 202 shifts.
// A change of the plant moves these; refresh them from that command on the parent commit.
TEST(RuleParameters, TheThesisDefaultsReproduceTheRuleBitForBit) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/udds.csv");
  UddsRule u;
  const EvaluatedRun r = u.run(RuleParameters{});
  ASSERT_TRUE(r.ok()) << r.run.message;
  EXPECT_EQ(r.metrics.fuel * 1e3, 1745.0076626381442);
  EXPECT_EQ(r.metrics.shift_count, 202u);
}

TEST(RuleParameters, RegenShareMovesTheSplitToTheRearLockLine) {
  const VehicleConfig v = load_vehicle("phhv", {"vehicle.mass_kg=7000"}, HHV_SOURCE_DIR "/data");
  const VehiclePlant plant(v, load_drive_cycle("ece15"));
  const BrakingGeometry& g = plant.braking();
  const RegenBrakingRule rule;
  for (double z : {0.05, 0.15, 0.3, 0.9}) {
    const BrakeAllocation a = allocate_braking(rule, g, z * g.weight);
    const double bd = regen_force_limit(BrakingConstraint::kRearLock, rule, g, a.total);
    const BrakeAllocation none = toward_rear_lock(a, rule, g, 0.0), half = toward_rear_lock(a, rule, g, 0.5),
                          full = toward_rear_lock(a, rule, g, 1.0);
    EXPECT_EQ(none.regen, a.regen);
    EXPECT_EQ(full.regen, bd) << z;
    EXPECT_EQ(full.rear_mech, 0.0) << z;  // line BD: no rear mechanical brake
    EXPECT_NEAR(half.regen, 0.5 * (a.regen + bd), 1e-9 * a.total) << z;
    EXPECT_GE(bd, a.regen) << z;
    for (const BrakeAllocation* b : {&half, &full}) {
      EXPECT_NEAR(b->front + b->rear_mech + b->regen, a.total, 1e-9 * a.total) << z;
      EXPECT_GE(b->front, -1e-9 * a.total) << z;
    }
  }
}

// Engine starts (engine off → running between consecutive steps) of a run.
int engine_starts(const EvaluatedRun& r) {
  int n = 0;
  for (std::size_t k = 1; k < r.run.points.size(); ++k)
    n += r.run.points[k].engine_coupled && !r.run.points[k - 1].engine_coupled;
  return n;
}

// Held for 20 s after it was needed, the engine starts less often on UDDS (a braking still stops it); with an assist margin the
// HPM assists the engine less, so the HPA's lowest pressure while the engine drives is higher.
TEST(RuleParameters, EngineHoldCutsStartsAndTheAssistMarginKeepsPressureForLaunches) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/udds.csv");
  UddsRule u;
  RuleParameters held, margin;
  held.engine_hold_s = 20.0;
  margin.assist_margin = 5e6;
  const EvaluatedRun thesis = u.run(RuleParameters{}), h = u.run(held), m = u.run(margin);
  ASSERT_TRUE(thesis.ok() && h.ok() && m.ok());
  EXPECT_LE(engine_starts(h), engine_starts(thesis) - 8) << engine_starts(h) << " vs " << engine_starts(thesis);  // 45 vs 56
  const auto lowest_hybrid = [](const EvaluatedRun& r) {
    double lo = 1e9;
    for (std::size_t k = 0; k < r.run.points.size(); ++k)
      if (r.run.points[k].engine_coupled && r.run.points[k].hpm_displacement > 0.0) lo = std::min(lo, r.run.pressure[k]);
    return lo;
  };
  EXPECT_LT(lowest_hybrid(thesis), 18.0e6 + 0.1e6);  // P_min 17 MPa + the 1 MPa reserve
  EXPECT_GE(lowest_hybrid(m), 17.0e6 + 1e6 + 5e6 - 0.5e6);
}

TEST(RuleParameters, ShiftOffsetsMoveTheLinesAndKeepDownBelowUp) {
  const ShiftSchedule s("s", {0.0, 1.0}, {{5.0, 8.0}}, {{4.0, 6.0}});
  const ShiftSchedule t = s.shifted(1.0, -0.5);
  EXPECT_EQ(t.up()[0], (std::vector<double>{6.0, 9.0}));
  EXPECT_EQ(t.down()[0], (std::vector<double>{3.5, 5.5}));
  const ShiftSchedule c = s.shifted(-3.0, 2.0);  // down pushed above up: held at up
  EXPECT_EQ(c.up()[0], (std::vector<double>{2.0, 5.0}));
  EXPECT_EQ(c.down()[0], (std::vector<double>{2.0, 5.0}));
}

TEST(RuleParametersFile, RoundTripsAndNamesABadKey) {
  RuleParametersFile f;
  f.parameters.pressure_reserve = 2.5e6;
  f.parameters.assist_margin = 1.5e6;
  f.parameters.engine_hold_s = 12.0;
  f.parameters.hpm_only_speed_max = units::kmh_to_mps(40.0);
  f.parameters.hpm_only_displacement_max = 0.6;
  f.parameters.engine_load_min = 0.3;
  f.parameters.upshift_offset = units::kmh_to_mps(2.0);
  f.parameters.downshift_offset = units::kmh_to_mps(-1.0);
  f.parameters.regen_share = 1.0;
  f.calibration.cycles = {"a", "b"};
  f.calibration.mass_kg = 7000;
  f.calibration.braking = "bd";
  const std::string text = to_toml(f, {"header"});
  EXPECT_EQ(text.rfind("# header\n", 0), 0u);
  const RuleParametersFile back = parse_rule_parameters(text, "t.toml");
  EXPECT_NEAR(back.parameters.hpm_only_speed_max, f.parameters.hpm_only_speed_max, 1e-12);
  EXPECT_NEAR(back.parameters.upshift_offset, f.parameters.upshift_offset, 1e-12);
  EXPECT_EQ(back.parameters.regen_share, 1.0);
  EXPECT_NEAR(back.parameters.assist_margin, 1.5e6, 1e-6);
  EXPECT_EQ(back.parameters.engine_hold_s, 12.0);
  EXPECT_EQ(back.calibration.cycles, f.calibration.cycles);

  std::string bad = text;
  bad.replace(bad.find("regen_share = 1"), 15, "regen_share = 2");
  try {
    parse_rule_parameters(bad, "t.toml");
    ADD_FAILURE() << "regen_share = 2 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.toml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rule.regen_share"), std::string::npos) << e.what();
  }
  std::string missing = text;
  missing.erase(missing.find("engine_load_min"), missing.find('\n', missing.find("engine_load_min")) -
                                                     missing.find("engine_load_min") + 1);
  EXPECT_THROW(parse_rule_parameters(missing, "t.toml"), InputError);
}

TEST(RuleParametersFile, TheFrozenRuleOptParsesAndItsRunClosesTheEnergyAudit) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/udds.csv");
  const RuleParametersFile f = read_rule_parameters(HHV_SOURCE_DIR "/data/ems/rule_opt.toml");
  EXPECT_FALSE(f.calibration.cycles.empty());
  EXPECT_LT(f.calibration.objective_calibrated, f.calibration.objective_thesis);
  UddsRule u;
  const EvaluatedRun r = u.run(f.parameters), thesis = u.run(RuleParameters{});
  ASSERT_TRUE(r.ok()) << r.run.message;
  EXPECT_LE(std::abs(r.metrics.audit.residual_relative), 1e-3);
  EXPECT_EQ(r.run.source, "rule-opt");
  EXPECT_LT(r.metrics.fuel_corrected, thesis.metrics.fuel_corrected);
}

}  // namespace
}  // namespace hhv::ctl
