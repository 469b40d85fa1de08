// One vehicle on one cycle, and the two energy managements of thesis §3.4–3.5 on it: the DP
// (§3.2) and the practical rule-based EMS (§3.3) in the forward simulator, on one plant
// (core/plant/vehicle_plant.hpp), so their fuel is comparable. Used by `hhv dp`, `hhv simulate`,
// `hhv compare` and the design studies (design/evaluate.cpp).
//
// Final pressure: the DP holds the end pressure in VehicleProblem::final_window() (boundary line);
// a rule-based run ends wherever its rules take it, so compare the eq (3.17)-corrected fuel
// (controllers/run_evaluation.hpp). Outcomes are values: a run that cannot follow the cycle comes
// back with RunStatus::kInfeasible and a message naming the step, not as an exception.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controllers/ecms.hpp"
#include "controllers/mpc.hpp"
#include "controllers/rule_based.hpp"
#include "controllers/run_evaluation.hpp"
#include "controllers/simulator.hpp"
#include "core/drive_cycle.hpp"
#include "core/plant/vehicle_plant.hpp"
#include "core/vehicle_config.hpp"
#include "dp/problems/vehicle_problem.hpp"

namespace hhv::ctl {

/// The rule-based EMS's options (RuleBasedStrategy, controllers/shift_schedule.hpp), for "rule"
/// and "rule-opt" (both on the same schedule).
struct RuleOptions {
  std::string schedule = "dp";  ///< economic | dynamic | dp | a CSV file
  double hysteresis_kmh = 3.0;  ///< upshift − downshift speed offset
  RuleParameters parameters;    ///< "rule": the thesis's thresholds (the reserve is an option)
  /// "rule-opt": its frozen thresholds (controllers/rule_parameters_file.hpp), a name on the data
  /// path (data/ems/NAME.toml) or a file; read when `calibrated` is not given.
  std::string calibrated_file = "rule_opt";
  std::optional<RuleParameters> calibrated;
  /// @throws InputError naming the option and the rule.
  void validate() const;
};

struct EmsOptions {
  plant::PlantOptions plant;
  dp::VehicleProblemOptions problem;
  RuleOptions rule;
  EcmsOptions ecms;              ///< the ECMS and A-ECMS strategies
  MpcOptions mpc;                ///< the receding-horizon DP (its sub-DPs run on `threads`)
  int threads = 0;               ///< OpenMP threads of the DP (0 = OpenMP default)
  std::optional<double> p0;      ///< Pa, initial HPA pressure; default hpa.pressure_initial
  bool keep_cost_to_go = false;  ///< solve_dp: return J_k at every node (DpRun::cost_to_go)
  /// Called from the DP's master thread with (steps prepared so far, their total).
  std::function<void(std::size_t, std::size_t)> dp_progress;
};

/// One vehicle on one cycle: the plant, the DP problem over it, and the initial pressure.
struct EmsCase {
  VehicleConfig vehicle;
  plant::VehiclePlant plant;
  dp::VehicleProblem problem;
  double p0 = 0;  ///< Pa (0 for the original)
  /// @throws InputError for bad options or a p0 outside [pressure_min, pressure_max]. `table`: a
  /// shared plant::VehiclePlant::StepTable of this cycle (sweeps), or null.
  EmsCase(const VehicleConfig& v, const DriveCycle& cycle, const EmsOptions& o,
          std::shared_ptr<const plant::VehiclePlant::StepTable> table = nullptr);
  EmsCase(const EmsCase&) = delete;
};

/// What the DP engine reports besides the run.
struct DpRunInfo {
  dp::VehicleProblem::Window window;  ///< Pa, the final window used (PHHV)
  std::uint64_t evaluations = 0;
  int threads = 0;
  std::size_t memory_bytes = 0;
  std::vector<double> cost_to_go;  ///< kg, (steps + 1) × nodes with EmsOptions::keep_cost_to_go
};

struct EvaluatedRun {
  Run run;             ///< run.status, run.message: completed or where it became infeasible
  RunMetrics metrics;  ///< of a completed run
  double solve_seconds = 0;
  double step_seconds_max = 0;  ///< the slowest step of a simulated run (wall time)
  DpRunInfo dp;                 ///< solve_dp only
  bool ok() const { return run.ok(); }
};

/// The DP on the case's plant, end window final_window(window_lo) (PHHV; default from p0).
EvaluatedRun solve_dp(EmsCase& c, const EmsOptions& o, std::optional<double> window_lo = {});
/// Steps of a run with the engine coupled and driving: (speed, pedal, gear) for Fig. 3.8.
std::vector<GearSample> gear_samples(const VehiclePlant& plant, const Run& run);
/// Whether the schedule o.rule.schedule is made from a DP run of the case.
inline bool schedule_needs_dp(const EmsOptions& o) { return o.rule.schedule == "dp"; }
/// The schedule named by o.rule.schedule; for "dp" from `dp_run`, a completed solve_dp() of the
/// case. @throws InputError for an unknown schedule or a bad option.
ShiftSchedule make_schedule(EmsCase& c, const EmsOptions& o, const EvaluatedRun* dp_run);
/// The rule-based EMS (RuleBasedStrategy) with `schedule` and o.rule.parameters from p0.
EvaluatedRun simulate_rule(EmsCase& c, const EmsOptions& o, const ShiftSchedule& schedule);
/// The same with the thresholds `parameters`, reported as strategy `name`.
EvaluatedRun simulate_rule(EmsCase& c, const ShiftSchedule& schedule, const RuleParameters& parameters,
                           const std::string& name);
/// The strategies by name: "rule" and "rule-opt" (they need `schedule`), "ecms", "aecms", "mpc".
inline const std::vector<std::string>& strategy_names() {
  static const std::vector<std::string> names{"rule", "rule-opt", "ecms", "aecms", "mpc"};
  return names;
}
/// @throws InputError unless `strategy` is one of strategy_names().
void require_strategy_name(const std::string& strategy);
/// Whether the strategy runs on the rule's shift schedule (make_schedule).
inline bool uses_schedule(const std::string& strategy) { return strategy == "rule" || strategy == "rule-opt"; }
/// o with o.rule.calibrated read from o.rule.calibrated_file unless given. @throws InputError as
/// read_rule_parameters does.
EmsOptions with_calibrated_rule(const EmsOptions& o);
/// The named strategy in the forward simulator from p0, evaluated. @throws InputError for an
/// unknown name or bad options.
EvaluatedRun simulate_strategy(EmsCase& c, const EmsOptions& o, const std::string& strategy,
                               const ShiftSchedule* schedule);

}  // namespace hhv::ctl
