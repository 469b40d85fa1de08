#include "controllers/rule_based.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/units.hpp"

namespace hhv::ctl {

void RuleParameters::validate() const {
  const auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  HHV_THROW_UNLESS(in(pressure_reserve, 0.0, 1e9), "pressure_reserve = " + format_number(pressure_reserve / 1e6) +
                                                        " MPa must be >= 0");
  HHV_THROW_UNLESS(hpm_only_speed_max > 0.0, "hpm_only_speed_max = " +
                                                 format_number(units::mps_to_kmh(hpm_only_speed_max)) +
                                                 " km/h must be > 0");
  HHV_THROW_UNLESS(in(hpm_only_displacement_max, 0.0, 1.0) && hpm_only_displacement_max > 0.0,
                   "hpm_only_displacement_max = " + format_number(hpm_only_displacement_max) + " must be in (0, 1]");
  HHV_THROW_UNLESS(in(assist_margin, 0.0, 1e9),
                   "assist_margin = " + format_number(assist_margin / 1e6) + " MPa must be >= 0");
  HHV_THROW_UNLESS(in(engine_hold_s, 0.0, 1e6), "engine_hold_s = " + format_number(engine_hold_s) + " s must be >= 0");
  HHV_THROW_UNLESS(in(engine_load_min, 0.0, 1.0),
                   "engine_load_min = " + format_number(engine_load_min) + " must be in [0, 1]");
  HHV_THROW_UNLESS(std::isfinite(upshift_offset) && std::isfinite(downshift_offset),
                   "upshift_offset and downshift_offset must be finite");
  HHV_THROW_UNLESS(in(regen_share, 0.0, 1.0), "regen_share = " + format_number(regen_share) + " must be in [0, 1]");
}

BrakeAllocation toward_rear_lock(const BrakeAllocation& a, const RegenBrakingRule& rule, const BrakingGeometry& g,
                                 double share) {
  if (share <= 0.0 || a.total <= 0.0) return a;
  // bd's limit is at least the I/β share: both keep the rear force under the same lock line.
  const double bd = regen_force_limit(BrakingConstraint::kRearLock, rule, g, a.total);
  BrakeAllocation b = a;
  b.regen = a.regen + share * (bd - a.regen);
  b.rear_mech = (1.0 - share) * a.rear_mech;
  b.front = a.total - b.regen - b.rear_mech;
  return b;
}

RuleBasedStrategy::RuleBasedStrategy(ShiftSchedule schedule, RuleParameters parameters, RegenBrakingRule braking,
                                     std::string name)
    : schedule_(schedule.shifted(parameters.upshift_offset, parameters.downshift_offset)),
      parameters_(parameters),
      rule_(braking),
      name_(std::move(name)) {
  rule_.validate();
  parameters_.validate();
}

void RuleBasedStrategy::reset(const VehiclePlant& plant) {
  HHV_THROW_UNLESS(schedule_.gears() == plant.gears(), "shift schedule " + schedule_.name() + " has " +
                                                           std::to_string(schedule_.gears()) + " gears, the vehicle " +
                                                           std::to_string(plant.gears()));
  wheel_radius_ = plant.vehicle().vehicle.wheel_radius;
  beta_ = plant.braking().beta;
  gear_ = 1;
  forced_ = 0;
  hold_left_ = 0;
}

int RuleBasedStrategy::feasible_gear(const VehiclePlant& plant, const StepPhysics& d, double p, double x, int g) const {
  const int n = static_cast<int>(plant.gears());
  if (plant.operating_point(d, p, x, g).feasible) return g;
  for (int c = g - 1; c >= 1; --c)
    if (plant.operating_point(d, p, x, c).feasible) return c;
  for (int c = g + 1; c <= n; ++c)
    if (plant.operating_point(d, p, x, c).feasible) return c;
  return 0;
}

Control RuleBasedStrategy::decide(const VehiclePlant& plant, const StepPhysics& d, double p) {
  alloc_ = BrakeAllocation{};
  braking_ = false;
  forced_now_ = false;
  engine_needed_ = false;
  dt_ = d.dt;
  if (d.standstill) {
    pedal_ = 0.0;
    gear_ = schedule_.next_gear(gear_, 0.0, 0.0);
    return {0.0, gear_};
  }
  pedal_ = plant.pedal(d, gear_);
  int g = schedule_.next_gear(gear_, d.speed, pedal_);
  const std::size_t gi = static_cast<std::size_t>(g - 1);
  double x = 0.0;
  if (d.wheel_demand(gi, false, true) > 0.0 || d.wheel_demand(gi, true, true) > 0.0) {  // traction
    engine_needed_ = true;  // unless the HPM can drive alone
    if (plant.has_hydraulics() && d.hpm_can_engage) {
      const RuleParameters& q = parameters_;
      const double xmax = plant.max_motor_displacement(d, p, plant.pressure_min() + q.pressure_reserve);
      bool sat = true;
      // a hair above the demand so that the plant's "HPM covers it" test holds despite rounding
      const double want = d.wheel_demand(gi, false, true) * (1.0 + 1e-9) + 1e-6;
      const double xneed = plant.displacement_for_wheel_torque(d, p, want, &sat);
      const bool hpm_only = !sat && xneed > 0.0 && xneed <= xmax && xneed <= q.hpm_only_displacement_max &&
                            d.speed <= q.hpm_only_speed_max;
      const OperatingPoint o = hpm_only ? plant.operating_point(d, p, xneed, g) : OperatingPoint{};
      engine_needed_ = !(hpm_only && o.feasible && !o.engine_coupled);
      if (!engine_needed_ && hold_left_ > 0.0) {
        x = 0.0;  // held: the engine alone
      } else if (!engine_needed_) {
        x = xneed;
      } else {  // with the engine: the HPM's assist keeps the assist margin too
        const double xassist =
            q.assist_margin > 0.0
                ? plant.max_motor_displacement(d, p, plant.pressure_min() + q.pressure_reserve + q.assist_margin)
                : xmax;
        if (q.engine_load_min > 0.0) {  // the HPM tops the engine up from its minimum load
          const double engine_wheel = q.engine_load_min * d.engine_torque_max[gi] / d.wheel_to_engine_drive[gi];
          const double rest = d.wheel_demand(gi, true, true) - engine_wheel;
          x = rest > 0.0 ? std::clamp(plant.displacement_for_wheel_torque(d, p, rest), 0.0, xassist) : 0.0;
        } else {
          x = xassist;
        }
      }
    }
  } else {  // braking: engine declutched
    braking_ = true;
    const double fb = -d.wheel_demand(gi, false, true) / wheel_radius_;
    alloc_ = toward_rear_lock(allocate_braking(rule_, plant.braking(), fb), rule_, plant.braking(),
                              parameters_.regen_share);
    if (plant.has_hydraulics() && d.hpm_can_engage && alloc_.regen > 0.0) {
      const double want = -alloc_.regen * wheel_radius_ * (1.0 - 1e-9);
      const double xt = plant.displacement_for_wheel_torque(d, p, want);
      x = std::min(0.0, std::max(xt, plant.max_pump_displacement(d, p)));
      // At a small pump displacement the HPM can leak more than it pumps (volumetric losses): it
      // would brake while the HPA loses oil — below P_min when it is empty. The brakes take it.
      if (x < 0.0 && plant.pressure_after(d, p, x) < p) x = 0.0;
    }
  }
  int gf = feasible_gear(plant, d, p, x, g);
  if (gf == 0 && !braking_ && plant.has_hydraulics() && d.hpm_can_engage) {
    // beyond engine + HPM within the reserve: the least displacement that makes it feasible
    double lo = x, hi = plant.max_motor_displacement(d, p);
    if (hi > lo && feasible_gear(plant, d, p, hi, g) != 0) {
      for (int i = 0; i < 50; ++i) {
        const double m = 0.5 * (lo + hi);
        (feasible_gear(plant, d, p, m, g) != 0 ? hi : lo) = m;
      }
      x = hi;
      gf = feasible_gear(plant, d, p, x, g);
    }
  }
  if (gf == 0) return {x, g};  // nothing works: the simulator reports the step
  if (gf != g) {
    forced_now_ = true;
    ++forced_;
  }
  gear_ = gf;
  return {x, gf};
}

void RuleBasedStrategy::observe(const OperatingPoint& o) {
  if (!o.engine_coupled)
    hold_left_ = 0.0;  // stopped: nothing to hold
  else if (engine_needed_)
    hold_left_ = parameters_.engine_hold_s;
  else
    hold_left_ -= dt_;
  regen_actual_ = braking_ ? std::max(0.0, -o.hpm_wheel_torque / wheel_radius_) : 0.0;
  shortfall_ = braking_ ? std::max(0.0, alloc_.regen - regen_actual_) : 0.0;
}

std::vector<std::string> RuleBasedStrategy::signal_names() const {
  return {"pedal",
          "braking_intensity",
          "brake_force_demand_N",
          "brake_front_mech_N",
          "brake_rear_mech_N",
          "regen_force_demand_N",
          "regen_force_N",
          "brake_segment",
          "rear_lock_limited",
          "gear_forced"};
}

std::vector<std::string> RuleBasedStrategy::signal_units() const {
  return {"1", "1", "N", "N", "N", "N", "N", "1", "1", "1"};
}

void RuleBasedStrategy::signals(std::span<double> out) const {
  const double v[] = {pedal_,
                      alloc_.z,
                      alloc_.total,
                      alloc_.front + beta_ * shortfall_,
                      alloc_.rear_mech + (1.0 - beta_) * shortfall_,
                      alloc_.regen,
                      regen_actual_,
                      static_cast<double>(static_cast<int>(alloc_.segment)),
                      alloc_.rear_lock_limited ? 1.0 : 0.0,
                      forced_now_ ? 1.0 : 0.0};
  for (std::size_t i = 0; i < out.size() && i < std::size(v); ++i) out[i] = v[i];
}

}  // namespace hhv::ctl
