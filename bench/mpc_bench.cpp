// The receding-horizon DP (controllers/mpc.hpp) in the forward simulator: UDDS (1369 steps of 1 s)
// at 7000 kg with demand capping, one thread, one whole run per iteration, at a preview of 10, 20
// (the default, the figure: faster than real time on one core) and 40 s. Counters:
// ms_per_step the mean wall time of a step (its sub-DP, the plant), step_ms_max the slowest step,
// real_time_factor the cycle's 1369 s over the run's wall time.
#include <benchmark/benchmark.h>

#include "controllers/ems_case.hpp"
#include "core/drive_cycle.hpp"
#include "core/vehicle_config.hpp"

namespace {

using namespace hhv;
using namespace hhv::ctl;

void BM_Mpc(benchmark::State& st) {
  static const DriveCycle cycle = load_drive_cycle("udds");
  const VehicleConfig v = load_vehicle("phhv", {"vehicle.mass_kg=7000"});
  EmsOptions o;
  o.plant.cap_demand = true;
  o.threads = 1;
  o.mpc.horizon_s = static_cast<double>(st.range(0));
  EmsCase c(v, cycle, o);
  double seconds = 0, worst = 0;
  for (auto _ : st) {
    const EvaluatedRun r = simulate_strategy(c, o, "mpc", nullptr);
    if (!r.ok()) st.SkipWithError(r.run.message.c_str());
    seconds = r.solve_seconds;
    worst = r.step_seconds_max;
    benchmark::DoNotOptimize(r.metrics.fuel);
  }
  st.counters["ms_per_step"] = 1e3 * seconds / static_cast<double>(c.plant.num_steps());
  st.counters["step_ms_max"] = 1e3 * worst;
  st.counters["real_time_factor"] = cycle.statistics().duration_s / seconds;
}
BENCHMARK(BM_Mpc)->ArgName("horizon_s")->Arg(10)->Arg(20)->Arg(40)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
