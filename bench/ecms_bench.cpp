// The ECMS and A-ECMS (controllers/ecms.hpp) in the forward simulator: UDDS at 7000 kg with demand
// capping, one run per iteration; the counter us_per_step is the time per step of the whole
// simulation (strategy and plant), the figure issue 14 asks to be <= 20 us; the rule-based EMS
// (economic schedule) for scale.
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
  double seconds = 0;
  for (auto _ : st) {
    const EvaluatedRun r = simulate_strategy(c, o, name, &schedule);
    if (!r.ok()) st.SkipWithError(r.run.message.c_str());
    seconds = r.solve_seconds;
    benchmark::DoNotOptimize(r.metrics.fuel);
  }
  st.counters["us_per_step"] = 1e6 * seconds / static_cast<double>(c.plant.num_steps());
}
BENCHMARK_CAPTURE(BM_Strategy, ecms, std::string("ecms"))->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Strategy, rule, std::string("rule"))->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Strategy, aecms, std::string("aecms"))->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
