// The gap decomposition (controllers/gap_decomposition.hpp).
#include "controllers/gap_decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace hhv::ctl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// J_0 at pressure p: linear between the grid's nodes.
double cost_to_go_at(const EmsCase& c, const std::vector<double>& j0, double p) {
  const Axis& ax = c.problem.state_grid().axis(0);
  const double t = std::clamp((p - ax.lo()) / ax.step(), 0.0, static_cast<double>(ax.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(t), ax.size() - 2);
  const double f = t - static_cast<double>(i);
  return (1.0 - f) * j0[i] + f * j0[i + 1];
}

// Per step the modes the DP may use: the run's own (modes), or its gear coupled or declutched
// (gear_only; a step the run drives declutched has no gear to hold, and leaves every mode).
std::vector<std::uint32_t> modes_of_run(const VehiclePlant& plant, const Run& run, bool gear_only) {
  std::vector<std::uint32_t> masks(run.points.size());
  for (std::size_t k = 0; k < masks.size(); ++k) {
    const OperatingPoint& o = run.points[k];
    const auto bit = [&](Mode m) { return std::uint32_t{1} << plant.mode_index(m); };
    if (!gear_only) {
      masks[k] = bit(VehiclePlant::mode_of(o));
      continue;
    }
    if (!o.engine_coupled) {
      masks[k] = ~std::uint32_t{0};
      continue;
    }
    for (bool clutch : {false, true}) masks[k] |= bit({0, clutch}) | bit({o.gear, clutch});
  }
  return masks;
}

}  // namespace

BrakingConstraint strategy_braking(const std::string& strategy, const EmsOptions& o) {
  if (strategy == "rule") return BrakingConstraint::kIBeta;
  if (strategy == "rule-opt" && o.plant.braking != BrakingConstraint::kIBeta)
    return o.rule.calibrated && o.rule.calibrated->regen_share >= 1.0 ? BrakingConstraint::kRearLock
                                                                      : BrakingConstraint::kIBeta;
  return o.plant.braking;
}

GapDecomposition decompose_gap(const VehicleConfig& v, const DriveCycle& cycle, const EmsOptions& o,
                               const EvaluatedRun& run, BrakingConstraint braking, const EvaluatedRun* dp_ideal) {
  GapDecomposition d;
  d.braking = braking;
  d.strategy = run.metrics.fuel_corrected;
  const auto failed = [&](const std::string& which, const EvaluatedRun& r) {
    d.note += (d.note.empty() ? "" : "; ") + which + ": " + r.run.message;
    return kNaN;
  };
  const auto dp_fuel = [&](EmsOptions opt, const std::string& which, std::vector<double>* j0) {
    opt.keep_cost_to_go = j0 != nullptr;
    EmsCase c(v, cycle, opt);
    const EvaluatedRun r = solve_dp(c, opt);
    if (!r.ok()) return failed(which, r);
    if (j0) {
      const std::size_t nodes = c.problem.state_grid().size();
      j0->assign(r.dp.cost_to_go.begin(), r.dp.cost_to_go.begin() + static_cast<std::ptrdiff_t>(nodes));
      const double p0 = c.p0, pf = run.metrics.p_final;
      d.strategy_by_dp_value = run.metrics.fuel - (cost_to_go_at(c, *j0, p0) - cost_to_go_at(c, *j0, pf));
    }
    return r.metrics.fuel_corrected;
  };

  EmsOptions ideal = o;
  ideal.plant.braking = BrakingConstraint::kIdeal;
  ideal.dp_progress = nullptr;
  d.dp_ideal = dp_ideal ? dp_ideal->metrics.fuel_corrected : dp_fuel(ideal, "DP, braking ideal", nullptr);
  EmsOptions held = ideal;
  held.plant.braking = braking;
  std::vector<double> j0;
  d.dp_braking = dp_fuel(held, std::string("DP, braking ") + to_string(braking), &j0);
  if (j0.empty()) d.strategy_by_dp_value = kNaN;
  {
    const EmsCase shape(v, cycle, held);  // the plant's modes, to build the masks
    held.problem.allowed_modes = modes_of_run(shape.plant, run.run, true);
    d.dp_gears = dp_fuel(held, "DP held to the strategy's gears", nullptr);
    held.problem.allowed_modes = modes_of_run(shape.plant, run.run, false);
    d.dp_modes = dp_fuel(held, "DP held to the strategy's modes", nullptr);
  }
  d.total = d.strategy - d.dp_ideal;
  d.braking_constraint = d.dp_braking - d.dp_ideal;
  d.end_pressure_valuation = d.strategy - d.strategy_by_dp_value;
  d.gear_choice = d.dp_gears - d.dp_braking;
  d.traction_allocation = d.dp_modes - d.dp_gears;
  d.remainder = d.strategy_by_dp_value - d.dp_modes;
  return d;
}

void add_gap_summary(Summary& s, const std::string& prefix, const GapDecomposition& d) {
  const double base = d.dp_ideal;
  s.add("gap_decomposition." + prefix,
        NamedValues{{"braking_constraint", d.braking_constraint / base},
                    {"end_pressure_valuation", d.end_pressure_valuation / base},
                    {"gear_choice", d.gear_choice / base},
                    {"traction_allocation", d.traction_allocation / base},
                    {"remainder", d.remainder / base},
                    {"total", d.total / base}},
        "1");
  s.add("gap_runs_g." + prefix,
        NamedValues{{"strategy", d.strategy * 1e3},
                    {"strategy_by_dp_value", d.strategy_by_dp_value * 1e3},
                    {"dp_ideal", d.dp_ideal * 1e3},
                    {"dp_braking", d.dp_braking * 1e3},
                    {"dp_gears", d.dp_gears * 1e3},
                    {"dp_modes", d.dp_modes * 1e3}},
        "g");
  s.add("gap_braking." + prefix, to_string(d.braking));
  if (!d.note.empty()) s.add("gap_note." + prefix, d.note);
}

}  // namespace hhv::ctl
