// The mode switch of thesis ch. 5 on the default PHHV scenario: its phases, its energy balance, the
// LQR weight's trends of Fig. 5.10, the feedback of Fig. 5.8 and its refusals.
#include "controllers/transient/mode_switch.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::transient {
namespace {

VehicleConfig phhv() { return load_vehicle("phhv"); }

TEST(ModeSwitch, DefaultScenarioRunsTheFivePhasesInOrderAndEndsOnTheEngine) {
  const ModeSwitchOptions defaults;
  const ModeSwitchRun run = simulate_mode_switch(phhv(), defaults);
  ASSERT_EQ(run.status, ModeSwitchStatus::kCompleted) << run.message;
  ASSERT_EQ(run.phases.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(static_cast<int>(run.phases[k].phase), k + 1);
    EXPECT_LT(run.phases[k].start, run.phases[k].end);
    if (k > 0) {
      EXPECT_DOUBLE_EQ(run.phases[k].start, run.phases[k - 1].end);
    }
  }
  // The torque transfer lasts its designed Δt_4; the engine clutch ends stuck, the HPM clutch open.
  EXPECT_NEAR(run.phases[3].end - run.phases[3].start, run.options.torque_transfer_time, 1e-9);
  bool locked = false, hpm_open = false;
  for (const auto& e : run.events) {
    locked |= e.what == "engine_clutch locks" && e.time > run.phases[3].start;
    hpm_open |= e.what == "hpm_clutch breaks away";
  }
  EXPECT_TRUE(locked);
  EXPECT_TRUE(hpm_open);
  // The vehicle keeps accelerating through the switch (Fig. 5.7(f)).
  const auto v = run.trajectory.column("vehicle_speed_m_per_s");
  EXPECT_GT(v.back(), v[static_cast<std::size_t>(run.phases[1].start * 1000.0)]);
  EXPECT_LT(run.metrics.max_speed_error, 1.0 / 3.6);  // within 1 km/h of eq (5.28)
}

TEST(ModeSwitch, InputWorkBalancesStoredEnergyDampingAndFrictionToOnePartPerMillion) {
  ModeSwitchOptions o;
  o.integrator.relative_tolerance = 1e-9;
  o.integrator.absolute_tolerance = 1e-9;
  const ModeSwitchRun run = simulate_mode_switch(phhv(), o);
  ASSERT_EQ(run.status, ModeSwitchStatus::kCompleted) << run.message;
  EXPECT_LT(std::abs(run.metrics.energy_residual_relative), 1e-6);
}

TEST(ModeSwitch, LargerRGivesALongerSwitchMoreClutchWorkAndMoreHydraulicEnergy) {
  // Thesis Fig. 5.10: a larger r slows the clutch, so the switch takes longer, the clutch slips
  // longer and the HPM works longer.
  std::vector<ModeSwitchMetrics> m;
  for (double r : {0.1, 1.0, 10.0}) {
    ModeSwitchOptions o;
    o.r = r;
    const ModeSwitchRun run = simulate_mode_switch(phhv(), o);
    ASSERT_EQ(run.status, ModeSwitchStatus::kCompleted) << run.message;
    m.push_back(run.metrics);
  }
  for (std::size_t k = 1; k < m.size(); ++k) {
    EXPECT_GT(m[k].duration, m[k - 1].duration);
    EXPECT_GT(m[k].clutch_work, m[k - 1].clutch_work);
    EXPECT_GT(m[k].hydraulic_energy, m[k - 1].hydraulic_energy);
  }
}

TEST(ModeSwitch, SpeedFeedbackKeepsTheVehicleCloserToTheTargetSpeedThanFeedForwardAlone) {
  ModeSwitchOptions with, without;
  without.speed_feedback = false;
  const auto a = simulate_mode_switch(phhv(), with), b = simulate_mode_switch(phhv(), without);
  ASSERT_EQ(a.status, ModeSwitchStatus::kCompleted);
  ASSERT_EQ(b.status, ModeSwitchStatus::kCompleted);
  EXPECT_LT(a.metrics.max_speed_error, b.metrics.max_speed_error);
}

TEST(ModeSwitch, AnEngineThatNeverReachesItsIgnitionSpeedIsInfeasibleAndSaysWhen) {
  ModeSwitchOptions o;
  o.ignition_speed = 400.0;  // 3800 rpm, above the clutch speed
  const ModeSwitchRun run = simulate_mode_switch(phhv(), o);
  EXPECT_EQ(run.status, ModeSwitchStatus::kInfeasible);
  EXPECT_NE(run.message.find("does not reach its ignition speed"), std::string::npos) << run.message;
}

TEST(ModeSwitch, RefusesNegativeWeightsAndAnHpaUsedUpAtTheStart) {
  ModeSwitchOptions negative_r, negative_q22, used_up;
  negative_r.r = -1.0;
  EXPECT_THROW(simulate_mode_switch(phhv(), negative_r), ParameterError);
  negative_q22.q22 = -5.0;
  EXPECT_THROW(simulate_mode_switch(phhv(), negative_q22), ParameterError);
  used_up.initial_pressure = 18e6;  // below the 19 MPa at which the HPA counts as used up
  EXPECT_THROW(simulate_mode_switch(phhv(), used_up), ParameterError);
}

}  // namespace
}  // namespace hhv::transient
