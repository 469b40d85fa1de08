#include "experiments/cli/progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace hhv::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), tty_(isatty(2) != 0), t0_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(std::size_t done, std::size_t total) {
  if (!tty_ || total == 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total && std::chrono::duration<double>(now - t0_).count() < 1.0) return;
  const int pct = static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(total));
  if (done >= total) {  // the solve is over: end the bar's line, start the next solve afresh
    if (shown_) std::fprintf(stderr, "\r%s [%s] 100%%\n", label_.c_str(), "########################################");
    shown_ = false;
    last_ = -1;
    t0_ = now;
    return;
  }
  if (pct == last_) return;
  last_ = pct;
  shown_ = true;
  const int w = 40, n = pct * w / 100;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", label_.c_str(), n, "########################################", w - n, "",
               pct);
  std::fflush(stderr);
}

}  // namespace hhv::cli
