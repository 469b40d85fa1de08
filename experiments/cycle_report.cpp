#include "experiments/cycle_report.hpp"

#include "core/units.hpp"

namespace hhv::experiments {

Summary cycle_summary(const DriveCycle& cycle) {
  const CycleStats s = cycle.statistics();
  Summary summary("cycle " + cycle.name());
  summary.add("name", cycle.name())
      .add("duration_s", s.duration_s, "s")
      .add("distance_km", s.distance_m / 1000.0, "km")
      .add("max_speed_kmh", units::mps_to_kmh(s.max_speed_mps), "km/h")
      .add("mean_speed_kmh", units::mps_to_kmh(s.mean_speed_mps), "km/h")
      .add("mean_moving_speed_kmh", units::mps_to_kmh(s.mean_moving_speed_mps), "km/h")
      .add("idle_share", s.idle_share, "1")
      .add("stops", s.stops)
      .add("max_accel_mps2", s.max_accel_mps2, "m/s^2")
      .add("max_decel_mps2", s.max_decel_mps2, "m/s^2")
      .add("samples", static_cast<long long>(s.samples));
  return summary;
}

}  // namespace hhv::experiments
