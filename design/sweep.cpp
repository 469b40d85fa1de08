#include "design/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/error.hpp"

namespace hhv::design {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool is_set(const std::atomic<bool>* flag) { return flag != nullptr && flag->load(); }

// Runs compute(j) for j in [0, n) on `outer` threads until all are done or `cancel` is set (no
// point starts after that); the calling thread hands every result to deliver() as it arrives and
// calls poll() while it waits. Returns once every thread has stopped, every result is delivered
// and poll() returned true; rethrows the first exception of compute, deliver or poll.
template <class Compute, class Deliver, class Poll>
void run_pool(std::size_t n, int outer, const std::atomic<bool>* cancel, Compute compute, Deliver deliver, Poll poll) {
  std::mutex mu;
  std::condition_variable cv;
  std::deque<PointRecord> queue;
  std::exception_ptr error;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  const int count =
      n == 0 ? 0 : static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(outer, 1)), n));
  int running = count;  // guarded by mu
  std::vector<std::thread> threads;
  for (int t = 0; t < count; ++t) {
    threads.emplace_back([&] {
      for (std::size_t j; !stop && !is_set(cancel) && (j = next++) < n;) {
        try {
          PointRecord r = compute(j);
          std::lock_guard lock(mu);
          queue.push_back(std::move(r));
        } catch (...) {
          std::lock_guard lock(mu);
          if (!error) error = std::current_exception();
          stop = true;
        }
        cv.notify_one();
      }
      std::lock_guard lock(mu);
      --running;
      cv.notify_one();
    });
  }
  const auto join = [&] {
    stop = true;
    for (auto& t : threads) t.join();
  };
  try {
    for (;;) {
      std::deque<PointRecord> batch;
      bool threads_done = false;
      {
        std::unique_lock lock(mu);
        cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return !queue.empty() || error || running == 0; });
        if (error) break;
        batch.swap(queue);
        threads_done = running == 0;
      }
      for (auto& r : batch) deliver(r);
      if (poll() && threads_done) break;
    }
  } catch (...) {
    join();
    throw;
  }
  join();
  if (error) std::rethrow_exception(error);
}

// A point as one MPI message: index, row, timing. An empty message: the sending rank has stopped.
std::vector<double> to_message(const PointRecord& r) {
  std::vector<double> m{static_cast<double>(r.index)};
  m.insert(m.end(), r.row.begin(), r.row.end());
  m.insert(m.end(), r.timing.begin(), r.timing.end());
  return m;
}

PointRecord from_message(const std::vector<double>& m, std::size_t width, std::size_t timing_width) {
  if (m.size() != 1 + width + timing_width) throw std::runtime_error("sweep: malformed message from a rank");
  PointRecord r;
  r.index = static_cast<std::size_t>(m[0]);
  r.row.assign(m.begin() + 1, m.begin() + 1 + static_cast<std::ptrdiff_t>(width));
  r.timing.assign(m.begin() + 1 + static_cast<std::ptrdiff_t>(width), m.end());
  return r;
}

}  // namespace

void SweepOptions::validate() const {
  HHV_THROW_UNLESS(cores >= 0, "SweepOptions::cores = " + std::to_string(cores) +
                                   " must be >= 0 (0: the study's threads, else every core)");
}

void split_threads(int cores, std::size_t points, int& outer, int& inner) {
  cores = std::max(cores, 1);
  outer = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(cores), points)));
  inner = std::max(1, cores / outer);
}

int default_cores(const MpiContext& mpi) {
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, hw / std::max(1, mpi.local_size()));
}

int resolve_cores(int requested, const Study& study, int available) {
  return requested > 0 ? requested : (study.threads > 0 ? study.threads : available);
}

std::vector<PointMetrics> evaluate_parallel(const Evaluator& ev, const std::vector<std::vector<double>>& xs,
                                            int cores) {
  int outer = 1, inner = 1;
  split_threads(cores, xs.size(), outer, inner);
  std::vector<PointMetrics> out(xs.size());
  std::mutex mu;
  std::vector<std::thread> threads;
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  for (int t = 0; t < outer; ++t) {
    threads.emplace_back([&] {
      for (std::size_t j; (j = next++) < xs.size();) {
        try {
          out[j] = ev.evaluate(xs[j], inner);
        } catch (...) {
          std::lock_guard lock(mu);
          if (!error) error = std::current_exception();
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

SweepResult evaluate_sweep(const Evaluator& ev, std::vector<PointRecord> finished, const SweepOptions& options,
                           const MpiContext& mpi) {
  options.validate();
  const auto t0 = Clock::now();
  const Study& study = ev.study();
  const std::size_t width = ev.columns().size(), timing_width = ev.timing_columns().size();
  SweepResult out;
  out.root = mpi.rank() == 0;
  out.total = study.num_points();
  out.ranks = mpi.size();

  std::map<std::size_t, PointRecord> done;
  if (out.root) {
    for (auto& r : finished) {
      HHV_THROW_UNLESS(r.index < out.total, "evaluate_sweep: finished point " + std::to_string(r.index) +
                                                " is not a point of the study (" + std::to_string(out.total) +
                                                " points)");
      HHV_THROW_UNLESS(r.row.size() == width && r.timing.size() == timing_width,
                       "evaluate_sweep: finished point " + std::to_string(r.index) + " has " +
                           std::to_string(r.row.size()) + " + " + std::to_string(r.timing.size()) +
                           " values, the study's points " + std::to_string(width) + " + " +
                           std::to_string(timing_width));
      const std::size_t i = r.index;
      done[i] = std::move(r);
    }
  }
  out.resumed = done.size();

  // Every rank learns which points are left and takes every ranks-th of them.
  std::vector<double> done_indices;
  for (const auto& [i, r] : done) done_indices.push_back(static_cast<double>(i));
  mpi.broadcast(done_indices);
  std::vector<char> is_done(out.total, 0);
  for (double d : done_indices) is_done[static_cast<std::size_t>(d)] = 1;
  std::vector<std::size_t> remaining, mine;
  for (std::size_t i = 0; i < out.total; ++i)
    if (!is_done[i]) remaining.push_back(i);
  for (std::size_t j = 0; j < remaining.size(); ++j)
    if (static_cast<int>(j % static_cast<std::size_t>(mpi.size())) == mpi.rank()) mine.push_back(remaining[j]);

  const int cores = resolve_cores(options.cores, study, default_cores(mpi));
  split_threads(cores, mine.size(), out.threads_outer, out.threads_inner);

  SweepProgress progress;
  progress.points = out.total;
  progress.resumed = out.resumed;
  progress.to_do = remaining.size();
  progress.ranks = out.ranks;
  progress.threads_outer = out.threads_outer;
  progress.threads_inner = out.threads_inner;
  if (out.root && options.progress) options.progress(progress);

  const auto t_start = Clock::now();
  const int inner = out.threads_inner;
  auto compute = [&](std::size_t j) {
    PointRecord r;
    r.index = mine[j];
    const PointMetrics pm = ev.evaluate(study.point(r.index), inner);
    r.row = ev.row(pm);
    r.timing = ev.timing_row(pm);
    return r;
  };
  if (out.root) {
    auto deliver = [&](PointRecord& r) {
      ++out.computed;
      if (options.progress) {
        progress.computed = out.computed;
        progress.elapsed_seconds = seconds_since(t_start);
        progress.point = &r;
        options.progress(progress);
      }
      const std::size_t i = r.index;
      done[i] = std::move(r);
    };
    int stopped_ranks = 0;
    std::vector<double> message;
    run_pool(mine.size(), out.threads_outer, options.cancel, compute, deliver, [&] {
      while (mpi.try_receive(message)) {
        if (message.empty()) {
          ++stopped_ranks;
        } else {
          PointRecord r = from_message(message, width, timing_width);
          deliver(r);
        }
      }
      return stopped_ranks == mpi.size() - 1;
    });
  } else {
    std::size_t sent = 0;
    run_pool(
        mine.size(), out.threads_outer, options.cancel, compute,
        [&](PointRecord& r) {
          mpi.send_to_root(to_message(r));
          ++sent;
        },
        [] { return true; });
    mpi.send_to_root({});
    if (sent < mine.size()) out.status = SweepStatus::kCancelled;
  }
  mpi.barrier();

  if (out.root) {
    for (auto& [i, r] : done) out.points.push_back(std::move(r));
    if (out.points.size() < out.total) out.status = SweepStatus::kCancelled;
  }
  out.wall_seconds = seconds_since(t0);
  return out;
}

}  // namespace hhv::design
