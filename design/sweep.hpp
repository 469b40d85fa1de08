// Sweeps: every point of a study's axes through the Evaluator (design/evaluate.hpp), in parallel,
// into a SweepResult of values. What happens around it is the caller's: which points count as
// finished already (a resumed sweep), what to do with each point as it finishes (a checkpoint,
// design/checkpoint.hpp), what to print and where the table goes (design/sweep_table.hpp makes the
// tables and the summary). This library opens no file and prints nothing.
//
// Inside one process the points run on `outer` threads with `inner` OpenMP threads in each DP
// solve, outer × inner = the cores given (outer = min(cores, points)); DP results do not depend
// on the thread counts (dp/solver.hpp), so neither does the table. Under MPI (design/mpi_context.hpp)
// the points left to do are dealt round-robin to the ranks; each rank runs its share the same way
// and sends every finished point to rank 0, then a last message saying it has stopped. Rank 0
// hands every point, its own and the others', to the progress callback as it arrives and returns
// them all. Without mpirun the process is rank 0 of 1.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "design/evaluate.hpp"
#include "design/mpi_context.hpp"
#include "design/point_table.hpp"
#include "design/study.hpp"

namespace hhv::design {

/// Where a sweep stands, for SweepOptions::progress.
struct SweepProgress {
  std::size_t points = 0;    ///< in the study
  std::size_t resumed = 0;   ///< given as finished
  std::size_t to_do = 0;     ///< left to compute in this call, over all ranks
  std::size_t computed = 0;  ///< computed in this call so far
  int ranks = 1, threads_outer = 1, threads_inner = 1;
  double elapsed_seconds = 0;          ///< since the first point started
  const PointRecord* point = nullptr;  ///< the point just finished; nullptr in the call before the first
};

struct SweepOptions {
  /// Cores of this rank, shared by point threads and DP threads. 0 (default): the study's
  /// `threads`, or when that is 0 too, the machine's hardware threads over the ranks on it.
  int cores = 0;
  /// Rank 0: called on the calling thread once before the first point and then after every point
  /// finished in this call (its own and the other ranks'), in the order they finish; the place to
  /// keep each point (a checkpoint) and to report progress. Default: none. An exception thrown
  /// from it stops the sweep and propagates out of evaluate_sweep.
  std::function<void(const SweepProgress&)> progress;
  /// Read before each point starts: once it is true no further point starts, the points running
  /// finish and reach `progress`, and evaluate_sweep returns SweepStatus::kCancelled. Under MPI
  /// every rank reads its own token and rank 0 returns once every rank has stopped. Default
  /// nullptr: never cancelled.
  const std::atomic<bool>* cancel = nullptr;

  /// @throws InputError naming the field and the rule it broke.
  void validate() const;
};

enum class SweepStatus {
  kCompleted,  ///< every point of the study is in SweepResult::points
  kCancelled,  ///< stopped by SweepOptions::cancel; the points finished so far are there
};

struct SweepResult {
  SweepStatus status = SweepStatus::kCompleted;
  bool root = true;                 ///< rank 0; the other ranks' results hold no points
  std::vector<PointRecord> points;  ///< rank 0: every finished point, given and computed, in point order
  std::size_t total = 0;            ///< points of the study
  std::size_t resumed = 0;          ///< of them given as finished
  std::size_t computed = 0;         ///< computed in this call, over all ranks
  int ranks = 1, threads_outer = 1, threads_inner = 1;
  double wall_seconds = 0;  ///< of this call
};

/// outer × inner ≤ cores with outer = min(cores, points), inner = cores / outer (both ≥ 1).
void split_threads(int cores, std::size_t points, int& outer, int& inner);

/// The cores one rank uses by default: hardware threads / ranks on this machine.
int default_cores(const MpiContext& mpi);
/// The cores to use: `requested` if > 0, else study.threads if > 0, else `available`.
int resolve_cores(int requested, const Study& study, int available);

/// Evaluates every point of the evaluator's study that is not in `finished` (read on rank 0 only;
/// rows as Evaluator::row and timing_row give them) and returns them all, `finished` included.
/// Every rank of `mpi` calls it. An exception on one rank of several leaves the others waiting
/// for it: the caller ends the job (MpiContext::abort).
/// @throws InputError for invalid options or a finished point that is not one of the study's.
SweepResult evaluate_sweep(const Evaluator& evaluator, std::vector<PointRecord> finished, const SweepOptions& options,
                           const MpiContext& mpi);

/// Evaluates design vectors in parallel (the same thread split), results in the order given.
std::vector<PointMetrics> evaluate_parallel(const Evaluator& ev, const std::vector<std::vector<double>>& xs, int cores);

}  // namespace hhv::design
