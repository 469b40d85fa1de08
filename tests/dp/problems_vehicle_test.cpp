// The PHHV and original-vehicle DP problems (dp/problems/vehicle_problem.hpp, thesis §3.2): the
// vectorized evaluate() against the scalar reference built from the core models, the DP against a
// brute-force enumeration on a tiny cycle, energy balances and modes of optimal runs, the final
// pressure window, PHHV < original on the NEDC, and the pressure-grid convergence on UDDS.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

#include "core/drive_cycle.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"
#include "core/vehicle_config.hpp"
#include "dp/problems/vehicle_problem.hpp"
#include "dp/solver.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::dp {
namespace {

using plant::DriveMode;
using plant::EngineStopPolicy;
using plant::kDriveModeCount;
using plant::OperatingPoint;

VehicleConfig vehicle(const char* name) { return load_vehicle(name, {"vehicle.mass_kg=7000"}, HHV_SOURCE_DIR "/data"); }

struct GridSetup {
  plant::PlantOptions plant;
  VehicleProblemOptions problem;
};

GridSetup coarse(std::size_t np, std::size_t nd, bool cap = false) {
  GridSetup s;
  s.plant.cap_demand = cap;
  s.problem.pressure_points = np;
  s.problem.displacement_points = nd;
  return s;
}

// The plant and the DP problem over it (the problem keeps a reference to the plant).
struct Problem {
  plant::VehiclePlant plant;
  VehicleProblem problem;
  Problem(const VehicleConfig& v, const DriveCycle& c, const GridSetup& s = {})
      : plant(v, c, s.plant), problem(plant, s.problem) {}
};

// The plant's scalar model at (step, pressure) under control combination c (displacement, engine
// declutched or coupled in a gear), from `previous` if given.
plant::OperatingPoint point_of(const VehicleProblem& p, std::size_t k, double pressure, std::size_t c,
                               std::optional<plant::Mode> previous = std::nullopt) {
  const ControlGrid& g = p.control_grid();
  return p.plant().operating_point_in(p.plant().step(k), pressure, g.values(0)[g.index(0, c)], p.mode_of_combination(c),
                                      previous);
}

DpOptions phhv_options(double p0, double tol = 0.2e6) {
  DpOptions o;
  o.boundary = BoundaryMethod::kLine;
  o.final_state.window_lo = {p0};
  o.final_state.window_hi = {p0 + tol};
  return o;
}

double fuel_of(const DpResult& r) {
  double f = 0;
  for (double g : r.trajectory.stage_cost) f += g;
  return f;
}

std::size_t signal(const VehicleProblem& p, const char* name) {
  const auto n = p.signal_names();
  return static_cast<std::size_t>(std::find(n.begin(), n.end(), name) - n.begin());
}

// Every (pressure node, displacement, gear) of a few characteristic NEDC steps: the slab evaluate()
// gives the scalar model's cost and (to the P(V) table's accuracy) its next pressure where the step
// stays within the HPA's range (outside it the next state is infeasible and its cost unused: the
// batched HPM torque there is the start-of-step Δp's).
TEST(VehicleProblem, EvaluateAgreesWithScalarModel) {
  const DriveCycle nedc = nedc_cycle();
  const Problem p_(vehicle("phhv"), nedc, coarse(24, 11));
  const VehicleProblem& p = p_.problem;
  const std::size_t S = p.state_grid().size(), C = p.control_grid().size();
  std::vector<double> next(C * S), cost(C * S), scratch(p.scratch_size(S));
  SlabView v;
  v.num_states = S;
  v.num_controls = C;
  v.stride = S;
  v.on_grid = true;
  v.x[0] = p.state_grid().node_coordinates(0);
  v.next[0] = next.data();
  v.cost = cost.data();
  v.scratch = scratch;
  VehicleProblem::StepCache c;
  int feasible = 0, infeasible = 0;
  // standstill, launch, ECE acceleration, cruise, braking, EUDC 120 km/h (HPM clutch open)
  for (std::size_t k : {3ul, 11ul, 20ul, 30ul, 45ul, 1100ul, 1150ul, 1170ul}) {
    p.prepare_step(k, c);
    p.evaluate(k, c, v);
    for (std::size_t ci = 0; ci < C; ++ci) {
      const double x = p.control_grid().values(0)[p.control_grid().index(0, ci)];
      const int gear = static_cast<int>(p.control_grid().index(1, ci));  // 0: declutched
      const std::size_t row = ci % p.control_grid().count(0);            // next state shared across gears
      for (std::size_t s = 0; s < S; ++s) {
        const OperatingPoint o = point_of(p, k, v.x[0][s], ci);
        if (!(o.pressure_next >= 17e6 && o.pressure_next <= 40e6)) {  // the table gives a sentinel outside too
          EXPECT_TRUE(next[row * S + s] < 17e6 || next[row * S + s] > 40e6) << "k=" << k << " x=" << x;
          continue;
        }
        if (!o.feasible) {
          EXPECT_EQ(cost[ci * S + s], kInf) << "k=" << k << " x=" << x << " gear=" << gear << " " << o.reason;
          ++infeasible;
          continue;
        }
        ++feasible;
        EXPECT_NEAR(cost[ci * S + s], o.cost, 1e-9 * o.cost + 1e-12) << "k=" << k << " x=" << x << " g=" << gear;
        EXPECT_NEAR(next[row * S + s], o.pressure_next, 2.0) << "k=" << k << " x=" << x;  // Pa
      }
    }
  }
  EXPECT_GT(feasible, 1000);
  EXPECT_GT(infeasible, 100);
}

// A 4-step launch-and-stop: the DP (boundary line, window) against every control sequence
// enumerated with the scalar model.
TEST(VehicleProblem, DpMatchesBruteForceOnTinyCycle) {
  const DriveCycle cyc("tiny", {0, 2, 4, 6, 8},
                       {0, units::kmh_to_mps(10), units::kmh_to_mps(18), units::kmh_to_mps(9), 0});
  const Problem p_(vehicle("phhv"), cyc, coarse(231, 5));
  const VehicleProblem& p = p_.problem;
  const double p0 = 30e6, lo = 29.5e6, hi = 30.5e6;
  // the window is absolute: [29.5, 30.5] MPa around p0 = 30 MPa
  DpSolver<VehicleProblem> solver(p, phhv_options(lo, hi - lo));
  const DpResult& r = solver.solve(std::vector<double>{p0}, p.initial_mode());
  ASSERT_TRUE(r.ok()) << r.message;
  const std::size_t N = p.num_steps(), C = p.control_grid().size();
  double best = kInf;
  std::vector<std::size_t> seq(N, 0), best_seq;
  std::vector<plant::Mode> mode(N + 1);  // mode[k]: the mode before step k
  std::function<void(std::size_t, double, double)> rec = [&](std::size_t k, double P, double acc) {
    if (acc >= best) return;
    if (k == N) {
      if (P >= lo && P <= hi) {
        best = acc;
        best_seq = seq;
      }
      return;
    }
    for (std::size_t c = 0; c < C; ++c) {
      const OperatingPoint op = point_of(p, k, P, c, mode[k]);
      if (!op.feasible || op.pressure_next < 17e6 || op.pressure_next > 40e6) continue;
      seq[k] = c;
      mode[k + 1] = plant::VehiclePlant::mode_of(op);
      rec(k + 1, op.pressure_next, acc + op.cost);
    }
  };
  rec(0, p0, 0.0);
  ASSERT_LT(best, kInf);
  // The DP run is one of the enumerated sequences, so it cannot beat the enumeration; with the
  // cost-to-go interpolated on a 0.1 MPa grid it must come within 0.5 %.
  const double dp_fuel = fuel_of(r);
  EXPECT_GE(dp_fuel, best * (1 - 1e-6));  // P(V) table vs exact polytropic law
  EXPECT_LE(dp_fuel, best * 1.005) << "brute " << best * 1e3 << " g, DP " << dp_fuel * 1e3 << " g";
  EXPECT_GE(r.trajectory.x(N), lo - 1.0);
  EXPECT_LE(r.trajectory.x(N), hi + 1.0);
  // and the DP's own controls replayed through the scalar model give its cost
  double P = p0, replay = 0;
  plant::Mode m;
  for (std::size_t k = 0; k < N; ++k) {
    const OperatingPoint op = point_of(p, k, P, r.trajectory.control[k], m);
    ASSERT_TRUE(op.feasible);
    EXPECT_EQ(p.plant().mode_index(plant::VehiclePlant::mode_of(op)), r.trajectory.mode[k + 1]);
    replay += op.cost;
    P = op.pressure_next;
    m = plant::VehiclePlant::mode_of(op);
  }
  EXPECT_NEAR(replay, dp_fuel, 1e-6 * dp_fuel);
}

TEST(VehicleProblem, NedcPhhvBeatsOriginalWithClosedBalancesAndConsistentModes) {
  const DriveCycle nedc = nedc_cycle();
  // NEDC's EUDC is beyond this 7 t truck (top speed ≈ 112 km/h): capped steps, same for both
  const Problem p_(vehicle("phhv"), nedc, coarse(116, 21, true));
  const VehicleProblem& p = p_.problem;
  EXPECT_GT(p.plant().capped_steps().size(), 10u);
  const double p0 = 30e6;
  DpSolver<VehicleProblem> s(p, phhv_options(p0));
  const DpResult& r = s.solve(std::vector<double>{p0}, p.initial_mode());
  ASSERT_TRUE(r.ok()) << r.message;
  const DpTrajectory& tr = r.trajectory;
  const std::size_t N = tr.steps;
  // final state: back to the initial pressure within 0.2 MPa (window [p0, p0 + 0.2 MPa])
  EXPECT_GE(tr.x(N), p0 - 1.0);
  EXPECT_LE(tr.x(N), p0 + 0.2e6 + 1.0);

  const Problem q_(vehicle("original"), nedc, coarse(2, 2, true));
  const VehicleProblem& q = q_.problem;
  EXPECT_EQ(q.plant().capped_steps(), p.plant().capped_steps());
  DpSolver<VehicleProblem> so(q, DpOptions{});
  const DpResult& ro = so.solve(std::vector<double>{0.0});
  ASSERT_TRUE(ro.ok()) << ro.message;
  const double f_phhv = fuel_of(r), f_orig = fuel_of(ro);
  EXPECT_LT(f_phhv, 0.97 * f_orig) << f_phhv * 1e3 << " g vs " << f_orig * 1e3 << " g";
  EXPECT_GT(f_orig, 0.5);  // kg: a 7 t truck over 11 km burns well over half a kilo
  EXPECT_LT(f_orig, 3.0);

  const std::size_t i_tw = signal(p, "wheel_torque_Nm"), i_ew = signal(p, "engine_wheel_torque_Nm"),
                    i_hw = signal(p, "hpm_wheel_torque_Nm"), i_b = signal(p, "brake_torque_Nm"),
                    i_te = signal(p, "engine_torque_Nm"), i_x = signal(p, "hpm_displacement"),
                    i_mode = signal(p, "mode"), i_v = signal(p, "speed_kmh"), i_q = signal(p, "hpm_flow_L_per_s"),
                    i_fuel = signal(p, "fuel_g");
  const auto& hpa = p.plant().hpa();
  double e_hpa = 0, e_flow = 0, fuel_sig = 0;
  int modes[kDriveModeCount] = {};
  for (std::size_t k = 0; k < N; ++k) {
    const double tw = tr.signal(k, i_tw), ew = tr.signal(k, i_ew), hw = tr.signal(k, i_hw), b = tr.signal(k, i_b);
    // torque balance at the wheels: engine + HPM − brakes = demand
    EXPECT_NEAR(ew + hw - b, tw, 1e-6 * (std::abs(tw) + 1.0)) << "step " << k;
    EXPECT_GE(b, -1e-9);
    // HPA energy: the polytropic energy change lies between the flow work at the start and end
    // pressures, and is the flow work at the step's mean HPA pressure
    const double P0 = tr.x(k), P1 = tr.x(k + 1), dv = -tr.signal(k, i_q) * 1e-3 * p.plant().steps()[k].dt_s;
    const double de = hpa.energy(P1) - hpa.energy(P0);
    const double w0 = P0 * dv, w1 = P1 * dv;
    EXPECT_GE(de, std::min(w0, w1) - 1.0) << "step " << k;
    EXPECT_LE(de, std::max(w0, w1) + 1.0) << "step " << k;
    e_hpa += de;
    e_flow += hpa.mean_pressure(P0, dv) * dv;
    fuel_sig += tr.signal(k, i_fuel) + tr.transition_cost[k] * 1e3;  // the signal is the step's own
    const auto m = static_cast<DriveMode>(static_cast<int>(tr.signal(k, i_mode)));
    ++modes[static_cast<int>(m)];
    const double te = tr.signal(k, i_te), x = tr.signal(k, i_x);
    switch (m) {
      case DriveMode::Standstill:
        EXPECT_LT(tr.signal(k, i_v), 0.01);
        EXPECT_EQ(x, 0.0);
        break;
      case DriveMode::HpmOnly:
        EXPECT_LE(te, 0.0);
        EXPECT_GT(x, 0.0);
        EXPECT_GT(tw, 0.0);
        break;
      case DriveMode::EngineOnly:
        EXPECT_GT(te, 0.0);
        EXPECT_EQ(x, 0.0);
        break;
      case DriveMode::Hybrid:
        EXPECT_GT(te, 0.0);
        EXPECT_GT(x, 0.0);
        break;
      case DriveMode::EngineCharging:
        EXPECT_GT(te, 0.0);
        EXPECT_LT(x, 0.0);
        break;
      case DriveMode::RegenerativeBraking:
        EXPECT_LE(te, 0.0);
        EXPECT_LT(x, 0.0);
        EXPECT_LE(tw, 0.0);
        break;
      // brakes take the demand; at the NEDC's end the HPM may even motor against them to bring
      // the HPA from the last braking down into the final window
      case DriveMode::MechanicalBraking:
        EXPECT_LE(te, 0.0);
        EXPECT_LE(tw, 0.0);
        EXPECT_GT(b, 0.0);
        break;
    }
  }
  // over the cycle the flow work at the steps' mean pressures closes the HPA energy balance (the
  // trapezoid of the end pressures misses it by Σ P'' ΔV³ / 12: 0.5 kJ once the DP pumps at full
  // displacement)
  EXPECT_NEAR(e_hpa, e_flow, 1e-3 * std::abs(hpa.energy(35e6) - hpa.energy(30e6)) + 10.0);
  EXPECT_NEAR(fuel_sig * 1e-3, f_phhv, 1e-6 * f_phhv);
  EXPECT_GT(modes[static_cast<int>(DriveMode::RegenerativeBraking)], 20);
  EXPECT_GT(modes[static_cast<int>(DriveMode::HpmOnly)], 20);
  EXPECT_EQ(modes[static_cast<int>(DriveMode::Standstill)], 280);  // NEDC idle time at 1 Hz
}

TEST(VehicleProblem, OriginalVehicleIdlesAtStandstillAndNeverUsesHydraulics) {
  const DriveCycle ece = ece15_cycle();
  const Problem q_(vehicle("original"), ece);
  const VehicleProblem& q = q_.problem;
  EXPECT_FALSE(q.plant().has_hydraulics());
  EXPECT_EQ(q.plant().engine_stop(), EngineStopPolicy::Idle);
  EXPECT_EQ(q.control_grid().size(), 7u);  // declutched (idling) or coupled in one of 6 gears
  DpSolver<VehicleProblem> so(q, DpOptions{});
  const DpResult& r = so.solve(std::vector<double>{0.0}, q.initial_mode());
  ASSERT_TRUE(r.ok());
  const std::size_t i_mode = signal(q, "mode"), i_rate = signal(q, "fuel_rate_g_per_s");
  for (std::size_t k = 0; k < r.trajectory.steps; ++k) {
    if (static_cast<int>(r.trajectory.signal(k, i_mode)) == static_cast<int>(DriveMode::Standstill)) {
      EXPECT_NEAR(r.trajectory.signal(k, i_rate), q.plant().engine().idle_fuel_rate() * 1e3, 1e-12);
    }
    EXPECT_EQ(r.trajectory.signal(k, signal(q, "hpm_torque_Nm")), 0.0);
  }
}

TEST(VehicleProblem, RejectsBadGrids) {
  const DriveCycle ece = ece15_cycle();
  EXPECT_THROW(Problem(vehicle("phhv"), ece, coarse(1, 11)), InputError);
  EXPECT_THROW(Problem(vehicle("phhv"), ece, coarse(11, 1)), InputError);
  try {  // an even displacement grid has no x = 0, which standstill needs
    Problem(vehicle("phhv"), ece, coarse(11, 10));
    ADD_FAILURE() << "no error for an even displacement grid";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("displacement_points = 10 must be odd"), std::string::npos) << e.what();
  }
}

// Doubling the pressure grid (0.2 → 0.1 MPa) changes the UDDS fuel by < 0.5 %.
TEST(VehicleProblem, UddsFuelConvergesInThePressureGrid) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/udds.csv");
  const DriveCycle udds = load_drive_cycle((hhv::test::shared_data_dir() / "drive_cycles/udds.csv").string());
  double fuel[2];
  const std::size_t np[2] = {116, 231};
  for (int i = 0; i < 2; ++i) {
    const Problem p_(vehicle("phhv"), udds, coarse(np[i], 41, true));
    const VehicleProblem& p = p_.problem;
    DpSolver<VehicleProblem> s(p, phhv_options(30e6));
    const DpResult& r = s.solve(std::vector<double>{30e6});
    ASSERT_TRUE(r.ok()) << r.message;
    fuel[i] = fuel_of(r);
  }
  EXPECT_LT(std::abs(fuel[1] - fuel[0]) / fuel[1], 0.005) << fuel[0] * 1e3 << " g vs " << fuel[1] * 1e3 << " g";
}

// A shift penalty on top of the transitions' physics: the DP trades fuel for fewer shifts, and its
// penalized optimum beats the penalized cost of the zero-penalty run (DP optimality).
TEST(VehicleProblem, ShiftPenaltyTradesFuelForFewerShifts) {
  const DriveCycle ece = ece15_cycle();
  auto run = [&](double penalty, double& fuel, int& shifts) {
    GridSetup grid = coarse(2, 3);
    grid.problem.shift_penalty = penalty;
    const Problem q_(vehicle("original"), ece, grid);
    const VehicleProblem& q = q_.problem;
    DpSolver<VehicleProblem> s(q, DpOptions{});
    const DpResult& r = s.solve(std::vector<double>{0.0}, q.initial_mode());
    ASSERT_TRUE(r.ok()) << r.message;
    const DpTrajectory& tr = r.trajectory;
    fuel = 0;
    shifts = 0;
    for (std::size_t k = 0; k < tr.steps; ++k) {
      const plant::Mode a = q.plant().mode_at(tr.mode[k]), b = q.plant().mode_at(tr.mode[k + 1]);
      const bool shift = a.gear > 0 && b.gear > 0 && a.gear != b.gear;
      fuel += q.fuel_of_stage(tr.stage_cost[k], tr.mode[k], tr.mode[k + 1]);
      EXPECT_EQ(tr.stage_cost[k] - q.fuel_of_stage(tr.stage_cost[k], tr.mode[k], tr.mode[k + 1]),
                shift ? penalty : 0.0);
      shifts += shift;
    }
  };
  double f0, f1;
  int n0, n1;
  run(0.0, f0, n0);
  const double pen = 0.5e-3;
  run(pen, f1, n1);
  EXPECT_GT(n0, 0);
  EXPECT_LT(n1, n0);
  EXPECT_GE(f1, f0 - 1e-12);
  EXPECT_LE(f1 + pen * n1, f0 + pen * n0 + 1e-12);
}

}  // namespace
}  // namespace hhv::dp
