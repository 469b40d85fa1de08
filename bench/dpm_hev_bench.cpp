// DPM's standard HEV example (dp/problems/dpm_hev.hpp) on the DP engine: one whole solve (engine
// setup, backward pass with the boundary line, forward pass) at DPM's grid 61 × 21 and at 961 × 321,
// with 1 and 2 threads. DPM itself takes 25.2 s and 105 s in GNU Octave (PROBLEM.md); the targets
// here are ≤ 0.25 s and ≤ 1 s. Each case reports the mean, median and spread of 5 repetitions.
// The data are read from ../shared/data/dpm_hev_example (or $HHV_DATA_PATH); absent → skipped.
#include <benchmark/benchmark.h>

#include <memory>
#include <optional>

#include "dp/problems/dpm_hev.hpp"

namespace {

using namespace hhv::dp;

const DpmHevData* data() {
  static std::optional<DpmHevData> d = []() -> std::optional<DpmHevData> {
    try {
      return load_dpm_hev_data(find_dpm_hev_folder());
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }();
  return d ? &*d : nullptr;
}

void BM_DpmHev(benchmark::State& state, DpmHevFinalState mode) {
  const DpmHevData* d = data();
  if (d == nullptr) {
    state.SkipWithError("dpm_hev_example data not found (../shared/data or HHV_DATA_PATH)");
    return;
  }
  DpmHevSetup setup;
  setup.soc_points = static_cast<std::size_t>(state.range(0));
  setup.u_points = static_cast<std::size_t>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const DpmHevProblem problem(*d, setup);
  double soc = 0;
  for (auto _ : state) {
    const DpmHevRun run = solve_dpm_hev(problem, mode, threads);
    // The const overload: the non-const DoNotOptimize of Debian's Google Benchmark 1.7 ("+m,r")
    // corrupts a double under GCC (google/benchmark#903).
    benchmark::DoNotOptimize(run.soc_final);
    soc = run.soc_final;
  }
  state.counters["soc_final"] = soc;
}

void grids(benchmark::internal::Benchmark* b) {
  b->ArgNames({"soc", "u", "threads"});
  for (int t : {1, 2}) {
    b->Args({61, 21, t});
    b->Args({961, 321, t});
  }
  b->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->Repetitions(5)->ReportAggregatesOnly(true);
}

BENCHMARK_CAPTURE(BM_DpmHev, line, DpmHevFinalState::kLine)->Apply(grids);
BENCHMARK_CAPTURE(BM_DpmHev, myinf, DpmHevFinalState::kMyInf)->Apply(grids);

}  // namespace

BENCHMARK_MAIN();
