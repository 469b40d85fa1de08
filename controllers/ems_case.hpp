// One vehicle on one cycle, and the two energy managements of thesis §3.4–3.5 on it: the DP
// (§3.2) and the practical rule-based EMS (§3.3) in the forward simulator, on one plant (a single
// dp::VehicleProblem), so their fuel is comparable. Used by `hhv simulate`, `hhv compare` and the
// design studies (design/evaluate.cpp).
//
// Final pressure: the DP holds the end pressure in [p0, p0 + final_tolerance] (boundary line, as
// `hhv dp`), widened to one grid spacing on grids coarser than the tolerance; a rule-based run
// ends wherever its rules take it, so compare the eq (3.17)-corrected fuel (RunMetrics).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controllers/rule_based.hpp"
#include "controllers/simulator.hpp"
#include "core/drive_cycle.hpp"
#include "core/vehicle_config.hpp"
#include "dp/problems/vehicle_problem.hpp"

namespace hhv::ctl {

struct EmsOptions {
  std::size_t grid_pressure = 231, grid_displacement = 101;
  int threads = 0;                      ///< OpenMP threads of the DP (0 = OpenMP default)
  bool cap_demand = false;
  std::optional<double> p0;             ///< Pa; default hpa.pressure_initial
  double final_tolerance = 0.2e6;       ///< Pa, DP end window [p0, p0 + this]
  std::string schedule = "dp";          ///< economic | dynamic | dp | a CSV file
  double hysteresis_kmh = 3.0;
  double pressure_reserve = 1.0e6;      ///< Pa above P_min the rule keeps (RuleBasedStrategy)
  /// Called from the DP's master thread with (prepare_step calls so far, their total).
  std::function<void(std::size_t, std::size_t)> dp_progress;
};

/// The options of the DP problem that EmsOptions sets.
dp::VehicleProblemOptions problem_options(const EmsOptions& o);

/// One vehicle on one cycle: the plant, and runs on it.
struct EmsCase {
  VehicleConfig vehicle;
  dp::VehicleProblem problem;
  Plant plant;
  double p0 = 0;  ///< Pa (0 for the original)
  /// @throws InputError for bad options or a p0 outside [P_min, P_max]. `table`: a shared
  /// dp::VehicleProblem::StepTable of this cycle (sweeps), or null.
  EmsCase(const VehicleConfig& v, const DriveCycle& cycle, const EmsOptions& o,
          std::shared_ptr<const dp::VehicleProblem::StepTable> table = nullptr);
  EmsCase(const EmsCase&) = delete;
};

struct EvaluatedRun {
  Run run;
  RunMetrics metrics;
  double solve_seconds = 0;
};

/// The DP on the case's plant, end window [lo, hi] (PHHV; default [p0, p0 + final_tolerance]).
/// @throws InfeasibleError naming the step when no control sequence follows the cycle.
EvaluatedRun solve_dp(EmsCase& c, const EmsOptions& o, std::optional<double> window_lo = {},
                      std::optional<double> window_hi = {});
/// Steps of a run with the engine coupled and driving: (speed, pedal, gear) for Fig. 3.8.
std::vector<GearSample> gear_samples(const Plant& plant, const Run& run);
/// The schedule named by o.schedule; `dp_run` is used (and solved if null) for "dp".
/// @throws InputError for an unknown schedule or a bad hysteresis.
ShiftSchedule make_schedule(EmsCase& c, const EmsOptions& o, const EvaluatedRun* dp_run);
/// The rule-based EMS (RuleBasedStrategy) with `schedule` from p0. @throws InfeasibleError.
EvaluatedRun simulate_rule(EmsCase& c, const EmsOptions& o, const ShiftSchedule& schedule);

}  // namespace hhv::ctl
