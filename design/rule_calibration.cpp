#include "design/rule_calibration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.hpp"
#include "core/units.hpp"
#include "design/nlopt_minimize.hpp"

namespace hhv::design {
namespace {

constexpr std::size_t kParameters = 9;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kInfeasibleGap = 1.0;

struct Bound {
  double lo, hi;  // SI
};
// The box of the header comment, in RuleParameters' order.
const std::array<Bound, kParameters> kBox{{
    {0.0, 12e6},                                          // pressure_reserve
    {0.0, 12e6},                                          // assist_margin
    {units::kmh_to_mps(5.0), units::kmh_to_mps(100.0)},  // hpm_only_speed_max
    {0.05, 1.0},                                          // hpm_only_displacement_max
    {0.0, 60.0},                                          // engine_hold_s
    {0.0, 0.8},                                           // engine_load_min
    {units::kmh_to_mps(-10.0), units::kmh_to_mps(10.0)},  // upshift_offset
    {units::kmh_to_mps(-10.0), units::kmh_to_mps(10.0)},  // downshift_offset
    {0.0, 1.0},                                           // regen_share
}};

std::array<double*, kParameters> fields(ctl::RuleParameters& p) {
  return {&p.pressure_reserve, &p.assist_margin,    &p.hpm_only_speed_max, &p.hpm_only_displacement_max,
          &p.engine_hold_s,    &p.engine_load_min,  &p.upshift_offset,     &p.downshift_offset,
          &p.regen_share};
}

ctl::RuleParameters from_u(const std::vector<double>& u) {
  ctl::RuleParameters p;
  const auto f = fields(p);
  for (std::size_t i = 0; i < kParameters; ++i)
    *f[i] = kBox[i].lo + std::clamp(u[i], 0.0, 1.0) * (kBox[i].hi - kBox[i].lo);
  return p;
}

std::vector<double> to_u(ctl::RuleParameters p) {
  std::vector<double> u(kParameters);
  const auto f = fields(p);
  for (std::size_t i = 0; i < kParameters; ++i)
    u[i] = std::clamp((*f[i] - kBox[i].lo) / (kBox[i].hi - kBox[i].lo), 0.0, 1.0);
  return u;
}

// The training cycles' cases, DP fuels and schedules, made once.
class TrainingSet {
 public:
  TrainingSet(const VehicleConfig& v, const std::vector<DriveCycle>& cycles, const ctl::EmsOptions& ems) {
    HHV_THROW_UNLESS(!cycles.empty(), "cycles: no training cycle");
    HHV_THROW_UNLESS(v.has_hydraulics(), "calibrate-rule: the vehicle '" + v.name + "' has no hydraulic drive");
    for (const DriveCycle& cycle : cycles) {
      auto c = std::make_unique<ctl::EmsCase>(v, cycle, ems);
      const ctl::EvaluatedRun dp = ctl::solve_dp(*c, ems);
      if (!dp.ok()) throw InfeasibleError(cycle.name() + ": " + dp.run.message);
      schedules_.push_back(ctl::make_schedule(*c, ems, &dp));
      dp_fuel_.push_back(dp.metrics.fuel_corrected);
      names_.push_back(cycle.name());
      cases_.push_back(std::move(c));
    }
  }
  std::size_t size() const { return cases_.size(); }
  const std::string& name(std::size_t i) const { return names_[i]; }
  double dp_fuel(std::size_t i) const { return dp_fuel_[i]; }
  /// kg, the rule's corrected fuel on cycle i; +inf where it cannot follow the cycle.
  double rule_fuel(std::size_t i, const ctl::RuleParameters& p) const {
    const ctl::EvaluatedRun r = ctl::simulate_rule(*cases_[i], schedules_[i], p, "rule-opt");
    return r.ok() ? r.metrics.fuel_corrected : kInf;
  }
  double gap(std::size_t i, double fuel) const { return std::isfinite(fuel) ? fuel / dp_fuel_[i] - 1.0 : kInfeasibleGap; }
  double objective(const ctl::RuleParameters& p) const {
    double sum = 0.0;
    for (std::size_t i = 0; i < size(); ++i) sum += gap(i, rule_fuel(i, p));
    return sum / static_cast<double>(size());
  }

 private:
  std::vector<std::unique_ptr<ctl::EmsCase>> cases_;
  std::vector<ctl::ShiftSchedule> schedules_;
  std::vector<double> dp_fuel_;
  std::vector<std::string> names_;
};

}  // namespace

void RuleCalibrationOptions::validate() const {
  HHV_THROW_UNLESS(global_evaluations >= 0, "global_evaluations = " + std::to_string(global_evaluations) +
                                                " must be >= 0");
  HHV_THROW_UNLESS(local_evaluations >= 0,
                   "local_evaluations = " + std::to_string(local_evaluations) + " must be >= 0");
  ems.rule.validate();
}

double rule_objective(const VehicleConfig& v, const std::vector<DriveCycle>& cycles, const ctl::EmsOptions& ems,
                      const ctl::RuleParameters& parameters) {
  return TrainingSet(v, cycles, ems).objective(parameters);
}

RuleCalibrationResult calibrate_rule(const VehicleConfig& v, const std::vector<DriveCycle>& cycles,
                                     const RuleCalibrationOptions& o) {
  o.validate();
  RuleCalibrationProgress progress;
  progress.budget = static_cast<std::size_t>(o.global_evaluations + o.local_evaluations) + 1;
  if (o.progress) o.progress(progress);
  const TrainingSet set(v, cycles, o.ems);

  RuleCalibrationResult result;
  result.objective_thesis = set.objective(ctl::RuleParameters{});
  std::vector<double> best_u = to_u(ctl::RuleParameters{});
  double best = kInf;
  const auto objective = [&](const std::vector<double>& u) {
    const double f = set.objective(from_u(u));
    ++result.evaluations;
    if (f < best) {
      best = f;
      best_u = u;
    }
    progress.evaluations = static_cast<std::size_t>(result.evaluations);
    progress.objective = f;
    progress.best = best;
    if (o.progress) o.progress(progress);
    return f;
  };
  objective(best_u);  // the thesis's thresholds, clamped to the box
  NloptRunOptions run;
  if (o.global_evaluations > 0) {
    run.algorithm = "GN_DIRECT_L";
    run.max_evaluations = o.global_evaluations;
    run.xtol_rel = 1e-6;
    result.status = "GN_DIRECT_L: " + nlopt_minimize(run, best_u, objective);
  }
  if (o.local_evaluations > 0) {
    run.algorithm = "LN_SBPLX";
    run.max_evaluations = o.local_evaluations;
    run.xtol_rel = 1e-4;
    run.initial_step = 0.1;
    const std::string s = nlopt_minimize(run, best_u, objective);
    result.status += (result.status.empty() ? "" : ", ") + std::string("LN_SBPLX: ") + s;
  }
  result.algorithm = "GN_DIRECT_L (" + std::to_string(o.global_evaluations) + ") + LN_SBPLX (" +
                     std::to_string(o.local_evaluations) + ")";
  result.parameters = from_u(best_u);
  result.objective = best;
  for (std::size_t i = 0; i < set.size(); ++i)
    result.cycles.push_back({set.name(i), set.dp_fuel(i) * 1e3, set.rule_fuel(i, ctl::RuleParameters{}) * 1e3,
                             set.rule_fuel(i, result.parameters) * 1e3});
  return result;
}

}  // namespace hhv::design
