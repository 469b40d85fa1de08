// The files of `hhv sweep` (experiments/cli/cmd_sweep.cpp): the result file OUT, written
// atomically (core/result_file.hpp) once every point is done, and its checkpoint OUT.checkpoint
// (design/checkpoint.hpp), one line appended per point as it finishes and removed once OUT is
// committed.
//
// Result file:
//   /         the root attributes of core/result_file.hpp; config_toml is the study's base vehicle
//   /points   design/sweep_table.hpp points_table (its `fingerprint` attribute: the study's)
//   /timing   timing_table
//   /study    attributes study_toml (the study file) and fingerprint
//   /summary  sweep_summary
// A sweep resumes from both: the rows of a result file of the same study (same fingerprint and
// columns) and the points of the checkpoint count as finished, so that a killed sweep computes
// only what is missing and a finished one, run again, computes nothing.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/summary.hpp"
#include "design/evaluate.hpp"
#include "design/point_table.hpp"
#include "design/sweep.hpp"

namespace hhv::cli {

/// The points of the evaluator's study already finished in `output` and in its checkpoint (the
/// records the open, locked design::Checkpoint read).
std::vector<design::PointRecord> finished_points(const design::Evaluator& evaluator,
                                                 const std::filesystem::path& output,
                                                 const std::map<std::size_t, design::PointRecord>& checkpointed);

/// Writes the result file (atomically). @throws InputError when it cannot be written.
void write_sweep_result(const std::filesystem::path& output, const std::string& command_line,
                        const design::Evaluator& evaluator, const design::SweepResult& result, const Summary& summary);

}  // namespace hhv::cli
