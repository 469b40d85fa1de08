// The reports of the energy-management runs (thesis §3.2–3.5): `hhv dp`, `hhv simulate` and
// `hhv compare` (Table 3.1). Each runs its cases through the library entry points
// (controllers/ems_case.hpp), builds the one Summary the command prints (--json) and stores in
// /summary, and writes its result file's groups (experiments/run_output.hpp). The command layer
// (experiments/cli) and the Python package (python/) both call these, so that their keys and
// numbers cannot drift apart.
//
// A run that cannot follow its cycle throws InfeasibleError with the run's message (exit 3).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "controllers/ems_case.hpp"
#include "controllers/gap_decomposition.hpp"
#include "core/drive_cycle.hpp"
#include "core/result_file.hpp"
#include "core/summary.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::experiments {

/// The run if it completed; @throws InfeasibleError with its message otherwise.
const ctl::EvaluatedRun& require_completed(const ctl::EvaluatedRun& run);

/// `hhv dp`: the DP on one vehicle over one cycle.
struct DpReport {
  std::unique_ptr<ctl::EmsCase> ems_case;
  ctl::EvaluatedRun run;
  /// vehicle, cycle, mass_kg, the run's keys (ctl::add_run_summary), capped_speed_shortfall_kmh
  /// (cap_demand), final_window_MPa and final_state_method (PHHV), shift_penalty_g (when > 0), the
  /// engine's solve_seconds, evaluations, threads, memory_MB and grid.
  Summary summary;
};
/// @throws InputError for bad options, InfeasibleError.
DpReport dp_report(const VehicleConfig& vehicle, const DriveCycle& cycle, const ctl::EmsOptions& options);
/// The run's groups under `prefix` ("" for /series), its grids and, when kept, J_k (cost_to_go_kg).
void write_dp_report(ResultFile& f, const DpReport& report, const DriveCycle& cycle, const std::string& prefix);

/// `hhv simulate`: a practical strategy ("rule", "ecms", "aecms") in the forward simulator.
struct SimulateReport {
  std::unique_ptr<ctl::EmsCase> ems_case;
  /// the rule's (made from a DP run for "dp"; rule-opt's before its offsets); null for the ECMS and the MPC
  std::unique_ptr<ctl::ShiftSchedule> schedule;
  ctl::EvaluatedRun run;
  Summary summary;  ///< vehicle, cycle, mass_kg, strategy, schedule (rule), the run's keys, seconds
};
/// @throws InputError for an unknown strategy or bad options, InfeasibleError.
SimulateReport simulate_report(const VehicleConfig& vehicle, const DriveCycle& cycle, const ctl::EmsOptions& options,
                               const std::string& strategy);
/// /series (and the run's other groups), /schedule (rule), /braking_rule.
void write_simulate_report(ResultFile& f, const SimulateReport& report, const DriveCycle& cycle);

/// `hhv compare` at one mass: the original truck and the PHHV, each by DP and by the rule-based EMS
/// on the same plant, the DP to the rule's end pressure, and each further strategy on the PHHV.
struct CompareReport {
  Summary summary{"compare"};  ///< the keys of `hhv compare --json` (README, "hhv compare")
  double mass = 0;             ///< kg, the PHHV's
  double original_dp = 0, original_rule = 0, phhv_dp = 0, phhv_rule = 0;  ///< g (PHHV corrected, eq 3.17)
  double reduction_dp = 0, reduction_rule = 0, gap_phhv = 0, gap_original = 0;
  double phhv_rule_raw = 0, phhv_rule_p_final = 0, phhv_dp_same_end = 0, recovery_rate = 0;  ///< g, MPa, g, 1
  bool lower_bound = true;  ///< the DP to the same end pressure ≤ the rule's raw fuel, both vehicles
  double distance_m = 0;
  // the runs, for the result file (CompareOptions::keep_runs)
  std::unique_ptr<ctl::EmsCase> original_case, phhv_case;
  ctl::EvaluatedRun original_dp_run, original_rule_run, phhv_dp_run, phhv_rule_run;
  std::unique_ptr<ctl::ShiftSchedule> original_schedule, phhv_schedule;
  std::vector<std::pair<std::string, ctl::EvaluatedRun>> strategy_runs;  ///< the further strategies' (keep_runs)
  std::vector<std::pair<std::string, ctl::GapDecomposition>> decompositions;  ///< per strategy, with `decompose`
};
/// `strategies`: the PHHV's practical strategies besides the DP ("rule" always runs; "ecms" and
/// "aecms" add phhv_<s>_g, phhv_<s>_p_final_MPa, gap_<s> and energy_audit.phhv_<s>). `decompose`:
/// each strategy's gap in parts (controllers/gap_decomposition.hpp, gap_decomposition.<s>).
/// @throws InputError when `phhv` has no hydraulic drive or `original` has one, InfeasibleError.
CompareReport compare_report(const VehicleConfig& phhv, const VehicleConfig& original, const DriveCycle& cycle,
                             const ctl::EmsOptions& options, const std::vector<std::string>& strategies,
                             bool keep_runs, bool decompose = false);
/// /original/{dp,rule,schedule}, /phhv/{dp,rule,schedule,braking_rule}, /phhv/<strategy> of each
/// further strategy, the DP gear distributions and the original's configuration; the report must
/// keep its runs.
void write_compare_report(ResultFile& f, const CompareReport& report, const DriveCycle& cycle);

}  // namespace hhv::experiments
