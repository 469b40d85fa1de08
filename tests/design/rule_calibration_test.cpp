// The rule's calibration (design/rule_calibration.hpp) on a short training cycle with coarse DP
// grids: it lowers the training objective below the thesis's thresholds, the result's objective is
// what its parameters give when evaluated again (frozen = reproducible), and the same inputs give
// the same bits.
#include "design/rule_calibration.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::design {
namespace {

struct Ece15 {
  VehicleConfig v = load_vehicle("phhv", {"vehicle.mass_kg=7000"}, HHV_SOURCE_DIR "/data");
  std::vector<DriveCycle> cycles{load_drive_cycle("ece15")};
  RuleCalibrationOptions o;
  Ece15() {
    o.ems.plant.braking = BrakingConstraint::kRearLock;
    o.ems.plant.cap_demand = true;
    o.ems.problem.pressure_points = 61;
    o.ems.problem.displacement_points = 41;
    o.ems.threads = 1;
    o.global_evaluations = 40;
    o.local_evaluations = 20;
  }
};

TEST(RuleCalibration, LowersTheTrainingObjectiveAndItsResultReproduces) {
  Ece15 e;
  std::size_t calls = 0;
  e.o.progress = [&](const RuleCalibrationProgress&) { ++calls; };
  const RuleCalibrationResult r = calibrate_rule(e.v, e.cycles, e.o);
  EXPECT_GT(r.objective_thesis, 0.0);  // the thesis's rule is above the DP
  EXPECT_LT(r.objective, r.objective_thesis - 0.005) << r.status;
  EXPECT_EQ(r.evaluations, 1 + 40 + 20);
  EXPECT_EQ(calls, static_cast<std::size_t>(r.evaluations) + 1);
  ASSERT_EQ(r.cycles.size(), 1u);
  EXPECT_NEAR(r.cycles[0].calibrated_g / r.cycles[0].dp_g - 1.0, r.objective, 1e-12);
  EXPECT_EQ(rule_objective(e.v, e.cycles, e.o.ems, r.parameters), r.objective);
  EXPECT_EQ(rule_objective(e.v, e.cycles, e.o.ems, ctl::RuleParameters{}), r.objective_thesis);
  const RuleCalibrationResult again = calibrate_rule(e.v, e.cycles, e.o);
  EXPECT_EQ(again.parameters, r.parameters);
}

TEST(RuleCalibration, BadOptionsAreNamed) {
  Ece15 e;
  e.o.local_evaluations = -1;
  EXPECT_THROW(calibrate_rule(e.v, e.cycles, e.o), InputError);
  EXPECT_THROW(calibrate_rule(e.v, {}, Ece15().o), InputError);
}

}  // namespace
}  // namespace hhv::design
