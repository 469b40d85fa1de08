// The receding-horizon DP (controllers/mpc.hpp): with the whole cycle as its preview and the full
// DP's grids it is the DP (Bellman), step by step; with a 20 s preview it ends in the DP's final
// window, costs no less than the DP, closes the energy audit, and gives the same bits on one or two
// threads; bad options name themselves. ECE-15 (built in) in 2 s steps at 7000 kg on coarse grids.
#include "controllers/mpc.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "controllers/ems_case.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

namespace hhv::ctl {
namespace {

struct Ece15 {
  EmsOptions o;
  VehicleConfig v = load_vehicle("phhv", {"vehicle.mass_kg=7000"}, HHV_SOURCE_DIR "/data");
  DriveCycle cycle = load_drive_cycle("ece15").resampled(2.0);  // 98 steps
  Ece15() {
    o.plant.cap_demand = true;
    o.problem.pressure_points = 41;
    o.problem.displacement_points = 15;
    o.mpc.horizon_pressure_points = 41;
    o.mpc.horizon_displacement_points = 15;
    o.threads = 1;
  }
};

TEST(Mpc, WithTheWholeCycleAsPreviewItIsTheDpStepByStep) {
  Ece15 t;
  t.o.mpc.horizon_s = 1e6;  // every step's sub-problem is the DP's tail [k, N)
  // The DP moves its pressure through the plant's oil-volume table, the simulator through the exact
  // accumulator: at the default 8192 nodes their pressures part by ~1 Pa and the fuel by 1.6e-8; a
  // finer table leaves 0.05 Pa and 3e-10.
  t.o.plant.pressure_table_points = 1 << 16;
  EmsCase c(t.v, t.cycle, t.o);
  const EvaluatedRun dp = solve_dp(c, t.o);
  const EvaluatedRun mpc = simulate_strategy(c, t.o, "mpc", nullptr);
  ASSERT_TRUE(dp.ok() && mpc.ok()) << dp.run.message << mpc.run.message;
  ASSERT_EQ(mpc.run.points.size(), dp.run.points.size());
  for (std::size_t k = 0; k < dp.run.points.size(); ++k) {
    const OperatingPoint &a = mpc.run.points[k], &b = dp.run.points[k];
    ASSERT_EQ(a.hpm_displacement, b.hpm_displacement) << "step " << k;
    ASSERT_EQ(VehiclePlant::mode_of(a), VehiclePlant::mode_of(b)) << "step " << k;
    ASSERT_NEAR(mpc.run.pressure[k + 1], dp.run.pressure[k + 1], 1e-6 * c.plant.pressure_max()) << "step " << k;
  }
  EXPECT_NEAR(mpc.metrics.fuel, dp.metrics.fuel, 1e-9 * dp.metrics.fuel);
}

TEST(Mpc, ATwentySecondPreviewEndsInTheDpWindowAboveTheDpAndClosesTheAudit) {
  Ece15 t;
  EmsCase c(t.v, t.cycle, t.o);
  const EvaluatedRun dp = solve_dp(c, t.o);
  const EvaluatedRun mpc = simulate_strategy(c, t.o, "mpc", nullptr);
  ASSERT_TRUE(dp.ok() && mpc.ok()) << dp.run.message << mpc.run.message;
  EXPECT_GE(mpc.metrics.p_final, dp.dp.window.lo - 1e-6);
  EXPECT_LE(mpc.metrics.p_final, dp.dp.window.hi + 1e-6);
  EXPECT_GT(mpc.metrics.fuel, dp.metrics.fuel);
  EXPECT_LT(mpc.metrics.fuel, 1.10 * dp.metrics.fuel);
  EXPECT_LE(std::abs(mpc.metrics.audit.residual_relative), 1e-3);
  const std::size_t horizon_steps = 10;  // 20 s of 2 s steps
  EXPECT_EQ(mpc.run.extra[0], static_cast<double>(horizon_steps));  // signal horizon_steps of step 0
}

TEST(Mpc, SameBitsOnOneAndTwoThreads) {
  Ece15 t;
  t.o.mpc = MpcOptions{.horizon_s = 10};  // the default grids: the sub-DP's states in 6 blocks
  EmsCase c(t.v, t.cycle, t.o);
  const EvaluatedRun one = simulate_strategy(c, t.o, "mpc", nullptr);
  t.o.threads = 2;
  const EvaluatedRun two = simulate_strategy(c, t.o, "mpc", nullptr);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(one.metrics.fuel, two.metrics.fuel);
  EXPECT_EQ(one.run.pressure, two.run.pressure);
}

TEST(Mpc, OptionsNameTheRuleTheyBreak) {
  const auto message = [](MpcOptions o) {
    try {
      MpcStrategy s(o, {}, 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  MpcOptions o;
  o.horizon_s = 0;
  EXPECT_EQ(message(o), "horizon_s = 0 must be > 0");
  o = {};
  o.horizon_displacement_points = 40;
  EXPECT_EQ(message(o), "horizon_displacement_points = 40 must be odd and >= 3");
  o = {};
  o.terminal_factor = -100 * units::kGramPerKWhToKgPerJ;
  EXPECT_EQ(message(o), "terminal_factor = -100 g/kWh must be >= 0");
}

}  // namespace
}  // namespace hhv::ctl
