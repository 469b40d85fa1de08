#include "design/sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include "core/error.hpp"
#include "core/result_file.hpp"
#include "core/vehicle_config.hpp"
#include "design/checkpoint.hpp"
#include "design/point_table.hpp"

namespace hhv::design {
namespace {

using Clock = std::chrono::steady_clock;

// Runs compute(j) for j in [0, n) on `outer` threads; the calling thread delivers every result to
// sink() and calls idle() while it waits; returns once all n are delivered and idle() returns true.
template <class Compute, class Sink, class Idle>
void run_pool(std::size_t n, int outer, Compute compute, Sink sink, Idle idle) {
  std::mutex mu;
  std::condition_variable cv;
  std::deque<PointRecord> queue;
  std::exception_ptr error;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  const int nt = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(outer, 1)), std::max<std::size_t>(n, 1)));
  for (int t = 0; t < nt && n > 0; ++t) {
    threads.emplace_back([&] {
      for (std::size_t j; !stop && (j = next++) < n;) {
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
    });
  }
  std::size_t delivered = 0;
  bool remote_done = false;
  try {
    while (delivered < n || !remote_done) {
      std::deque<PointRecord> batch;
      {
        std::unique_lock lock(mu);
        cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return !queue.empty() || error; });
        if (error) break;
        batch.swap(queue);
      }
      for (auto& r : batch) {
        sink(r);
        ++delivered;
      }
      remote_done = idle();
    }
  } catch (...) {
    stop = true;
    for (auto& t : threads) t.join();
    throw;
  }
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

std::string format_seconds(double s) {
  char b[32];
  if (!std::isfinite(s)) return "?";
  if (s < 120) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

}  // namespace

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

std::vector<PointMetrics> evaluate_parallel(const Evaluator& ev, const std::vector<std::vector<double>>& xs, int cores) {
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

SweepOutcome run_sweep(const Study& study, const std::filesystem::path& output, const std::string& command_line,
                       const SweepOptions& options, const MpiContext& mpi) {
  const auto t0 = Clock::now();
  const Evaluator ev(study);
  const std::vector<std::string> columns = ev.columns(), units = ev.column_units(), tcols = ev.timing_columns();
  const std::size_t width = columns.size(), twidth = tcols.size();
  const std::size_t total = study.num_points();
  const std::string fp = study.fingerprint();
  SweepOutcome out;
  out.root = mpi.rank() == 0;
  out.total = total;
  out.ranks = mpi.size();

  // Rank 0: what is finished already (a result file of this study, then the checkpoint).
  std::map<std::size_t, PointRecord> done;
  const auto cp_path = Checkpoint::path_for(output);
  if (out.root) {
    std::error_code ec;
    if (std::filesystem::exists(output, ec) && read_string_attribute(output, "/points", "fingerprint") == fp) {
      const PointTable t = read_point_table(output);
      const std::size_t ip = t.column("point");
      bool same = t.columns.size() == width + 1 && ip == 0;
      for (std::size_t c = 0; same && c < width; ++c) same = t.columns[c + 1] == columns[c];
      PointTable tt;
      try {
        tt = read_point_table(output, "/timing");
      } catch (const InputError&) {
      }
      for (std::size_t i = 0; same && i < t.rows(); ++i) {
        PointRecord r;
        r.index = static_cast<std::size_t>(t.values[0][i]);
        for (std::size_t c = 0; c < width; ++c) r.row.push_back(t.values[c + 1][i]);
        for (std::size_t c = 0; c < twidth; ++c)
          r.timing.push_back(tt.rows() == t.rows() && tt.columns.size() == twidth + 1 ? tt.values[c + 1][i] : NAN);
        if (r.index < total) done[r.index] = std::move(r);
      }
    }
    for (auto& [i, r] : Checkpoint::read(cp_path, fp, width, twidth))
      if (i < total) done[i] = std::move(r);
  }
  out.resumed = done.size();

  // Every rank learns which points are left.
  std::vector<double> done_idx;
  for (const auto& [i, r] : done) done_idx.push_back(static_cast<double>(i));
  mpi.broadcast(done_idx);
  std::vector<char> is_done(total, 0);
  for (double d : done_idx) is_done[static_cast<std::size_t>(d)] = 1;
  std::vector<std::size_t> remaining, mine;
  for (std::size_t i = 0; i < total; ++i)
    if (!is_done[i]) remaining.push_back(i);
  for (std::size_t j = 0; j < remaining.size(); ++j)
    if (static_cast<int>(j % static_cast<std::size_t>(mpi.size())) == mpi.rank()) mine.push_back(remaining[j]);

  const int cores = resolve_cores(options.cores, study, default_cores(mpi));
  split_threads(cores, mine.size(), out.outer, out.inner);

  std::unique_ptr<Checkpoint> cp;
  if (out.root) cp = std::make_unique<Checkpoint>(cp_path, fp, width, twidth);
  if (out.root && options.progress) {
    std::fprintf(stderr, "hhv sweep: %zu points, %zu finished before, %zu to do on %d rank(s), %d x %d threads per rank\n",
                 total, out.resumed, remaining.size(), mpi.size(), out.outer, out.inner);
  }

  std::size_t received = 0;
  const std::size_t expected = remaining.size();
  auto last_print = Clock::now() - std::chrono::seconds(10);
  const auto t_start = Clock::now();
  auto sink_root = [&](PointRecord& r) {
    cp->append(r);
    done[r.index] = r;
    ++received;
    if (options.abort_after >= 0 && static_cast<long long>(received) >= options.abort_after) {
      std::fprintf(stderr, "hhv sweep: --abort-after %lld: killing this process\n", options.abort_after);
      std::fflush(stderr);
      std::raise(SIGKILL);
    }
    if (options.progress && (Clock::now() - last_print > std::chrono::seconds(1) || received == expected)) {
      last_print = Clock::now();
      const double el = std::chrono::duration<double>(Clock::now() - t_start).count();
      const double rate = el > 0 ? static_cast<double>(received) / el : 0.0;
      const double eta = rate > 0 ? static_cast<double>(expected - received) / rate : NAN;
      std::fprintf(stderr, "hhv sweep: %zu/%zu points done, %.2f points/s, ETA %s\n", out.resumed + received, total,
                   rate, format_seconds(eta).c_str());
      std::fflush(stderr);
    }
  };
  auto compute = [&](std::size_t j) {
    PointRecord r;
    r.index = mine[j];
    const std::vector<double> x = study.point(r.index);
    const PointMetrics pm = ev.evaluate(x, out.inner);
    r.row = ev.row(pm);
    r.timing = ev.timing_row(pm);
    return r;
  };
  try {
    if (out.root) {
      std::vector<double> msg;
      run_pool(mine.size(), out.outer, compute, sink_root, [&] {
        while (mpi.try_receive(msg)) {
          if (msg.size() != 1 + width + twidth) throw std::runtime_error("sweep: malformed message from a rank");
          PointRecord r;
          r.index = static_cast<std::size_t>(msg[0]);
          r.row.assign(msg.begin() + 1, msg.begin() + 1 + static_cast<std::ptrdiff_t>(width));
          r.timing.assign(msg.begin() + 1 + static_cast<std::ptrdiff_t>(width), msg.end());
          sink_root(r);
        }
        return received >= expected;
      });
    } else {
      std::vector<double> msg;
      run_pool(mine.size(), out.outer, compute, [&](PointRecord& r) {
        msg.clear();
        msg.push_back(static_cast<double>(r.index));
        msg.insert(msg.end(), r.row.begin(), r.row.end());
        msg.insert(msg.end(), r.timing.begin(), r.timing.end());
        mpi.send_to_root(msg);
      }, [] { return true; });
    }
  } catch (const std::exception& e) {
    if (mpi.active() && mpi.size() > 1) {  // one rank's failure ends the job: the others would wait forever
      std::fprintf(stderr, "hhv: error on rank %d: %s\n", mpi.rank(), e.what());
      mpi.abort(dynamic_cast<const InputError*>(&e) ? kExitInput : kExitInternal);
    }
    throw;
  }
  out.computed = received;
  mpi.barrier();
  out.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!out.root) return out;

  // The table, in point order.
  PointTable t, tt;
  t.fingerprint = fp;
  t.columns.push_back("point");
  t.units.push_back("1");
  tt.columns.push_back("point");
  tt.units.push_back("1");
  for (std::size_t c = 0; c < width; ++c) {
    t.columns.push_back(columns[c]);
    t.units.push_back(units[c]);
  }
  for (const auto& c : tcols) {
    tt.columns.push_back(c);
    tt.units.push_back("s");
  }
  t.values.assign(t.columns.size(), {});
  tt.values.assign(tt.columns.size(), {});
  for (const auto& [i, r] : done) {
    t.values[0].push_back(static_cast<double>(i));
    tt.values[0].push_back(static_cast<double>(i));
    for (std::size_t c = 0; c < width; ++c) t.values[c + 1].push_back(r.row[c]);
    for (std::size_t c = 0; c < twidth; ++c) tt.values[c + 1].push_back(r.timing[c]);
  }
  HHV_ASSERT(t.rows() == total);

  // Best points: lowest objective among feasible points, and among those meeting the constraints.
  const std::size_t io = t.column("objective_L_per_100km"), imc = t.column("meets_constraints"),
                    ife = t.column("feasible"), ifu = t.column("fuel_g");
  auto best = [&](bool constrained) {
    std::size_t b = total;
    for (std::size_t i = 0; i < total; ++i) {
      if (t.values[ife][i] != 1.0 || (constrained && t.values[imc][i] != 1.0)) continue;
      if (b == total || t.values[io][i] < t.values[io][b]) b = i;
    }
    return b;
  };
  Summary& sm = out.summary;
  sm.add("study", study.name).add("points", static_cast<long long>(total));
  sm.add("points_resumed", static_cast<long long>(out.resumed)).add("points_computed", static_cast<long long>(out.computed));
  long long feasible = 0, meets = 0;
  for (std::size_t i = 0; i < total; ++i) {
    feasible += t.values[ife][i] == 1.0;
    meets += t.values[ife][i] == 1.0 && t.values[imc][i] == 1.0;
  }
  sm.add("points_feasible", feasible).add("points_meeting_constraints", meets);
  const auto keys = study.design_keys();
  for (bool constrained : {false, true}) {
    const std::size_t b = best(constrained);
    const std::string pre = constrained ? "best_constrained" : "best";
    if (b == total) continue;
    NamedValues x;
    for (std::size_t d = 0; d < keys.size(); ++d) x.emplace_back(keys[d], t.values[d + 1][b]);
    sm.add(pre + "_point", static_cast<long long>(b));
    sm.add(pre + "_design", x, "key units");
    sm.add(pre + "_objective_L_per_100km", t.values[io][b], "L/100km");
    sm.add(pre + "_fuel_g", t.values[ifu][b], "g");
  }
  sm.add("wall_seconds", out.wall_seconds, "s");
  for (const char* part : {"setup", "dp", "rule"}) {  // timing columns <case>.setup_s, .dp_s, .rule_s
    const std::string suffix = std::string(".") + part + "_s";
    double total = 0;
    for (std::size_t c = 1; c < tt.columns.size(); ++c)
      if (tt.columns[c].ends_with(suffix))
        for (double v : tt.values[c]) total += std::isfinite(v) ? v : 0.0;
    sm.add(std::string(part) + "_seconds_total", total, "s");
  }
  sm.add("ranks", mpi.size()).add("threads_outer", out.outer).add("threads_inner", out.inner);

  ResultFile f(output, command_line, to_toml(load_vehicle(study.vehicle, study.set, study.data_dir)));
  write_point_table(f, "/points", t);
  write_point_table(f, "/timing", tt);
  f.write_attribute("/study", "study_toml", study.text);
  f.write_attribute("/study", "fingerprint", fp);
  f.write_summary(sm);
  f.commit();
  cp->remove();
  return out;
}

}  // namespace hhv::design
