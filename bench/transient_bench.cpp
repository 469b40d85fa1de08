// The default mode-switch scenario (controllers/transient/mode_switch.hpp, 12 s simulated) and the
// PHHV's 3→4 upshift (gear_shift.hpp, 5.26 s), with 1 kHz dense output, on one thread. The real-time
// factor is the simulated time / the reported time.
#include <benchmark/benchmark.h>

#include "controllers/transient/gear_shift.hpp"
#include "controllers/transient/mode_switch.hpp"
#include "core/vehicle_config.hpp"

namespace {

// The integrator's work per run (the last iteration's), beside the times.
void report(benchmark::State& state, const hhv::transient::IntegratorStats& s) {
  state.counters["cvode_steps"] = static_cast<double>(s.steps);
  state.counters["rhs"] = static_cast<double>(s.rhs_evaluations);
  state.counters["jac"] = static_cast<double>(s.jacobian_evaluations);
  state.counters["jac_rhs"] = static_cast<double>(s.jacobian_rhs_evaluations);
  state.counters["newton"] = static_cast<double>(s.nonlinear_iterations);
  state.counters["roots"] = static_cast<double>(s.root_evaluations);
  state.counters["restarts"] = static_cast<double>(s.restarts);
  state.counters["events"] = static_cast<double>(s.events);
}

void BM_ModeSwitchDefaultScenario(benchmark::State& state) {
  const hhv::VehicleConfig vehicle = hhv::load_vehicle("phhv");
  const hhv::transient::ModeSwitchOptions options;
  hhv::transient::IntegratorStats stats;
  for (auto _ : state) {
    const auto run = hhv::transient::simulate_mode_switch(vehicle, options);
    stats = run.trajectory.stats;
    benchmark::DoNotOptimize(run.metrics.clutch_work);
  }
  state.counters["simulated_s"] = options.end_time;
  report(state, stats);
}
BENCHMARK(BM_ModeSwitchDefaultScenario)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The PHHV's 3→4 upshift; argument 1: the engagement's LQR fed by the EKF (1 kHz samples, each an
// event), 0: by the true state.
void BM_GearShiftUpshift3To4(benchmark::State& state) {
  const hhv::VehicleConfig vehicle = hhv::load_vehicle("phhv");
  hhv::transient::GearShiftOptions options;
  options.estimated_feedback = state.range(0) != 0;
  double simulated = 0.0;
  hhv::transient::IntegratorStats stats;
  for (auto _ : state) {
    const auto run = hhv::transient::simulate_gear_shift(vehicle, options);
    simulated = run.trajectory.end_time;
    stats = run.trajectory.stats;
    benchmark::DoNotOptimize(run.metrics.accel_drop);
  }
  state.counters["simulated_s"] = simulated;
  report(state, stats);
}
BENCHMARK(BM_GearShiftUpshift3To4)->ArgName("ekf")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
