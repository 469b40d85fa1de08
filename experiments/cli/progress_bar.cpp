#include "experiments/cli/progress_bar.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace hhv::cli {
namespace {
bool g_quiet = false;
}  // namespace

void set_quiet(bool quiet) { g_quiet = quiet; }
bool quiet() { return g_quiet; }

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), tty_(isatty(2) != 0), t0_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(std::size_t done, std::size_t total) {
  if (!tty_ || total == 0 || quiet()) return;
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

namespace hhv::cli {
namespace {

std::string format_seconds(double s) {
  char b[32];
  if (!std::isfinite(s)) return "?";
  if (s < 120)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200)
    std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else
    std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

}  // namespace

SweepProgressLines::SweepProgressLines(std::string label) : label_(std::move(label)) {}

void SweepProgressLines::operator()(const design::SweepProgress& p) {
  using Clock = std::chrono::steady_clock;
  if (quiet()) return;
  if (p.point == nullptr) {
    std::fprintf(stderr, "%s: %zu points, %zu finished before, %zu to do on %d rank(s), %d x %d threads per rank\n",
                 label_.c_str(), p.points, p.resumed, p.to_do, p.ranks, p.threads_outer, p.threads_inner);
    return;
  }
  if (Clock::now() - last_ < std::chrono::seconds(1) && p.computed != p.to_do) return;
  last_ = Clock::now();
  const double rate = p.elapsed_seconds > 0 ? static_cast<double>(p.computed) / p.elapsed_seconds : 0.0;
  const double eta = rate > 0 ? static_cast<double>(p.to_do - p.computed) / rate : NAN;
  std::fprintf(stderr, "%s: %zu/%zu points done, %.2f points/s, ETA %s\n", label_.c_str(), p.resumed + p.computed,
               p.points, rate, format_seconds(eta).c_str());
  std::fflush(stderr);
}

}  // namespace hhv::cli

namespace hhv::cli {

ExperimentProgress::ExperimentProgress() : tty_(isatty(2) != 0) {}

void ExperimentProgress::operator()(const experiments::ReproduceProgress& p) {
  const std::size_t done = p.index + (p.finished ? 1 : 0);
  const std::string eta = format_seconds(p.eta_seconds);
  if (tty_) {
    const int w = 30, n = static_cast<int>(w * done / p.total);
    std::fprintf(stderr, "\r\033[Khhv reproduce [%.*s%*s] %zu/%zu %s%s, ETA %s", n, "##############################",
                 w - n, "", done, p.total, p.finished ? "done " : "", p.experiment->name.c_str(), eta.c_str());
    if (p.finished && done == p.total) std::fprintf(stderr, "\n");
  } else if (p.finished) {
    std::fprintf(stderr, "hhv reproduce: %zu/%zu %s: %s in %.1f s, ETA %s\n", done, p.total,
                 p.experiment->name.c_str(), p.exit_code == 0 ? "done" : ("exit " + std::to_string(p.exit_code)).c_str(),
                 p.seconds, eta.c_str());
  } else {
    std::fprintf(stderr, "hhv reproduce: %zu/%zu %s started, ETA %s\n", p.index + 1, p.total, p.experiment->name.c_str(),
                 eta.c_str());
  }
  std::fflush(stderr);
}

}  // namespace hhv::cli
