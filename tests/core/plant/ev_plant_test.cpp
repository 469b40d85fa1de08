// The ch. 7 vehicles' step physics (core/plant/ev_plant.hpp): the demand closes on the cycle's
// kinetic energy and road load, the IHV's hydraulics create no energy, its inner choices are minima.
#include "core/plant/ev_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/ev_config.hpp"
#include "core/vehicle.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::plant {
namespace {

DriveCycle wltc(std::size_t samples = 0) {
  const DriveCycle c = DriveCycle::from_csv(test::shared_data_dir() / "drive_cycles" / "wltc_class3b.csv");
  if (samples == 0 || samples >= c.samples()) return c;
  std::vector<double> t(c.time_s().begin(), c.time_s().begin() + static_cast<long>(samples));
  std::vector<double> v(c.speed_mps().begin(), c.speed_mps().begin() + static_cast<long>(samples));
  return DriveCycle("wltc_part", t, v);
}

TEST(EvPlant, WheelWorkOfTheDemandIsTheCyclesKineticEnergyPlusRoadLoad) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  const DriveCycle c = wltc();
  const EvPlant plant(load_ev_config("suv_cev"), c);
  double wheel = 0.0, road = 0.0;
  for (std::size_t k = 0; k < plant.num_steps(); ++k) {
    const EvStep& s = plant.step(k);
    wheel += s.wheel_torque * s.wheel_speed * s.dt;
    road += road_load_force(plant.config().vehicle, plant.config().vehicle.mass, s.speed_mean) * s.speed_mean * s.dt;
  }
  // the cycle starts and ends at rest: ΔKE = 0 and the wheels' work is the road load
  EXPECT_NEAR(wheel, road, 1e-9 * road);
  EXPECT_GT(road, 1e6);
}

TEST(EvPlant, CevTractionPowerIsMachinePowerPlusLossesAtEverySplit) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  const EvPlant plant(load_ev_config("suv_cev"), wltc());
  std::size_t checked = 0;
  for (std::size_t k = 0; k < plant.num_steps(); k += 7)
    for (double s : EvPlant::split_grid(5)) {
      const TractionPoint t = plant.traction(k, s);
      if (!t.feasible || plant.step(k).standstill) continue;
      const EvStep& st = plant.step(k);
      // battery = wheel work + brakes + machine and reducer losses (+ auxiliaries)
      const double rhs = st.wheel_torque * st.wheel_speed + t.brake_power + t.front.machine_loss +
                         t.rear.machine_loss + t.front.reducer_loss + t.rear.reducer_loss +
                         plant.config().auxiliary_power;
      EXPECT_NEAR(t.battery_power, rhs, 1e-6 * (std::abs(rhs) + 1e3)) << "step " << k << " share " << s;
      EXPECT_GE(t.front.machine_loss, 0.0);
      EXPECT_GE(t.rear.reducer_loss, -1e-9);
      ++checked;
    }
  EXPECT_GT(checked, 500u);
}

TEST(EvPlant, IhvStepShaftWorkIsTheExactStoredEnergyChangePlusLosses) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  const EvPlant plant(load_ev_config("suv_ihv"), wltc());
  const AccumulatorParams& hp = plant.config().hpa;
  const double n = static_cast<double>(plant.config().ihm_per_axle);
  std::size_t checked = 0;
  for (std::size_t k = 0; k < plant.num_steps(); k += 13)
    for (double p : {hp.pressure_min + 1e6, 0.5 * (hp.pressure_min + hp.pressure_max), hp.pressure_max - 2e6})
      for (double f : {-0.6, -0.1, 0.0, 0.3, 0.8}) {
        const IhvPoint r = f == 0.0 ? plant.ihv_step_chm_off(k, p) : plant.ihv_step(k, p, f * plant.oil_volume_step_max());
        if (!r.feasible) continue;
        const EvStep& st = plant.step(k);
        // oil into the HPA = CHM delivery − IHM draw, and Σ Δp_eff q Δt = ∫Δp dV exactly
        const double q = n * (r.ihm_front.flow + r.ihm_rear.flow) + r.chm.flow;
        EXPECT_NEAR(-q * st.dt, r.oil_volume_in, 1e-12 + 1e-9 * std::abs(r.oil_volume_in));
        const double stored = plant.hydraulic_energy(r.pressure_next) - plant.hydraulic_energy(p);
        const double shaft = n * (r.ihm_front.torque * r.ihm_front.speed + r.ihm_rear.torque * r.ihm_rear.speed) +
                             r.chm.torque * r.chm.speed;
        const double losses = n * (r.ihm_front.loss + r.ihm_rear.loss) + r.chm.loss;
        EXPECT_NEAR(-(shaft + losses) * st.dt, stored, 1e-6 * std::abs(stored) + 1e-3) << "step " << k;
        EXPECT_GE(losses, 0.0);
        ++checked;
      }
  EXPECT_GT(checked, 200u);
}

TEST(EvPlant, IhvInnerChoicesAreTheLeastBatteryPowerOfEveryExplicitChoice) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  const EvPlant plant(load_ev_config("suv_ihv"), wltc());
  const double p = 0.5 * (plant.config().hpa.pressure_min + plant.config().hpa.pressure_max);
  std::size_t checked = 0;
  for (std::size_t k = 0; k < plant.num_steps(); k += 29)
    for (double f : {-0.5, 0.2, 0.7}) {
      const double dv = f * plant.oil_volume_step_max();
      const IhvPoint best = plant.ihv_step(k, p, dv);
      double least = std::numeric_limits<double>::infinity();
      for (int split = 0; split < 3; ++split)
        for (int w = 0; w < static_cast<int>(plant.chm_speed_grid().size()); ++w) {
          const IhvPoint r = plant.ihv_step(k, p, dv, IhvChoice{split, w});
          if (r.feasible) least = std::min(least, r.battery_power);
        }
      ASSERT_EQ(best.feasible, least < std::numeric_limits<double>::infinity());
      if (!best.feasible) continue;
      EXPECT_EQ(best.battery_power, least) << "step " << k;
      ++checked;
    }
  EXPECT_GT(checked, 30u);
}

}  // namespace
}  // namespace hhv::plant
