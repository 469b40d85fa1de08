// The rule-based-vs-DP study of thesis §3.4–3.5 (Table 3.1, Fig. 3.10–3.19), shared by
// `hhv simulate` and `hhv compare`: one VehicleProblem per vehicle and cycle is the plant of both
// the DP and the forward simulator (controllers/simulator.hpp), so their fuel is comparable.
//
// Final pressure: the DP holds the end pressure in [p0, p0 + 0.2 MPa] (boundary line, as `hhv dp`);
// a rule-based run ends wherever its rules take it. Both are corrected to p0 by eq (3.17) with
// their own mean HPM efficiency and BSFC, as Table 3.1 does. Because eq (3.17) is an estimate,
// `compare` also solves the DP with the end window at the rule's end pressure,
// [p_rule, p_rule + 0.2 MPa]: that DP fuel is a true lower bound of the rule's uncorrected fuel on
// the same plant (`phhv_dp_same_end_g` ≤ `phhv_rule_raw_g`, checked: `lower_bound_holds`).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "controllers/rule_based.hpp"
#include "controllers/simulator.hpp"
#include "core/drive_cycle.hpp"
#include "core/result_file.hpp"
#include "core/summary.hpp"
#include "core/vehicle_config.hpp"
#include "dp/problems/vehicle_problem.hpp"

namespace hhv::cli {

struct EmsOptions {
  std::size_t grid_pressure = 231, grid_displacement = 101;
  int threads = 0;
  bool cap_demand = false;
  std::optional<double> p0;             ///< Pa; default hpa.pressure_initial
  double final_tolerance = 0.2e6;       ///< Pa, DP end window [p0, p0 + this]
  std::string schedule = "dp";          ///< economic | dynamic | dp | a CSV file
  double hysteresis_kmh = 3.0;
  double pressure_reserve = 1.0e6;      ///< Pa above P_min the rule keeps (RuleBasedStrategy)
  bool progress = false;                ///< DP progress bar on stderr (when it is a terminal)
};

/// One vehicle on one cycle: the plant, and runs on it.
struct EmsCase {
  VehicleConfig vehicle;
  dp::VehicleProblem problem;
  ctl::Plant plant;
  EmsCase(const VehicleConfig& v, const DriveCycle& cycle, const EmsOptions& o);
  EmsCase(const EmsCase&) = delete;
  double p0 = 0;  ///< Pa (0 for the original)
};

struct EvaluatedRun {
  ctl::Run run;
  ctl::RunMetrics metrics;
  double solve_seconds = 0;
};

/// The DP on the case's plant, end window [lo, hi] (PHHV). @throws InfeasibleError.
EvaluatedRun solve_dp(EmsCase& c, const EmsOptions& o, std::optional<double> window_lo = {},
                      std::optional<double> window_hi = {});
/// Steps of a run with the engine coupled and driving: (speed, pedal, gear) for Fig. 3.8.
std::vector<ctl::GearSample> gear_samples(const ctl::Plant& plant, const ctl::Run& run);
/// The schedule named by o.schedule; `dp_run` is used (and solved if null) for "dp".
ctl::ShiftSchedule make_schedule(EmsCase& c, const EmsOptions& o, const EvaluatedRun* dp_run);
EvaluatedRun simulate_rule(EmsCase& c, const EmsOptions& o, const ctl::ShiftSchedule& schedule);

/// The summary items of a run (fuel, corrected fuel, energies, recovery, shares, balance).
void add_run_summary(Summary& s, const EmsCase& c, const EvaluatedRun& r, const DriveCycle& cycle);
/// /<prefix>/series/* (time_s, the DP signals, the strategy's extras); prefix "" writes /series.
void write_run(ResultFile& f, const EmsCase& c, const ctl::Run& run, const DriveCycle& cycle, const std::string& prefix);
void write_schedule(ResultFile& f, const ctl::ShiftSchedule& s, const std::string& group);
/// The gear distribution of a run (Fig. 3.8): speed_kmh, pedal, gear of its engine-driving steps.
void write_gear_distribution(ResultFile& f, const EmsCase& c, const ctl::Run& run, const std::string& group);
/// Fig. 3.3–3.4 curves of the case's braking geometry under `group`.
void write_braking_curves(ResultFile& f, const EmsCase& c, const std::string& group);

}  // namespace hhv::cli
