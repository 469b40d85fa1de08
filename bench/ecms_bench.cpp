// The ECMS and A-ECMS (controllers/ecms.hpp) in the forward simulator: UDDS at 7000 kg with demand
// capping, one run per iteration; the counter cpu_per_step is the CPU time per step of the whole
// simulation (strategy, plant and the run's evaluation), the figure issue 14 asks to be <= 20 us;
// the rule-based EMS (economic schedule) for scale.
#include <benchmark/benchmark.h>

#include "controllers/ems_case.hpp"
#include "core/drive_cycle.hpp"
#include "core/vehicle_config.hpp"

namespace {

using namespace hhv;
using namespace hhv::ctl;

void BM_Strategy(benchmark::State& st, const std::string& name) {
  static const DriveCycle cycle = load_drive_cycle("udds");
  const VehicleConfig v = load_vehicle("phhv", {"vehicle.mass_kg=7000"});
  EmsOptions o;
  o.plant.cap_demand = true;
  o.rule.schedule = "economic";  // the rule's schedule without a DP run
  EmsCase c(v, cycle, o);
  const ShiftSchedule schedule = make_schedule(c, o, nullptr);
  for (auto _ : st) {
    const EvaluatedRun r = simulate_strategy(c, o, name, &schedule);
    if (!r.ok()) st.SkipWithError(r.run.message.c_str());
    benchmark::DoNotOptimize(r.metrics.fuel);
  }
  // CPU time per step (a rate of the benchmark's CPU time, inverted): on a shared machine the
  // wall time measures the other jobs as well
  st.counters["cpu_per_step"] = benchmark::Counter(static_cast<double>(c.plant.num_steps()),
                                                  benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_Strategy, ecms, std::string("ecms"))->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Strategy, rule, std::string("rule"))->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Strategy, aecms, std::string("aecms"))->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
