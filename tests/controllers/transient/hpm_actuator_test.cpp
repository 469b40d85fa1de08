// The HPM displacement control of eq (2.3)–(2.13): its step response and its steady state.
#include "controllers/transient/hpm_actuator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "controllers/transient/hybrid_system.hpp"
#include "core/error.hpp"

namespace hhv::transient {
namespace {

// The actuator alone under a displacement command step at t = 0.
class StepRig final : public HybridSystem {
 public:
  StepRig(HpmActuator a, double command) : actuator_(std::move(a)), command_(command) {}
  int size() const override { return HpmActuator::kStates; }
  void derivatives(double, std::span<const double> y, std::span<double> d) override {
    actuator_.derivatives(y, command_, d);
  }
  int event_count() const override { return 0; }
  void event_functions(double, std::span<const double>, std::span<double>) override {}
  int event_direction(int) const override { return 0; }
  bool handle_events(double, std::span<double>, std::span<const int>) override { return true; }
  void settle(double, std::span<double>) override {}
  std::vector<SignalInfo> signals() const override { return {{"x", "1"}, {"pc", "Pa"}}; }
  void sample(double, std::span<const double> y, std::span<const double>, std::span<double> v) override {
    v[0] = actuator_.displacement(y);
    v[1] = y[2] - y[3];
  }
  const HpmActuator& actuator() const { return actuator_; }

 private:
  HpmActuator actuator_;
  double command_;
};

double crossing(const Trajectory& run, double level) {
  for (std::size_t i = 1; i < run.time.size(); ++i)
    if (run.at(i - 1, 0) < level && run.at(i, 0) >= level)
      return run.time[i - 1] + (level - run.at(i - 1, 0)) / (run.at(i, 0) - run.at(i - 1, 0)) * (run.time[i] - run.time[i - 1]);
  return -1.0;
}

TEST(HpmActuator, FullStrokeStepRisesTenToNinetyPercentInAboutATenthOfASecond) {
  StepRig rig(HpmActuator(HpmActuatorParams{}), 1.0);
  std::vector<double> y0(HpmActuator::kStates);
  rig.actuator().rest_state(y0);
  IntegratorOptions opt;
  opt.absolute_tolerances = {1e-9, 1e-7, 1.0, 1.0, 1e-8, 1e-6};
  const Trajectory run = integrate(rig, y0, 0.0, 0.6, opt);
  const double t10 = crossing(run, 0.1), t90 = crossing(run, 0.9);
  ASSERT_GT(t10, 0.0);
  ASSERT_GT(t90, t10);
  // The figure docs/transient-control.md quotes; slower than the engine's 50 ms torque lag.
  RecordProperty("rise_10_90_s", std::to_string(t90 - t10));
  EXPECT_NEAR(t90 - t10, 0.10, 0.03) << "10-90 % rise " << t90 - t10 << " s";
  // Steady state: the angle holds the command; the chambers' difference holds the reset spring.
  const auto& p = rig.actuator().params();
  EXPECT_NEAR(run.at(run.time.size() - 1, 0), 1.0, 2e-3);
  EXPECT_NEAR(run.at(run.time.size() - 1, 1), p.reset_stiffness * p.angle_max / (p.piston_area * p.lever_arm), 0.02e6);
}

TEST(HpmActuator, RefusesAChamberSmallerThanThePistonStroke) {
  HpmActuatorParams p;
  p.chamber_volume = 1e-6;
  EXPECT_THROW(HpmActuator{p}, ParameterError);
}

}  // namespace
}  // namespace hhv::transient
