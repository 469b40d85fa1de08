// The ch. 7 DP problems (dp/problems/ev_problem.hpp): each reduction gives the optimum of the full
// control set, the battery kernel is BatteryPack's eq (7.2), the IHV is thread-count invariant.
#include "dp/problems/ev_problem.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/ev_config.hpp"
#include "dp/solver.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::dp {
namespace {

DriveCycle wltc_part(std::size_t samples) {
  const DriveCycle c = DriveCycle::from_csv(test::shared_data_dir() / "drive_cycles" / "wltc_class3b.csv");
  std::vector<double> t(c.time_s().begin(), c.time_s().begin() + static_cast<long>(samples));
  std::vector<double> v(c.speed_mps().begin(), c.speed_mps().begin() + static_cast<long>(samples));
  return DriveCycle("wltc_part", t, v);
}

// The IHV with its inner choices as DP controls: hydraulic control × IHM split × CHM speed, the
// battery by BatteryPack::evaluate (an independent path from the reduced problem's kernel).
class IhvFullProblem {
 public:
  struct StepCache {};
  IhvFullProblem(const plant::EvPlant& plant, const IhvProblem& reduced) : plant_(plant), reduced_(reduced) {
    std::vector<double> c, s, w;
    for (std::size_t i = 0; i < reduced.control_grid().size(); ++i) c.push_back(static_cast<double>(i));
    for (int i = 0; i < 3; ++i) s.push_back(i);
    for (std::size_t i = 0; i < plant.chm_speed_grid().size(); ++i) w.push_back(static_cast<double>(i));
    controls_ = ControlGrid({c, s, w});
  }
  std::size_t num_steps() const { return plant_.num_steps(); }
  const StateGrid& state_grid() const { return reduced_.state_grid(); }
  const ControlGrid& control_grid() const { return controls_; }
  void prepare_step(std::size_t, StepCache&) const {}
  void evaluate(std::size_t k, const StepCache&, const SlabView& v) const {
    for (std::size_t c = 0; c < v.num_controls; ++c) {
      const std::size_t hc = controls_.index(0, c);
      const plant::IhvChoice choice{static_cast<int>(controls_.index(1, c)), static_cast<int>(controls_.index(2, c))};
      for (std::size_t s = 0; s < v.num_states; ++s) {
        const double soc = v.x[0][s], p = v.x[1][s];
        v.cost_row(c)[s] = kInf;
        const bool off = hc < IhvProblem::kChmOffControls;  // CHM off with split hc, one speed for all
        if (off && (choice.chm_speed != 0 || choice.split != static_cast<int>(hc))) continue;
        const plant::IhvPoint r =
            off ? plant_.ihv_step_chm_off(k, p, choice) : plant_.ihv_step(k, p, reduced_.oil_volume(hc), choice);
        if (!r.feasible) continue;
        const BatteryStep b = plant_.battery().evaluate(soc, r.battery_power);
        if (!b.feasible) continue;
        const double dt = plant_.step(k).dt;
        // the bounds as the reduced problem keeps them (dp/problems/ev_problem.hpp)
        const Axis& sa = state_grid().axis(0);
        const Axis& pa = state_grid().axis(1);
        double cost = b.chemical_power * dt;
        v.next_row(0, c)[s] = keep_within_bounds(soc + b.soc_rate * dt, sa.points().front(), sa.points().back(), cost);
        v.next_row(1, c)[s] = keep_within_bounds(r.pressure_next, pa.points().front(), pa.points().back(), cost);
        v.cost_row(c)[s] = cost;
      }
    }
  }

 private:
  const plant::EvPlant& plant_;
  const IhvProblem& reduced_;
  ControlGrid controls_;
};

TEST(EvProblem, ReducedSplitGivesTheOptimumOfTheFullSplitGrid) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  const DriveCycle cycle = wltc_part(400);
  for (const char* name : {"suv_cev", "suv_iev"}) {
    const plant::EvPlant plant(load_ev_config(name), cycle);
    EvProblemOptions full{.soc_points = 21, .split_points = 11, .reduce_split = false};
    EvProblemOptions reduced = full;
    reduced.reduce_split = true;
    const EvProblem pf(plant, full), pr(plant, reduced);
    DpOptions o;
    o.threads = 1;
    DpSolver<EvProblem> sf(pf, o), sr(pr, o);
    const std::vector<double> x0{0.9};
    const double cf = sf.solve(x0).cost, cr = sr.solve(x0).cost;
    ASSERT_TRUE(std::isfinite(cf)) << name;
    EXPECT_EQ(cf, cr) << name;
    EXPECT_GT(cr, 1e5) << name;  // a real energy, J
  }
}

TEST(EvProblem, BatteryKernelIsThePacksEquation7_2) {
  HHV_REQUIRE_SHARED_DATA("batteries");
  const EvConfig cfg = load_ev_config("suv_cev");
  const BatteryPack pack = make_battery_pack(cfg.battery);
  const Axis soc = Axis::uniform(cfg.battery.soc_min, cfg.battery.soc_max, 11);
  const BatteryNodes b(pack, soc);
  for (std::size_t i = 0; i < soc.size(); ++i)
    for (double p : {-120e3, -20e3, -1.0, 0.0, 1.0, 35e3, 250e3}) {
      double cost = 0, dsoc = 0;
      battery_step(b.u_oc[i], b.r_discharge[i], b.r_charge[i], b.coulombic_efficiency, b.capacity_As,
                   b.power_discharge_max, -b.power_charge_max, p, 1.0, cost, dsoc);
      const BatteryStep r = pack.evaluate(soc.points()[i], p);
      ASSERT_EQ(r.feasible, std::isfinite(cost)) << p;
      if (!r.feasible) continue;
      EXPECT_NEAR(cost, r.chemical_power, 1e-9 * (std::abs(r.chemical_power) + 1.0)) << p;
      EXPECT_NEAR(dsoc, r.soc_rate, 1e-15 + 1e-9 * std::abs(r.soc_rate)) << p;
    }
}

TEST(IhvProblem, ReducedControlsGiveTheOptimumOfTheFullControlSet) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  const EvConfig cfg = load_ev_config("suv_ihv");
  const plant::EvPlant plant(cfg, wltc_part(120));
  const IhvProblem reduced(plant, {.soc_points = 6, .pressure_points = 9, .oil_volume_points = 9, .threads = 1});
  const IhvFullProblem full(plant, reduced);
  const double p_lo = cfg.hpa.pressure_min, p_hi = cfg.hpa.pressure_max;
  const double dp = (p_hi - p_lo) / 8.0;
  DpOptions o;
  o.threads = 1;
  const double p0 = p_lo + 4.0 * dp;  // a node
  o.final_state.window_lo = {cfg.battery.soc_min, p0 - 1.01 * dp};
  o.final_state.window_hi = {cfg.battery.soc_max, p0 + 1.01 * dp};
  DpSolver<IhvProblem> sr(reduced, o);
  DpSolver<IhvFullProblem> sf(full, o);
  // mid-range SoC: the reductions rest on J being nonincreasing in SoC, which holds in the grid's
  // interior; next to the top node, where charging meets the bound, a coarse 6-node grid breaks it
  const std::vector<double> x0{0.6, p0};
  const DpResult& rr = sr.solve(x0);
  const double cost_reduced = rr.cost, j0_reduced = rr.cost_to_go_initial;
  const DpResult& rf = sf.solve(x0);
  ASSERT_TRUE(rr.ok() && rf.ok()) << rr.message << " / " << rf.message;
  EXPECT_NEAR(cost_reduced, rf.cost, 1e-9 * std::abs(rf.cost)) << "J0 " << j0_reduced << " vs " << rf.cost_to_go_initial;
  EXPECT_GT(full.control_grid().size(), 40 * reduced.control_grid().size());
}

TEST(IhvProblem, ResultIsBitwiseTheSameForOneAndTwoThreads) {
  HHV_REQUIRE_SHARED_DATA("electric_machines");
  const EvConfig cfg = load_ev_config("suv_ihv");
  const plant::EvPlant plant(cfg, wltc_part(300));
  const double p0 = cfg.hpa.pressure_initial;
  std::vector<double> costs;
  for (int threads : {1, 2}) {
    const IhvProblem problem(plant, {.soc_points = 21, .pressure_points = 21, .oil_volume_points = 11, .threads = threads});
    DpOptions o;
    o.threads = threads;
    const double spacing = (cfg.hpa.pressure_max - cfg.hpa.pressure_min) / 20.0;
    o.final_state.window_lo = {cfg.battery.soc_min, p0 - 1.01 * spacing};
    o.final_state.window_hi = {cfg.battery.soc_max, p0 + 1.01 * spacing};
    DpSolver<IhvProblem> s(problem, o);
    const DpResult& r = s.solve(std::vector<double>{0.9, p0});
    ASSERT_TRUE(r.ok()) << r.message;
    costs.push_back(r.cost);
  }
  EXPECT_EQ(costs[0], costs[1]);
}

TEST(IhvProblem, OptionsNameTheRuleTheyBreak) {
  EXPECT_THROW(IhvProblemOptions({.oil_volume_points = 10}).validate(), InputError);
  try {
    IhvProblemOptions({.pressure_points = 1}).validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "pressure_points = 1 must be >= 2");
  }
}

}  // namespace
}  // namespace hhv::dp
