// The forward simulator and the rule-based EMS (controllers/simulator.hpp, rule_based.hpp; thesis
// §3.3–3.5) on the DP's plant: every simulated step's wheel torque is eq (2.1)–(2.2) with the δ of
// the clutch states it reports, the plant's bookkeeping balance closes, the torque-allocation rules hold step by
// step, eq (3.17) with the thesis's numbers, the run evaluation's shift and gear definitions, and
// DP is a lower bound of the rule-based fuel on the same plant.
#include "controllers/simulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "controllers/rule_based.hpp"
#include "controllers/run_evaluation.hpp"
#include "core/drive_cycle.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"
#include "core/vehicle_config.hpp"
#include "dp/problems/vehicle_problem.hpp"
#include "dp/solver.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::ctl {
namespace {

VehicleConfig vehicle(const char* name, double mass = 7000) {
  return load_vehicle(name, {"vehicle.mass_kg=" + std::to_string(mass)}, HHV_SOURCE_DIR "/data");
}

dp::VehicleProblemOptions coarse(std::size_t np = 61, std::size_t nd = 21) {
  dp::VehicleProblemOptions o;
  o.pressure_points = np;
  o.displacement_points = nd;
  return o;
}

// The plant (capped: the NEDC's 120 km/h is beyond this 7000 kg truck) and a DP problem over it.
struct Case {
  VehiclePlant plant;
  dp::VehicleProblem problem;
  explicit Case(const VehicleConfig& v, const DriveCycle& c, dp::VehicleProblemOptions o = coarse())
      : plant(v, c,
              [] {
                plant::PlantOptions po;
                po.cap_demand = true;
                return po;
              }()),
        problem(plant, o) {}
};

// A DP trajectory on the problem: PHHV end window [lo, lo + 0.2 MPa], and its stage fuel.
dp::DpTrajectory solve(const dp::VehicleProblem& pb, double p0, double lo) {
  dp::DpOptions o;
  if (pb.plant().has_hydraulics()) {
    o.boundary = dp::BoundaryMethod::kLine;
    o.final_state.window_lo = {lo};
    o.final_state.window_hi = {std::min(lo + 0.2e6, pb.state_grid().axis(0).hi())};
  }
  dp::DpSolver<dp::VehicleProblem> s(pb, o);
  const dp::DpResult& r = s.solve(std::vector<double>{p0}, pb.initial_mode());
  EXPECT_TRUE(r.ok()) << r.message;
  return r.trajectory;
}

// The DP's run from p0 to the window [lo, lo + 0.2 MPa], as the one evaluation sees it.
Run dp_run(const dp::VehicleProblem& pb, double p0, double lo) {
  const dp::DpTrajectory tr = solve(pb, p0, lo);
  std::vector<double> fuel(tr.steps);
  for (std::size_t k = 0; k < tr.steps; ++k) fuel[k] = pb.fuel_of_stage(tr.stage_cost[k], tr.mode[k], tr.mode[k + 1]);
  return run_from_dp(pb.plant(), tr, fuel);
}

// Eq (2.1)–(2.2) from the component functions, independent of the plant's step tables: every
// simulated step's wheel torque is (δ M a + F_L(v)) R_w with δ of the clutch states the step
// reports (engine coupled or not, HPM engaged or not) and a the (capped) acceleration.
TEST(Simulator, EveryStepsWheelTorqueIsEq21WithTheReportedClutchStates) {
  for (const char* name : {"phhv", "original"}) {
    const VehicleConfig v = vehicle(name);
    const Case c(v, nedc_cycle());
    RuleBasedStrategy s(economic_schedule(c.plant));
    const ctl::Run r = simulate(c.plant, s);
    ASSERT_TRUE(r.ok()) << r.message;
    const auto& steps = c.plant.steps();
    int checked = 0;
    for (std::size_t k = 0; k < r.points.size(); ++k) {
      const OperatingPoint& o = r.points[k];
      if (steps[k].v0_mps < kStandstillSpeedMps && steps[k].v1_mps < kStandstillSpeedMps) {
        EXPECT_EQ(o.wheel_torque, 0.0) << k;
        continue;
      }
      const double a = c.plant.accel(k), dt = steps[k].dt_s, R = v.vehicle.wheel_radius;
      const std::size_t g = static_cast<std::size_t>(o.gear - 1);
      const double hpm_ratio = o.hpm_engaged ? v.hpm.gear_ratio : 0.0;
      const double delta =
          rotational_inertia_factor(v.vehicle, v.driveline, v.vehicle.mass, g, o.engine_coupled, hpm_ratio);
      const double delta_rest = rotational_inertia_factor(v.vehicle, v.driveline, v.vehicle.mass, g, false, hpm_ratio);
      const double v_mean = 0.5 * (steps[k].v0_mps + steps[k].v1_mps);
      // the engine group J_e + J_c + J_i at max(ω, idle) while coupled: its energy change over the step
      double engine_group = 0.0;
      if (o.engine_coupled) {
        const auto& d = v.driveline;
        const double J = d.engine_inertia + d.clutch_inertia + d.gearbox_input_inertia;
        const auto w = [&](double speed) {
          return std::max(d.gear_ratios[g] * d.final_drive_ratio * speed / R, c.plant.engine().idle_speed());
        };
        const double v0 = v_mean - 0.5 * a * dt, v1 = v_mean + 0.5 * a * dt;
        engine_group = 0.5 * J * (w(v1) * w(v1) - w(v0) * w(v0)) / (v_mean / R * dt);
      }
      const double expect =
          (delta_rest * v.vehicle.mass * a + road_load_force(v.vehicle, v.vehicle.mass, v_mean)) * R + engine_group;
      EXPECT_NEAR(o.wheel_torque, expect, 1e-9 * std::abs(expect) + 1e-9) << name << " step " << k;
      EXPECT_EQ(o.delta, delta) << name << " step " << k;
      ++checked;
    }
    EXPECT_GT(checked, 800) << name;
  }
}

TEST(Plant, DisplacementLimitsKeepThePressureInItsRange) {
  const Case c(vehicle("phhv"), ece15_cycle());
  const VehiclePlant& plant = c.plant;
  const StepPhysics d = plant.step(20);  // 15 km/h
  ASSERT_TRUE(d.hpm_can_engage);
  const double xm = plant.max_motor_displacement(d, 17.05e6);
  EXPECT_GT(xm, 0.0);
  EXPECT_LT(xm, 1.0);
  EXPECT_NEAR(plant.pressure_after(d, 17.05e6, xm), plant.pressure_min(), 1e-3);
  const double xp = plant.max_pump_displacement(d, 39.9e6);
  EXPECT_LT(xp, 0.0);
  EXPECT_GT(xp, -1.0);
  EXPECT_NEAR(plant.pressure_after(d, 39.9e6, xp), plant.pressure_max(), 1e-3);
  // displacement for a torque: the plant then gives that torque
  const double x = plant.displacement_for_wheel_torque(d, 25e6, 2000.0);
  EXPECT_NEAR(plant.hpm_wheel_torque(d, 25e6, x), 2000.0, 1e-6);
}

TEST(EquivalentFuel, ThesisNumbersEq317) {
  // §3.4: 30 → 36.42 MPa stores 0.0553 kWh; × η_HPM 0.77 × 232.9 g/kWh = 9.9 g
  const Accumulator hpa(vehicle("phhv").hpa);
  const double e = hpa.energy_between(30e6, 36.42e6);
  EXPECT_NEAR(units::J_to_kWh(e), 0.0553, 0.0001);
  const double g = 1e3 * equivalent_fuel(e, 0.77, 232.9 * units::kGramPerKWhToKgPerJ);
  EXPECT_NEAR(g, 9.9, 0.05);
}

class RuleOnEce : public ::testing::Test {
 protected:
  static ShiftSchedule schedule(const VehiclePlant& p) { return economic_schedule(p); }
};

TEST_F(RuleOnEce, BookkeepingBalanceClosesForBothVehicles) {
  for (const char* name : {"phhv", "original"}) {
    const Case c(vehicle(name), nedc_cycle(), coarse());
    const VehiclePlant& plant = c.plant;
    RuleBasedStrategy s(schedule(plant));
    const ctl::Run r = simulate(plant, s);
    const RunMetrics m = evaluate_run(plant, r);
    const BookkeepingBalance& b = m.bookkeeping;
    EXPECT_LT(std::abs(b.residual), 1e-3 * b.scale) << name << " residual " << b.residual << " of " << b.scale;
    EXPECT_GT(b.engine, 0.0);
    EXPECT_GT(b.mesh_losses, 0.0);
    // wheel work = kinetic energy at the end (0) + road load + rotating inertia: positive
    EXPECT_GT(b.wheel, 0.0);
    if (plant.has_hydraulics()) {
      EXPECT_GT(b.hpm_losses, 0.0);
      // the plant's Δp·q·Δt at the step's mean Δp vs the exact change of stored energy
      double thru = 0;
      for (const auto& o : r.points) thru += std::abs(o.pressure_difference * o.hpm_flow);
      EXPECT_LT(std::abs(b.hpa_step_defect), 1e-3 * thru) << b.hpa_step_defect << " of " << thru;
    } else {
      EXPECT_EQ(b.hydraulic, 0.0);
    }
  }
}

TEST_F(RuleOnEce, TorqueAllocationRulesHoldStepByStep) {
  const Case c(vehicle("phhv"), nedc_cycle(), coarse());
  const VehiclePlant& plant = c.plant;
  RuleBasedStrategy s(schedule(plant));
  const ctl::Run r = simulate(plant, s);
  int hpm_only = 0, hybrid = 0, regen = 0;
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    const OperatingPoint& o = r.points[k];
    const StepPhysics d = plant.step(k);
    EXPECT_NE(o.mode, DriveMode::EngineCharging) << k;  // no engine charging
    if (o.mode == DriveMode::HpmOnly) ++hpm_only;
    if (o.mode == DriveMode::RegenerativeBraking) ++regen;
    if (o.engine_coupled && o.engine_torque > 0 && d.hpm_can_engage) {
      // the engine helps only when the HPM at its largest allowed displacement (the HPA kept
      // 1 MPa above its minimum) cannot do it alone
      const double xmax = plant.max_motor_displacement(d, r.pressure[k], plant.pressure_min() + 1.0e6);
      EXPECT_NEAR(o.hpm_displacement, xmax, 1e-12) << k;
      if (xmax > 0) ++hybrid;
      EXPECT_GT(d.wheel_demand(static_cast<std::size_t>(o.gear - 1), false, true),
                plant.hpm_wheel_torque(d, r.pressure[k], xmax) - 1e-6)
          << k;
    }
    if (o.wheel_torque < 0) {
      EXPECT_LE(o.hpm_displacement, 0.0) << k;  // braking never motors
      if (o.hpm_displacement < 0) {
        EXPECT_GE(r.pressure[k + 1], r.pressure[k]) << k;  // nor pumps at a net leak
      }
    }
    EXPECT_GE(r.pressure[k + 1], plant.pressure_min());
    EXPECT_LE(r.pressure[k + 1], plant.pressure_max());
  }
  EXPECT_GT(hpm_only, 100);
  EXPECT_GT(hybrid, 5);
  EXPECT_GT(regen, 100);
  const RunMetrics m = evaluate_run(plant, r);
  EXPECT_GT(m.recovery_rate, 0.3);
  EXPECT_LT(m.recovery_rate, 1.0);
  EXPECT_GT(m.hpm_eff_above_075_share, 0.0);
  EXPECT_NEAR(m.fuel_corrected, m.fuel - m.equivalent_fuel, 1e-15);
}

// With no pressure reserve the HPA runs down to exactly P_min; a small pump displacement there
// leaks more than it pumps, and the rule must not choose it (it used to end UDDS step 543 at
// 16.998 MPa, below P_min = 17).
TEST_F(RuleOnEce, NoReserveRunsUddsWithinThePressureLimits) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/udds.csv");
  const DriveCycle udds = load_drive_cycle((hhv::test::shared_data_dir() / "drive_cycles/udds.csv").string());
  const Case c(vehicle("phhv"), udds, coarse());
  const VehiclePlant& plant = c.plant;
  RuleParameters none;
  none.pressure_reserve = 0.0;
  RuleBasedStrategy s(schedule(plant), none);
  const ctl::Run r = simulate(plant, s);
  const auto lowest = *std::min_element(r.pressure.begin(), r.pressure.end());
  EXPECT_GE(lowest, plant.pressure_min());
  EXPECT_LT(lowest, plant.pressure_min() + 0.05e6);  // it does run the HPA down to its minimum
}

// The HPA steps of a whole run create no energy: the run's Δp·q·Δt, summed, is the exact change of
// the energy stored in the HPA and the LPA to 0.1 % of the energy charged into the HPA, for the DP
// and the rule on UDDS (7000 kg, capped). With the HPM at the start-of-step Δp the reference DP
// created 0.149 kWh (6.4 % of the energy cycled) and the rule 0.077 kWh.
TEST_F(RuleOnEce, HpaStepsCreateNoEnergyInDpAndRuleRunsOnUdds) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/udds.csv");
  const DriveCycle udds = load_drive_cycle((hhv::test::shared_data_dir() / "drive_cycles/udds.csv").string());
  const Case c(vehicle("phhv"), udds, coarse(116, 51));
  RuleBasedStrategy s(schedule(c.plant));
  const ctl::Run rule = simulate(c.plant, s);
  ASSERT_TRUE(rule.ok()) << rule.message;
  const ctl::Run dp = dp_run(c.problem, 30e6, 30e6);
  for (const ctl::Run* r : {&rule, &dp}) {
    double charged = 0;
    for (std::size_t k = 0; k < r->points.size(); ++k)
      charged += std::max(0.0, -r->points[k].pressure_difference * r->points[k].hpm_flow * c.plant.steps()[k].dt_s);
    const BookkeepingBalance b = evaluate_run(c.plant, *r).bookkeeping;
    EXPECT_GT(charged, 3.6e6) << r->source;  // > 1 kWh into the HPA
    EXPECT_LT(std::abs(b.hpa_step_defect), 1e-3 * charged)
        << r->source << ": " << b.hpa_step_defect << " J of " << charged << " J charged";
  }
}

TEST_F(RuleOnEce, DpIsALowerBoundOnTheSamePlant) {
  const DriveCycle ece = ece15_cycle();
  for (const char* name : {"phhv", "original"}) {
    const Case c(vehicle(name), ece, coarse(121, 41));
    const VehiclePlant& plant = c.plant;
    RuleBasedStrategy s(schedule(plant));
    const ctl::Run r = simulate(plant, s);
    const RunMetrics rule = evaluate_run(plant, r);
    const double p0 = plant.has_hydraulics() ? 30e6 : 0.0;
    // the DP to (at least) the rule's end pressure
    const RunMetrics dp = evaluate_run(plant, dp_run(c.problem, p0, rule.p_final));
    EXPECT_LE(dp.fuel, rule.fuel) << name;
    EXPECT_GE(dp.p_final, rule.p_final - 1.0) << name;
    EXPECT_GT(dp.fuel, 0.5 * rule.fuel) << name;  // and not absurdly lower
  }
}

TEST(Simulator, InfeasibleChoiceEndsTheRunNamingTheStep) {
  struct Stuck final : Strategy {
    std::string name() const override { return "stuck"; }
    void reset(const VehiclePlant&) override {}
    Control decide(const VehiclePlant&, const StepPhysics&, double) override { return {0.0, 6}; }  // launch in 6th
  } stuck;
  const Case c(vehicle("original"), ece15_cycle(), coarse());
  const VehiclePlant& plant = c.plant;
  const ctl::Run r = simulate(plant, stuck);
  EXPECT_EQ(r.status, RunStatus::kInfeasible);
  std::size_t launch = 0;  // 6th gear is feasible at standstill (declutched), not at the launch
  while (plant.steps()[launch].v1_mps < kStandstillSpeedMps) ++launch;
  EXPECT_EQ(r.infeasible_step, launch);
  EXPECT_EQ(r.points.size(), launch);
  EXPECT_NE(r.message.find("strategy stuck"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("step " + std::to_string(launch) + " "), std::string::npos) << r.message;
}

}  // namespace
}  // namespace hhv::ctl
