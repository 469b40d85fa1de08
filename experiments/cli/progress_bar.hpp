// A percentage bar on stderr for long solves: drawn only when stderr is a terminal and the solve
// has run for more than a second, and ended with a newline when it reaches 100 %, so that one bar
// serves several solves in a row (hhv compare).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace hhv::cli {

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

}  // namespace hhv::cli
