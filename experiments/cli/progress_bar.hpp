// Progress on stderr for long runs: a percentage bar for solves, drawn only when stderr is a
// terminal and the solve has run for more than a second, and ended with a newline when it reaches
// 100 %, so that one bar serves several solves in a row (hhv compare); and the progress lines of a
// sweep (points done, rate, ETA), which go to logs as well; and the progress of `hhv reproduce` over
// its experiments (a bar with the experiment's name and the ETA on a terminal, lines otherwise).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

#include "design/sweep.hpp"
#include "experiments/reproduce.hpp"

namespace hhv::cli {

/// --quiet, which every command has (cli.cpp): no progress of any kind on stderr. Errors and
/// notes about the result still go there.
void set_quiet(bool quiet);
bool quiet();

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  /// `done` of `total` units of work.
  void update(std::size_t done, std::size_t total);

 private:
  std::string label_;
  bool tty_ = false, shown_ = false;
  int last_ = -1;
  std::chrono::steady_clock::time_point t0_;
};

/// A sweep's design::SweepOptions::progress lines: the plan before the first point, then points
/// done, rate and ETA at most once a second (and at the last point).
class SweepProgressLines {
 public:
  /// `label` begins each line ("hhv sweep").
  explicit SweepProgressLines(std::string label);
  void operator()(const design::SweepProgress& p);

 private:
  std::string label_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now() - std::chrono::seconds(10);
};

/// `hhv reproduce`'s experiments: on a terminal one bar redrawn as each starts and ends; otherwise
/// a line when each starts and one when it ends (its exit code and time), each with the ETA.
class ExperimentProgress {
 public:
  ExperimentProgress();
  void operator()(const experiments::ReproduceProgress& p);

 private:
  bool tty_ = false;
};

}  // namespace hhv::cli
