// DP engine benchmarks: synthetic problems of the reference sizes, which time the engine apart from
// any plant model (bench/phhv_bench.cpp times the real PHHV problem). Thesis §3.2, eq (3.1)–(3.5).
//  - Phhv1D: state HPA pressure 231 points on [17, 40] MPa, controls HPM displacement fraction
//    101 points on [-1, 1] × gear 1–6, 1370 steps (UDDS length): 1.9e8 evaluations per solve. The
//    model is cheap and analytic but shaped like the real one: the hydraulic side (HPM torque,
//    flow, next pressure) depends on (pressure, displacement) only and is computed once per slab
//    into scratch, then reused for the 6 gears (next_state_controls() of dp/problem.hpp).
//  - Ihv2D: states SoC × pressure 101 × 101, 41 controls, 1800 steps: 7.4e8 evaluations. The
//    control is the battery power; the HPM takes half of the rest within ±20 kW, fading towards
//    the pressure bound it drives to; the engine the remainder, mechanical brakes any negative
//    remainder. Infeasible: the SoC leaving [0.3, 0.8].
// Counters: evals_per_s (per wall second of the solve), solve_s, memory_MB (solver buffers),
// peak_RSS_MB (process peak so far). Run with --benchmark_filter to isolate memory figures.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dp/solver.hpp"

namespace {

using hhv::Axis;
using namespace hhv::dp;

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// Synthetic driving cycle: wheel speed (rad/s) and wheel torque (N·m) per 1 s step.
void synthetic_cycle(std::size_t n, std::vector<double>& w, std::vector<double>& T) {
  w.resize(n);
  T.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k);
    const double v = std::max(0.0, 8.0 * std::sin(t / 40.0) + 4.0 * std::sin(t / 7.0 + 1.0));  // m/s
    const double a = 8.0 / 40.0 * std::cos(t / 40.0) + 4.0 / 7.0 * std::cos(t / 7.0 + 1.0);
    w[k] = v / 0.5;
    T[k] = v > 0 ? 0.5 * (7000.0 * a + 700.0 + 2.0 * v * v) : 0.0;
  }
}

struct Phhv1D {
  struct StepCache {
    double w = 0, T = 0;
    double we[6] = {}, inv_r[6] = {}, tmax[6] = {};
    bool ok[6] = {};
  };
  std::vector<double> w, T;
  StateGrid grid;
  ControlGrid controls;
  static constexpr double kRatio[6] = {28.0, 17.0, 11.0, 7.2, 5.1, 4.1};
  static constexpr double kRh = 3.0;                  // HPM to wheel ratio
  static constexpr double kDm = 250e-6 / (2 * M_PI);  // m³/rad at full displacement
  static constexpr double kDt = 1.0;
  Phhv1D(std::size_t steps, std::size_t np, std::size_t nd) {
    synthetic_cycle(steps, w, T);
    grid = StateGrid({Axis::uniform(17e6, 40e6, np)});
    std::vector<double> disp = Axis::uniform(-1.0, 1.0, nd).points();
    controls = ControlGrid({disp, {1, 2, 3, 4, 5, 6}}, {"displacement", "gear"});
  }
  std::size_t num_steps() const { return w.size(); }
  const StateGrid& state_grid() const { return grid; }
  const ControlGrid& control_grid() const { return controls; }
  std::size_t scratch_size(std::size_t S) const { return 2 * controls.count(0) * S; }
  bool share_next = true;
  // The next pressure does not depend on the gear: rows of gear 1 carry it for all gears.
  std::size_t next_state_controls() const { return share_next ? 1 : 2; }
  void prepare_step(std::size_t k, StepCache& c) const {
    c.w = w[k];
    c.T = T[k];
    for (int g = 0; g < 6; ++g) {
      // below idle the clutch slips: the engine runs at idle speed
      c.we[g] = std::max(w[k] * kRatio[g], 600.0 * M_PI / 30.0);
      c.inv_r[g] = 1.0 / kRatio[g];
      c.ok[g] = w[k] * kRatio[g] <= 2500.0 * M_PI / 30.0;
      const double x = c.we[g] / 200.0;
      c.tmax[g] = 900.0 * (1.0 - 0.3 * (x - 1.0) * (x - 1.0));
    }
  }
  void evaluate(std::size_t, const StepCache& c, const SlabView& v) const {
    const std::size_t S = v.num_states, nd = controls.count(0);
    const double* disp = controls.values(0).data();
    double* th = v.scratch.data();  // HPM torque at the wheel, nd × S
    double* pn = th + nd * S;       // next pressure, nd × S
    const double* p = v.x[0];
    const double wh = c.w * kRh;
    // Hydraulic side: independent of the gear.
    for (std::size_t i = 0; i < nd; ++i) {
      const double d = disp[i];
      const double ad = std::abs(d);
      for (std::size_t s = 0; s < S; ++s) {
        const double eta = 0.92 - 0.08 * (1.0 - ad) - 2e-9 * (p[s] - 17e6) * 0.1;
        const double torque = d * kDm * p[s];
        th[i * S + s] = (d >= 0 ? torque * eta : torque / eta) * kRh;  // motoring: d > 0
        const double q = d * kDm * wh * (d >= 0 ? 1.0 / 0.95 : 0.95);  // m³/s out of the HPA
        const double V = 0.1 * 17e6 / p[s];                            // gas volume (isothermal)
        pn[i * S + s] = p[s] * V / (V + q * kDt);
      }
    }
    // Engine side, per gear.
    for (std::size_t g = 0; g < 6; ++g) {
      for (std::size_t i = 0; i < nd; ++i) {
        const std::size_t row = (i + nd * g) * v.stride;
        double* cost = v.cost + row;
        double* next = v.next[0] + row;
        const double* thi = th + i * S;
        const double* pni = pn + i * S;
        for (std::size_t s = 0; s < S; ++s) {
          const double te = (c.T - thi[s]) * c.inv_r[g];
          const double pe = te * c.we[g];
          const double fuel = te > 0 ? (2e-4 + pe * 6.5e-8 + te * te * 1e-10) * kDt : 0.0;
          const bool feas = c.ok[g] && te <= c.tmax[g] && pni[s] >= 17e6 && pni[s] <= 40e6;
          cost[s] = feas ? fuel : kInf;
          if (g == 0 || !share_next) next[s] = pni[s];
        }
      }
    }
  }
};

struct Ihv2D {
  struct StepCache {
    double P = 0;
  };
  std::vector<double> P;  // demanded power per step, kW
  StateGrid grid;
  ControlGrid controls;
  explicit Ihv2D(std::size_t steps) {
    std::vector<double> w, T;
    synthetic_cycle(steps, w, T);
    for (std::size_t k = 0; k < steps; ++k) P.push_back(w[k] * T[k] / 1e3 / 10.0);
    grid = StateGrid({Axis::uniform(0.3, 0.8, 101), Axis::uniform(17.0, 40.0, 101)});
    controls = ControlGrid({Axis::uniform(-1.0, 1.0, 41).points()});
  }
  std::size_t num_steps() const { return P.size(); }
  const StateGrid& state_grid() const { return grid; }
  const ControlGrid& control_grid() const { return controls; }
  void prepare_step(std::size_t k, StepCache& c) const { c.P = P[k]; }
  void evaluate(std::size_t, const StepCache& c, const SlabView& v) const {
    const double* u = controls.combo_values(0);
    for (std::size_t j = 0; j < v.num_controls; ++j) {
      const std::size_t row = j * v.stride;
      const double pb = 8.0 * u[j];                                  // battery share, kW
      const double ph0 = std::clamp(0.5 * (c.P - pb), -20.0, 20.0);  // hydraulic share, its limits
      for (std::size_t s = 0; s < v.num_states; ++s) {
        const double soc = v.x[0][s], p = v.x[1][s];
        // the HPM's share fades towards the pressure bound it drives to: the HPA never leaves [17, 40]
        const double ph = ph0 * (ph0 > 0 ? (p - 17.0) / 23.0 : (40.0 - p) / 23.0);
        const double pe = c.P - pb - ph;  // engine; below 0 the mechanical brakes take it
        const double eff = 0.9 + 0.05 * (soc - 0.55);
        v.next[0][row + s] = soc - pb * (pb > 0 ? 1.0 / eff : eff) * 2e-4;
        v.next[1][row + s] = p - ph * 0.004 * (p / 30.0);
        v.cost[row + s] = pe > 0 ? 0.05 + pe * 0.07 + pe * pe * 1e-4 : 0.0;
      }
    }
  }
};

void report(benchmark::State& st, const DpResult& r, double solve_s) {
  st.counters["evals_per_s"] = static_cast<double>(r.evaluations) / solve_s;
  st.counters["evals"] = static_cast<double>(r.evaluations);
  st.counters["solve_s"] = solve_s;
  st.counters["memory_MB"] = static_cast<double>(r.memory_bytes) / 1e6;
  st.counters["peak_RSS_MB"] = peak_rss_mb();
  st.counters["threads"] = r.threads;
}

void BM_Phhv1D(benchmark::State& st) {
  const std::size_t np = static_cast<std::size_t>(st.range(1));
  Phhv1D p(1370, np, 101);
  p.share_next = st.range(3) != 0;
  DpOptions opt;
  opt.threads = static_cast<int>(st.range(0));
  opt.final_state.window_lo = {29.8e6};
  opt.final_state.window_hi = {30.2e6};
  opt.boundary = st.range(2) ? BoundaryMethod::kLine : BoundaryMethod::kNone;
  DpSolver<Phhv1D> s(p, opt);
  const std::vector<double> x0{30e6};
  double solve_s = 0;
  for (auto _ : st) {
    const DpResult& r = s.solve(x0);
    solve_s = r.backward_seconds + r.forward_seconds;
    if (!r.ok()) st.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.cost);
  }
  report(st, s.result(), solve_s);
}
// threads × pressure points × boundary line × next state shared across gears
BENCHMARK(BM_Phhv1D)
    ->ArgsProduct({{1, 2}, {231}, {0, 1}, {1}})
    ->Args({1, 231, 0, 0})
    ->Args({1, 116, 0, 1})
    ->Args({1, 462, 0, 1})
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Ihv2D(benchmark::State& st) {
  const Ihv2D p(1800);
  DpOptions opt;
  opt.threads = static_cast<int>(st.range(0));
  opt.storage = st.range(1) ? CostToGoStorage::kFloat : CostToGoStorage::kDouble;
  DpSolver<Ihv2D> s(p, opt);
  const std::vector<double> x0{0.55, 30.0};
  double solve_s = 0;
  for (auto _ : st) {
    const DpResult& r = s.solve(x0);
    solve_s = r.backward_seconds + r.forward_seconds;
    if (!r.ok()) st.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.cost);
  }
  report(st, s.result(), solve_s);
}
// threads × float storage
BENCHMARK(BM_Ihv2D)
    ->ArgsProduct({{1, 2}, {1}})
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
