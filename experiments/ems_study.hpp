// Output of the rule-based-vs-DP study of thesis §3.4–3.5 (Table 3.1, Fig. 3.10–3.19), shared by
// `hhv simulate` and `hhv compare`: summaries and HDF5 groups of the runs of a ctl::EmsCase
// (controllers/ems_case.hpp, where the DP and the rule-based EMS run on one plant).
//
// `compare` also solves the DP with the end window at the rule's end pressure,
// [p_rule, p_rule + 0.2 MPa]: that DP fuel is a true lower bound of the rule's uncorrected fuel on
// the same plant (`phhv_dp_same_end_g` ≤ `phhv_rule_raw_g`, checked: `lower_bound_holds`).
#pragma once

#include <string>

#include "controllers/ems_case.hpp"
#include "core/drive_cycle.hpp"
#include "core/result_file.hpp"
#include "core/summary.hpp"

namespace hhv::cli {

/// The summary items of a run (fuel, corrected fuel, energies, recovery, shares, balance).
void add_run_summary(Summary& s, const ctl::EmsCase& c, const ctl::EvaluatedRun& r, const DriveCycle& cycle);
/// /<prefix>/series/* (time_s, the DP signals, the strategy's extras); prefix "" writes /series.
void write_run(ResultFile& f, const ctl::EmsCase& c, const ctl::Run& run, const DriveCycle& cycle,
               const std::string& prefix);
void write_schedule(ResultFile& f, const ctl::ShiftSchedule& s, const std::string& group);
/// The gear distribution of a run (Fig. 3.8): speed_kmh, pedal, gear of its engine-driving steps.
void write_gear_distribution(ResultFile& f, const ctl::EmsCase& c, const ctl::Run& run, const std::string& group);
/// Fig. 3.3–3.4 curves of the case's braking geometry under `group`.
void write_braking_curves(ResultFile& f, const ctl::EmsCase& c, const std::string& group);

}  // namespace hhv::cli
