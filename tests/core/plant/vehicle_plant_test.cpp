// The vehicle plant (core/plant/vehicle_plant.hpp): the idle HPM declutched (Table 4.1), the
// capability check, option checks, step tables shared between accumulator designs, and the engine's
// fuel between its drag torque and 0 N·m, and the energy of an HPA step in both forms.
#include "core/plant/vehicle_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "core/accumulator.hpp"
#include "core/drive_cycle.hpp"
#include "core/error.hpp"
#include "core/plant/batch.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::plant {
namespace {

VehicleConfig vehicle(const char* name, std::vector<std::string> set = {}) {
  set.insert(set.begin(), "vehicle.mass_kg=7000");
  return load_vehicle(name, set, HHV_SOURCE_DIR "/data");
}

// Table 4.1: in engine driving mode the HPM clutch is open. At x = 0 the HPM therefore neither
// drags (no torque), nor leaks (no flow: the pressure stays), nor adds its inertia to δ; at any
// x ≠ 0 it is engaged and does all three.
TEST(VehiclePlant, IdleHpmIsDeclutchedWithoutDragLeakOrInertia) {
  const DriveCycle nedc = nedc_cycle();
  const VehicleConfig v = vehicle("phhv");
  const VehiclePlant p(v, nedc);
  std::size_t k = 0;  // a moving step at 50 km/h cruise, within the HPM's speed range
  while (!(std::abs(p.steps()[k].mean_speed_mps - 50 / 3.6) < 0.01 && p.steps()[k].accel_mps2 == 0.0)) ++k;
  const StepPhysics s = p.step(k);
  const OperatingPoint idle = p.operating_point(s, 30e6, 0.0, 4);
  ASSERT_TRUE(idle.feasible) << idle.reason;
  EXPECT_FALSE(idle.hpm_engaged);
  EXPECT_EQ(idle.hpm_torque, 0.0);
  EXPECT_EQ(idle.hpm_flow, 0.0);
  EXPECT_EQ(idle.pressure_next, 30e6);
  EXPECT_EQ(idle.mode, DriveMode::EngineOnly);
  EXPECT_DOUBLE_EQ(idle.delta, rotational_inertia_factor(v.vehicle, v.driveline, 7000, 3, true, 0.0));
  const OperatingPoint working = p.operating_point(s, 30e6, 0.2, 4);
  ASSERT_TRUE(working.feasible) << working.reason;
  EXPECT_TRUE(working.hpm_engaged);
  EXPECT_GT(working.hpm_torque, 0.0);
  EXPECT_LT(working.pressure_next, 30e6);
  EXPECT_GT(working.delta, idle.delta);  // + (i_h i_f)² J_h / (M R_w²)
}

// A coupled engine asked for a torque between its drag T_drag(ω) and 0 runs at that torque and burns
// the Willans-line fuel ṁ_f(ω, 0)·(T_e − T_drag)/(−T_drag) (friction is not free), in the scalar
// and the batched form alike; the batched fuel is continuous where the fuel cut starts (T_drag).
// The original vehicle idles while declutched, so on a light deceleration the coupled engine that
// burns less than idle is the cheaper option: one-step cycles from 40, 60 and 80 km/h at −0.02 …
// −0.6 m/s².
TEST(VehiclePlant, CoupledEngineBetweenDragAndZeroTorqueBurnsTheWillansFuel) {
  const VehicleConfig v = vehicle("original");
  int found = 0;
  for (double kmh : {40.0, 60.0, 80.0})
    for (double a = -0.02; a > -0.6; a -= 0.02) {
      const VehiclePlant p(v, DriveCycle("coast", {0, 1}, {units::kmh_to_mps(kmh), units::kmh_to_mps(kmh) + a}));
      const EngineModel& e = p.engine();
      const StepPhysics s = p.step(0);
      for (std::size_t g = 0; g < p.gears(); ++g) {
        const OperatingPoint o = p.operating_point(s, 0.0, 0.0, static_cast<int>(g + 1));
        const double drag = s.engine_drag[g];
        if (!o.feasible || !o.engine_coupled || !(o.engine_torque < 0.0 && o.engine_torque > drag)) continue;
        ++found;
        ASSERT_GT(s.engine_speed[g], e.idle_speed()) << kmh << " km/h, a = " << a;
        const double willans = e.fuel_table()(s.engine_speed[g], 0.0) * ((o.engine_torque - drag) / -drag);
        EXPECT_GT(o.cost, 0.0) << kmh << " km/h, a = " << a;
        EXPECT_NEAR(o.fuel_rate, willans, 1e-12 * willans) << kmh << " km/h, a = " << a;
        const double hpm_wheel = 0.0;
        double fuel = 0.0;
        p.coupled_fuel(s, g, false, 1, &hpm_wheel, &fuel);
        EXPECT_NEAR(fuel, o.cost, 1e-12 * o.cost) << kmh << " km/h, a = " << a << ", gear " << g + 1;
        // wheel torques that put the engine 1e-9 of its drag either side of T_drag
        const double demand = s.wheel_demand(g, true, false), overrun = s.wheel_to_engine_overrun[g];
        const double around[2] = {demand - drag * (1.0 - 1e-9) / overrun, demand - drag * (1.0 + 1e-9) / overrun};
        double cut[2];
        p.coupled_fuel(s, g, false, 2, around, cut);
        EXPECT_NEAR(cut[0], 0.0, 1e-8 * e.fuel_table()(s.engine_speed[g], 0.0) * s.dt);
        EXPECT_EQ(cut[1], 0.0);
      }
    }
  EXPECT_GE(found, 20);
}

// J the LPA gas gives while the HPA's oil volume grows from 0 to v (∫P_LPA dV, polytropic).
double lpa_work(const LpaParams& l, double v) {
  const double k = l.polytropic_index;
  return l.pressure_precharge * l.gas_volume / (k - 1.0) * (1.0 - std::pow(l.gas_volume / (l.gas_volume + v), k - 1.0));
}

// An HPA step creates no energy: the HPM's shaft work plus its losses (torque loss at the step's
// mean Δp, leakage Δp_eff·Q_loss) is exactly the change of the energy stored in the HPA and the LPA
// (eq 2.16), pumping and motoring, small and full displacement, low and high pressure. With the
// torque at the start-of-step Δp it missed it by about half the step's pressure change over Δp
// (several per cent at full displacement).
TEST(VehiclePlant, HpaStepShaftWorkPlusHpmLossesIsTheExactStoredEnergyChange) {
  const VehicleConfig v = vehicle("phhv");
  const VehiclePlant p(v, nedc_cycle());
  std::size_t k = 0;  // a 50 km/h cruise step
  while (!(std::abs(p.steps()[k].mean_speed_mps - 50 / 3.6) < 0.01 && p.steps()[k].accel_mps2 == 0.0)) ++k;
  const StepPhysics s = p.step(k);
  ASSERT_TRUE(s.hpm_can_engage);
  const Accumulator& hpa = p.hpa();
  for (double p0 : {18e6, 30e6, 38e6}) {
    for (double x : {-1.0, -0.3, -0.02, 0.02, 0.3, 1.0}) {
      const OperatingPoint o = p.operating_point(s, p0, x, 4);
      ASSERT_TRUE(o.hpm_engaged);
      const double stored = hpa.energy(o.pressure_next) - hpa.energy(p0) -
                            (lpa_work(v.lpa, hpa.oil_volume(o.pressure_next)) - lpa_work(v.lpa, hpa.oil_volume(p0)));
      const double w = o.hpm_speed, dt = s.dt;
      const HpmPoint at_mean = p.hpm().evaluate(x, o.pressure_difference, w);
      const HpmPoint at_start = p.hpm().evaluate(x, pressure_difference(hpa, p.lpa(), p0), w);
      EXPECT_EQ(o.hpm_torque, at_mean.torque_shaft);
      EXPECT_EQ(o.hpm_flow, at_start.flow_from_hpa);
      const double losses = at_mean.torque_loss * w * dt + o.pressure_difference * at_start.flow_loss * dt;
      EXPECT_NEAR(o.hpm_torque * w * dt + losses, -stored, 1e-6 * std::abs(stored)) << p0 << " Pa, x = " << x;
      // and the operating point's Δp·q·Δt is the stored change
      EXPECT_NEAR(o.pressure_difference * o.hpm_flow * dt, -stored, 1e-9 * std::abs(stored));
      EXPECT_LT(o.pressure_difference, std::max(p0, o.pressure_next));
      EXPECT_GT(o.pressure_difference, std::min(p0, o.pressure_next) - 1.1e6);  // minus the LPA
    }
  }
}

// The batched form is the scalar HPA step: hpm_row's HPM wheel torque (at the mean Δp from the
// oil-volume table's work) matches operating_point's to 1e-10, its next pressure to the P(V) table's
// 2 Pa, on and between grid pressures, for every displacement of an 11-point grid.
TEST(VehiclePlant, BatchedHpmRowIsTheScalarHpaStep) {
  const VehiclePlant p(vehicle("phhv"), nedc_cycle());
  std::vector<double> pressure;
  for (double q = 17e6; q <= 40e6; q += 0.37e6) pressure.push_back(q);
  const std::size_t S = pressure.size();
  std::vector<double> oil(S), dp(S), buffer(HpmLinear::kDoublesPerState * S), wheel(S), next(S);
  p.accumulator_state(S, pressure.data(), oil.data(), dp.data());
  const HpmLinear coef(buffer.data(), S);
  int compared = 0;
  for (std::size_t k : {20ul, 30ul, 45ul, 1100ul}) {  // ECE acceleration, cruise, braking; EUDC
    const StepPhysics s = p.step(k);
    if (!s.hpm_can_engage) continue;
    p.hpm_linear_coefficients(s, S, oil.data(), dp.data(), coef);
    for (int i = -5; i <= 5; ++i) {
      if (i == 0) continue;
      const double x = i / 5.0;
      p.hpm_row(s, x, S, coef, oil.data(), wheel.data(), next.data());
      for (std::size_t j = 0; j < S; ++j) {
        const OperatingPoint o = p.operating_point(s, pressure[j], x, 2);
        if (!(o.pressure_next >= 17e6 && o.pressure_next <= 40e6)) continue;
        ++compared;
        EXPECT_NEAR(wheel[j], o.hpm_wheel_torque, 1e-10 * std::abs(o.hpm_wheel_torque)) << k << " " << x << " " << j;
        EXPECT_NEAR(next[j], o.pressure_next, 2.0) << k << " " << x << " " << j;
      }
    }
  }
  EXPECT_GT(compared, 300);
}

// PlantOptions::braking: on a braking step the HPM may brake at most regen_force_limit of the
// braking force (the declutched demand with the HPM clutched), in the scalar and the batched form
// alike; traction steps and "ideal" are not limited.
TEST(VehiclePlant, BrakingConstraintLimitsTheHpmOnBrakingStepsInBothForms) {
  const DriveCycle nedc = nedc_cycle();
  PlantOptions o;
  o.braking = BrakingConstraint::kRearLock;
  const VehiclePlant p(vehicle("phhv"), nedc, o), ideal(vehicle("phhv"), nedc);
  const double R = p.vehicle().vehicle.wheel_radius;
  std::vector<double> pressure;
  for (double q = 18e6; q <= 34e6; q += 1e6) pressure.push_back(q);
  const std::size_t S = pressure.size();
  std::vector<double> oil(S), dp(S), buffer(HpmLinear::kDoublesPerState * S), wheel(S), next(S);
  p.accumulator_state(S, pressure.data(), oil.data(), dp.data());
  const HpmLinear coef(buffer.data(), S);
  int limited = 0, allowed = 0;
  for (std::size_t k = 0; k < p.num_steps(); ++k) {
    const StepPhysics s = p.step(k);
    EXPECT_EQ(ideal.step(k).regen_wheel_torque_min, -kInf);
    const double demand = s.wheel_demand(0, false, true);
    if (!s.hpm_can_engage || demand >= 0.0) {
      EXPECT_EQ(s.regen_wheel_torque_min, -kInf) << k;
      continue;
    }
    EXPECT_DOUBLE_EQ(s.regen_wheel_torque_min, -regen_force_limit(o.braking, {}, p.braking(), -demand / R) * R);
    p.hpm_linear_coefficients(s, S, oil.data(), dp.data(), coef);
    for (double x : {-1.0, -0.6, -0.3, -0.1}) {
      p.hpm_row(s, x, S, coef, oil.data(), wheel.data(), next.data());
      for (std::size_t j = 0; j < S; ++j) {
        const OperatingPoint q = p.operating_point(s, pressure[j], x, 2);
        if (std::abs(wheel[j] - s.regen_wheel_torque_min) < 1e-6 * R) continue;  // on the line: rounding
        if (wheel[j] < s.regen_wheel_torque_min) {
          ++limited;
          EXPECT_FALSE(q.feasible) << k << " " << x;
          EXPECT_EQ(q.reason, "regenerative braking beyond the braking constraint");
          EXPECT_GT(next[j], p.pressure_max()) << k << " " << x;  // the batched form: outside, infeasible
        } else if (q.feasible) {
          ++allowed;
          EXPECT_NEAR(next[j], q.pressure_next, 2.0);
        }
      }
    }
    // the causal strategies' most negative displacement respects the constraint
    const double xmax = p.max_pump_displacement(s, 30e6);
    EXPECT_GE(p.hpm_wheel_torque(s, 30e6, xmax), s.regen_wheel_torque_min * (1.0 + 1e-7)) << k;
  }
  EXPECT_GT(limited, 100);
  EXPECT_GT(allowed, 100);
}

TEST(VehiclePlant, CapabilityCheckNamesTheFirstStepBeyondEnginePlusHpm) {
  // 0 → 50 km/h in 2 s (7 m/s²) is beyond engine + HPM
  const DriveCycle hard("hard", {0, 1, 2, 3, 4},
                        {0, 0, units::kmh_to_mps(25), units::kmh_to_mps(50), units::kmh_to_mps(50)});
  const auto why = VehiclePlant(vehicle("phhv"), hard).capability_check();
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("step 1 "), std::string::npos) << *why;
  EXPECT_NE(why->find("above the engine + HPM capability"), std::string::npos) << *why;
  EXPECT_FALSE(VehiclePlant(vehicle("phhv"), ece15_cycle()).capability_check().has_value());
}

TEST(VehiclePlant, RejectsAnEmptyPressureRange) {
  PlantOptions o;
  o.pressure_min = 40e6;
  o.pressure_max = 17e6;
  try {
    VehiclePlant(vehicle("phhv"), ece15_cycle(), o);
    ADD_FAILURE() << "no error for P_min > P_max";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "pressure_min = 40 MPa must be < pressure_max = 17 MPa");
  }
}

// A StepTable shared between accumulator designs (design/evaluate.cpp) changes no bit of the step
// physics or of an operating point, and is refused for a vehicle whose physics would differ.
TEST(VehiclePlant, SharedStepTableGivesTheSameBitsAndIsRefusedForAnotherVehicle) {
  const DriveCycle nedc = nedc_cycle();
  PlantOptions o;
  o.cap_demand = true;
  const VehiclePlant first(vehicle("phhv"), nedc, o);
  const auto table = first.step_table();
  EXPECT_GT(first.capped_steps().size(), 10u);
  const VehicleConfig other_hpa = vehicle("phhv", {"hpa.pressure_min_MPa=12", "hpa.gas_volume_L=90"});
  const VehiclePlant fresh(other_hpa, nedc, o);
  const VehiclePlant shared(other_hpa, nedc, o, table);
  EXPECT_EQ(shared.step_table(), table);
  EXPECT_EQ(shared.capped_steps(), fresh.capped_steps());
  for (std::size_t k = 0; k < nedc.steps().size(); ++k) {
    const StepPhysics a = fresh.step(k), b = shared.step(k);
    ASSERT_EQ(std::memcmp(a.demand, b.demand, sizeof a.demand), 0) << "step " << k;
    ASSERT_EQ(std::memcmp(a.fuel_row, b.fuel_row, sizeof a.fuel_row), 0) << "step " << k;
    ASSERT_EQ(std::memcmp(a.engine_torque_max, b.engine_torque_max, sizeof a.engine_torque_max), 0) << "step " << k;
    ASSERT_EQ(a.accel, b.accel);
    ASSERT_EQ(a.hpm_speed, b.hpm_speed);
    const OperatingPoint oa = fresh.operating_point(a, 25e6, -0.3, 3), ob = shared.operating_point(b, 25e6, -0.3, 3);
    ASSERT_EQ(oa.cost, ob.cost);
    ASSERT_EQ(oa.pressure_next, ob.pressure_next);
  }
  EXPECT_THROW(VehiclePlant(vehicle("phhv", {"vehicle.mass_kg=9000"}), nedc, o, table), std::invalid_argument);
  EXPECT_THROW(VehiclePlant(other_hpa, nedc, PlantOptions{}, table), std::invalid_argument);
  EXPECT_THROW(VehiclePlant(other_hpa, ece15_cycle(), o, table), std::invalid_argument);
  EXPECT_THROW(VehiclePlant(vehicle("phhv", {"hpm.gear_ratio=2.2"}), nedc, o, table), std::invalid_argument);
  PlantOptions idle = o;
  idle.engine_stop = EngineStopPolicy::Idle;
  EXPECT_THROW(VehiclePlant(other_hpa, nedc, idle, table), std::invalid_argument);
}

}  // namespace
}  // namespace hhv::plant
