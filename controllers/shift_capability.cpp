#include "controllers/shift_capability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/units.hpp"

namespace hhv::ctl {
namespace {

std::vector<double> available_forces(const VehiclePlant& plant, std::span<const double> pressures, double v) {
  std::vector<double> f;
  for (double p : pressures) f.push_back(hpm_available_force(plant, p, v));
  return f;
}

// Share of the events (those with power_on() when `power_on_only`) that `ok` accepts; NaN if none.
template <class Ok>
double share_of(const std::vector<ShiftEventCapability>& events, bool power_on_only, Ok ok) {
  std::size_t n = 0, yes = 0;
  for (const ShiftEventCapability& e : events) {
    if (power_on_only && !e.power_on()) continue;
    ++n;
    yes += ok(e) ? 1 : 0;
  }
  return n ? static_cast<double>(yes) / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void check_pressures(std::span<const double> pressures) {
  for (double p : pressures)
    HHV_THROW_UNLESS(std::isfinite(p) && p > 0.0,
                     "pressures = " + format_number(units::Pa_to_MPa(p)) + " MPa must be > 0");
}

double hpm_available_force(const VehiclePlant& plant, double pressure, double v) {
  return std::max(0.0, plant.hpm_full_wheel_torque(pressure, v)) / plant.vehicle().vehicle.wheel_radius;
}

std::vector<ShiftPointCapability> schedule_capability(const VehiclePlant& plant, const ShiftSchedule& schedule,
                                                      std::span<const double> pressures) {
  check_pressures(pressures);
  HHV_THROW_UNLESS(schedule.gears() == plant.gears(), "shift schedule " + schedule.name() + " has " +
                                                          std::to_string(schedule.gears()) + " gears, the vehicle " +
                                                          std::to_string(plant.gears()));
  std::vector<ShiftPointCapability> points;
  for (std::size_t i = 0; i + 1 < schedule.gears(); ++i) {
    const int low = static_cast<int>(i) + 1;
    for (const bool up : {true, false}) {
      for (std::size_t j = 0; j < schedule.pedal().size(); ++j) {
        ShiftPointCapability s;
        s.from_gear = up ? low : low + 1;
        s.to_gear = up ? low + 1 : low;
        s.pedal = schedule.pedal()[j];
        s.speed = up ? schedule.up()[i][j] : schedule.down()[i][j];
        s.required_force =
            std::min(s.pedal * plant.envelope_force(s.speed), plant.gear_force_max(s.from_gear, s.speed));
        s.available_force = available_forces(plant, pressures, s.speed);
        points.push_back(std::move(s));
      }
    }
  }
  return points;
}

RunShiftCapability run_capability(const VehiclePlant& plant, const Run& run, std::span<const double> pressures) {
  check_pressures(pressures);
  RunShiftCapability r;
  const double wheel_radius = plant.vehicle().vehicle.wheel_radius;
  int last_moving_gear = 0;  // as RunMetrics::shift_count: standstill keeps the gear
  for (std::size_t k = 0; k < run.points.size(); ++k) {
    const OperatingPoint& o = run.points[k];
    if (o.mode == DriveMode::Standstill) continue;
    if (last_moving_gear != 0 && o.gear != last_moving_gear) {
      const OperatingPoint& before = run.points[k - 1];
      ShiftEventCapability e;
      e.step = k;
      e.time = plant.steps()[k].t_s;
      e.from_gear = last_moving_gear;
      e.to_gear = o.gear;
      e.speed = before.speed + 0.5 * before.accel * plant.steps()[k - 1].dt_s;
      e.pressure = run.pressure[k];
      e.required_force = before.engine_coupled ? std::max(0.0, before.engine_wheel_torque) / wheel_radius : 0.0;
      e.available_force = available_forces(plant, pressures, e.speed);
      e.available_force_actual = hpm_available_force(plant, e.pressure, e.speed);
      r.power_on_events += e.power_on() ? 1 : 0;
      r.events.push_back(std::move(e));
    }
    last_moving_gear = o.gear;
  }
  for (std::size_t i = 0; i < pressures.size(); ++i) {
    const auto at = [i](const ShiftEventCapability& e) { return e.compensable(i); };
    r.share.push_back(share_of(r.events, false, at));
    r.power_on_share.push_back(share_of(r.events, true, at));
  }
  const auto actual = [](const ShiftEventCapability& e) { return e.compensable_actual(); };
  r.share_actual = share_of(r.events, false, actual);
  r.power_on_share_actual = share_of(r.events, true, actual);
  return r;
}

CycleShiftCapability cycle_shift_capability(const VehicleConfig& vehicle, const DriveCycle& cycle,
                                            const EmsOptions& options, std::span<const double> pressures) {
  check_pressures(pressures);
  CycleShiftCapability c;
  c.cycle = cycle.name();
  EmsCase ems(vehicle, cycle, options);
  std::optional<EvaluatedRun> dp_run;
  if (schedule_needs_dp(options)) {
    dp_run = solve_dp(ems, options);
    if (!dp_run->ok()) {
      c.run = std::move(*dp_run);
      return c;
    }
  }
  c.schedule = make_schedule(ems, options, dp_run ? &*dp_run : nullptr);
  c.schedule_points = schedule_capability(ems.plant, c.schedule, pressures);
  c.run = simulate_rule(ems, options, c.schedule);
  if (c.run.ok()) c.shifts = run_capability(ems.plant, c.run.run, pressures);
  return c;
}

}  // namespace hhv::ctl
