// Sweeps (issue 5 §1, §4): every point of a study's axes through the Evaluator, in parallel.
//
// Inside one process the points run on `outer` threads with `inner` OpenMP threads in each DP
// solve, outer × inner = the cores given (outer = min(cores, points)); DP results do not depend
// on the thread counts (dp/solver.hpp), so neither does the table. Under mpirun the points left
// to do are dealt round-robin to the ranks, each rank runs its share the same way, and rank 0
// gathers every finished point, appends it to the checkpoint (design/checkpoint.hpp) and finally
// writes the result file; without mpirun the process is rank 0 of 1.
//
// Result file (core/result_file.hpp, written atomically once all points are done):
//   /points   the table (design/point_table.hpp): `point` index, the axis values, every metric
//             of design/evaluate.hpp; rows in point order (last axis fastest)
//   /timing   per point and case: plant set-up (<case>.setup_s), DP solve (.dp_s) and rule-based
//             simulation (.rule_s) seconds; kept out of /points because they are not reproducible
//   /study    attributes study_toml (the study file) and fingerprint
//   /summary  points, resumed, computed, wall time, threads, the best point
// A result file of the same study (same fingerprint) counts as finished points too, so running a
// finished sweep again recomputes nothing.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/summary.hpp"
#include "design/evaluate.hpp"
#include "design/mpi_context.hpp"
#include "design/study.hpp"

namespace hhv::design {

struct SweepOptions {
  int cores = 0;               ///< cores of this rank; 0 = study.threads, else all of the machine's / local ranks
  long long abort_after = -1;  ///< tests: SIGKILL this process once this many points were checkpointed in this run
  bool progress = true;        ///< points done, rate and ETA on stderr
};

struct SweepOutcome {
  bool root = true;          ///< rank 0 (wrote the file)
  std::size_t total = 0, resumed = 0, computed = 0;
  int outer = 1, inner = 1, ranks = 1;
  double wall_seconds = 0;
  Summary summary;
};

/// outer × inner ≤ cores with outer = min(cores, points), inner = cores / outer (both ≥ 1).
void split_threads(int cores, std::size_t points, int& outer, int& inner);

/// The cores one rank uses by default: hardware threads / ranks on this machine.
int default_cores(const MpiContext& mpi);
/// The cores to use: `requested` (--threads) if > 0, else study.threads if > 0, else `available`.
int resolve_cores(int requested, const Study& study, int available);

/// Runs or resumes the sweep into `output` (rank 0 writes it). @throws InputError.
SweepOutcome run_sweep(const Study& study, const std::filesystem::path& output, const std::string& command_line,
                       const SweepOptions& options, const MpiContext& mpi);

/// Evaluates design vectors in parallel (the same thread split), results in the order given.
std::vector<PointMetrics> evaluate_parallel(const Evaluator& ev, const std::vector<std::vector<double>>& xs, int cores);

}  // namespace hhv::design
