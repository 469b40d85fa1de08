// The PHHV DP problem (dp/problems/vehicle_problem.hpp) at the reference size of the DP engine: UDDS
// (../shared/data/drive_cycles/udds.csv) at 7000 kg, 231 pressure points (0.1 MPa), 101
// displacement points, 6 gears, boundary-line final window [30, 30.2] MPa; 1 and 2 threads,
// median of 5. Also two smaller pressure grids for the linearity in states, and the original
// vehicle. Counters: evals_per_s, solve_s (backward + forward), fuel_g, memory_MB.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "core/drive_cycle.hpp"
#include "core/error.hpp"
#include "core/vehicle_config.hpp"
#include "dp/problems/vehicle_problem.hpp"
#include "dp/solver.hpp"

namespace {

using namespace hhv;
using namespace hhv::dp;

DriveCycle udds() {
  try {
    return load_drive_cycle("udds");  // along the data path (core/data_path.hpp)
  } catch (const InputError&) {
    return nedc_cycle();  // fallback so the benchmark still runs without the shared data
  }
}

void BM_PhhvUdds(benchmark::State& st) {
  static const DriveCycle cycle = udds();
  const VehicleConfig v = load_vehicle("phhv", {"vehicle.mass_kg=7000"});
  plant::PlantOptions plant_options;
  plant_options.cap_demand = true;  // UDDS asks more than this 7 t truck's engine gives at a few steps
  const plant::VehiclePlant plant(v, cycle, plant_options);
  VehicleProblemOptions po;
  po.pressure_points = static_cast<std::size_t>(st.range(1));
  po.displacement_points = 101;
  const VehicleProblem p(plant, po);
  DpOptions opt;
  opt.threads = static_cast<int>(st.range(0));
  opt.boundary = BoundaryMethod::kLine;
  opt.final_state.window_lo = {30e6};
  opt.final_state.window_hi = {30.2e6};
  DpSolver<VehicleProblem> s(p, opt);
  const std::vector<double> x0{30e6};
  double solve_s = 0, fuel = 0;
  for (auto _ : st) {
    const DpResult& r = s.solve(x0);
    solve_s = r.backward_seconds + r.forward_seconds;
    if (!r.ok()) st.SkipWithError(r.message.c_str());
    fuel = 0;
    for (double g : r.trajectory.stage_cost) fuel += g;
    benchmark::DoNotOptimize(r.cost);
  }
  const DpResult& r = s.result();
  st.counters["evals_per_s"] = static_cast<double>(r.evaluations) / solve_s;
  st.counters["evals"] = static_cast<double>(r.evaluations);
  st.counters["solve_s"] = solve_s;
  st.counters["backward_s"] = r.backward_seconds;
  st.counters["fuel_g"] = fuel * 1e3;
  st.counters["memory_MB"] = static_cast<double>(r.memory_bytes) / 1e6;
  st.counters["threads"] = r.threads;
}
// threads × pressure points
BENCHMARK(BM_PhhvUdds)
    ->ArgsProduct({{1, 2}, {231}})
    ->Args({1, 116})
    ->Args({1, 462})
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_OriginalUdds(benchmark::State& st) {
  static const DriveCycle cycle = udds();
  const VehicleConfig v = load_vehicle("original", {"vehicle.mass_kg=7000"});
  plant::PlantOptions plant_options;
  plant_options.cap_demand = true;
  const plant::VehiclePlant plant(v, cycle, plant_options);
  const VehicleProblem p(plant);
  DpSolver<VehicleProblem> s(p, DpOptions{});
  const std::vector<double> x0{0.0};
  for (auto _ : st) benchmark::DoNotOptimize(s.solve(x0).cost);
  st.counters["solve_s"] = s.result().backward_seconds + s.result().forward_seconds;
}
BENCHMARK(BM_OriginalUdds)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
BENCHMARK_MAIN();
