// The IHV DP of thesis ch. 7 (dp/problems/ev_problem.hpp) at the size issue 17 asks for: WLTC class 3b
// (1800 steps), 101 SoC × 101 HPA pressure nodes, the reduced control set (CHM off + 41 oil-volume
// levels), 1 and 2 threads, median of 3. Counters: setup_s (the per-step tables), solve_s
// (backward + forward), energy_kWh, evals_per_s. Also the CEV's 1-D DP for scale.
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include "core/drive_cycle.hpp"
#include "core/ev_config.hpp"
#include "core/plant/ev_plant.hpp"
#include "dp/problems/ev_problem.hpp"
#include "dp/solver.hpp"

namespace {

using namespace hhv;
using namespace hhv::dp;

void BM_IhvWltc(benchmark::State& st) {
  static const DriveCycle cycle = load_drive_cycle("wltc_class3b");
  static const EvConfig cfg = load_ev_config("suv_ihv");
  static const plant::EvPlant plant(cfg, cycle);
  const int threads = static_cast<int>(st.range(0));
  const std::size_t n = static_cast<std::size_t>(st.range(1));
  double setup = 0, solve = 0, energy = 0, evals = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    const IhvProblem problem(plant, {.soc_points = n, .pressure_points = n, .oil_volume_points = 41, .threads = threads});
    setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    DpOptions o;
    o.threads = threads;
    const double p0 = cfg.hpa.pressure_initial;
    const double spacing = (cfg.hpa.pressure_max - cfg.hpa.pressure_min) / static_cast<double>(n - 1);
    o.final_state.window_lo = {cfg.battery.soc_min, p0 - std::max(0.2e6, 1.01 * spacing)};
    o.final_state.window_hi = {cfg.battery.soc_max, p0 + std::max(0.2e6, 1.01 * spacing)};
    DpSolver<IhvProblem> s(problem, o);
    const DpResult& r = s.solve(std::vector<double>{cfg.battery.soc_initial, p0});
    if (!r.ok()) st.SkipWithError(r.message.c_str());
    solve = r.backward_seconds + r.forward_seconds;
    energy = r.cost / 3.6e6;
    evals = static_cast<double>(r.evaluations);
  }
  st.counters["setup_s"] = setup;
  st.counters["solve_s"] = solve;
  st.counters["energy_kWh"] = energy;
  st.counters["evals_per_s"] = evals / solve;
}
// threads × nodes per axis
BENCHMARK(BM_IhvWltc)
    ->Args({1, 101})
    ->Args({2, 101})
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_CevWltc(benchmark::State& st) {
  static const DriveCycle cycle = load_drive_cycle("wltc_class3b");
  static const plant::EvPlant plant(load_ev_config("suv_cev"), cycle);
  for (auto _ : st) {
    const EvProblem problem(plant, {.soc_points = 101});
    DpSolver<EvProblem> s(problem, DpOptions{});
    const DpResult& r = s.solve(std::vector<double>{plant.battery().params().soc_initial});
    if (!r.ok()) st.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.cost);
  }
}
BENCHMARK(BM_CevWltc)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
