// ECMS and A-ECMS (controllers/ecms.hpp).
#include "controllers/ecms.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/units.hpp"

namespace hhv::ctl {
namespace {
constexpr double kReferenceHpmEfficiency = 0.85;  // η_ref of s0 (see the header)
constexpr std::size_t kGridDisplacements = 21;
}  // namespace

void EcmsOptions::validate() const {
  HHV_THROW_UNLESS(equivalence_factor >= 0.0 && std::isfinite(equivalence_factor),
                   "equivalence_factor = " + format_number(equivalence_factor / units::kGramPerKWhToKgPerJ) +
                       " g/kWh must be >= 0");
  HHV_THROW_UNLESS(adaptation_gain >= 0.0 && std::isfinite(adaptation_gain),
                   "adaptation_gain = " + format_number(adaptation_gain) + " must be >= 0");
  HHV_THROW_UNLESS(regen_efficiency >= 0.0 && regen_efficiency <= 1.0,
                   "regen_efficiency = " + format_number(regen_efficiency) + " must be in [0, 1]");
  HHV_THROW_UNLESS(target_pressure >= 0.0 && std::isfinite(target_pressure),
                   "target_pressure = " + format_number(units::Pa_to_MPa(target_pressure)) + " MPa must be >= 0");
  HHV_THROW_UNLESS(target_energy_share >= 0.0 && target_energy_share <= 1.0,
                   "target_energy_share = " + format_number(target_energy_share) + " must be in [0, 1]");
  HHV_THROW_UNLESS(shift_penalty >= 0.0 && std::isfinite(shift_penalty),
                   "shift_penalty = " + format_number(shift_penalty) + " must be >= 0");
}

double reference_equivalence_factor(const VehiclePlant& plant) {
  return kReferenceHpmEfficiency * plant.sync_fuel_per_joule();
}

EcmsStrategy::EcmsStrategy(const EcmsOptions& options) : opt_(options) { opt_.validate(); }

void EcmsStrategy::reset(const VehiclePlant& plant) {
  s0_ = opt_.equivalence_factor > 0.0 ? opt_.equivalence_factor : reference_equivalence_factor(plant);
  s_ = s0_;
  mode_ = Mode{};
  gear_ = 1;
  mass_ = plant.vehicle().vehicle.mass;
  if (plant.has_hydraulics()) {
    e_min_ = plant.hpa().energy(plant.pressure_min());
    e_max_ = plant.hpa().energy(plant.pressure_max());
    e_ref_ = opt_.target_pressure > 0.0
                 ? plant.hpa().energy(std::clamp(opt_.target_pressure, plant.pressure_min(), plant.pressure_max()))
                 : e_min_ + opt_.target_energy_share * (e_max_ - e_min_);
  }
  candidates_.clear();
  for (std::size_t i = 0; i < kGridDisplacements; ++i)
    candidates_.push_back(-1.0 + 2.0 * static_cast<double>(i) / static_cast<double>(kGridDisplacements - 1));
}

Control EcmsStrategy::decide(const VehiclePlant& plant, const StepPhysics& d, double p) {
  if (d.standstill) return {0.0, gear_};
  const bool hyd = plant.has_hydraulics() && d.hpm_can_engage;
  const double e = hyd ? plant.hpa().energy(p) : 0.0;
  if (hyd && opt_.adaptive) {
    target_ = std::clamp(e_ref_ - opt_.regen_efficiency * 0.5 * mass_ * d.speed * d.speed, e_min_, e_max_);
    const double ratio = 1.0 + opt_.adaptation_gain * (target_ - e) / (e_max_ - e_min_);
    s_ = s0_ * std::clamp(ratio, 0.0, kMaxEquivalenceRatio);
  }
  std::vector<double>& xs = candidates_;
  xs.resize(kGridDisplacements);
  if (hyd) {
    xs.push_back(plant.max_motor_displacement(d, p));
    xs.push_back(plant.max_pump_displacement(d, p));
    bool saturated = true;
    const std::size_t gi = static_cast<std::size_t>(std::max(gear_, 1) - 1);
    const double x_alone = plant.displacement_for_wheel_torque(d, p, d.wheel_demand(gi, false, true), &saturated);
    if (!saturated) xs.push_back(x_alone);
  }
  Control best{0.0, gear_};
  double best_cost = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(plant.gears());
  std::array<OperatingPoint, plant::kMaxGears> points;
  const std::span<OperatingPoint> per_gear(points.data(), static_cast<std::size_t>(n));
  const auto consider = [&](double x) {
    plant.operating_points(d, p, x, mode_, per_gear);
    const OperatingPoint& any = per_gear[0];  // the HPM's part is every gear's
    if (hyd && !(any.pressure_next >= plant.pressure_min() && any.pressure_next <= plant.pressure_max())) return;
    const double stored = hyd ? s_ * (e - plant.hpa().energy(any.pressure_next)) : 0.0;
    for (int g = 1; g <= n; ++g) {
      const OperatingPoint& o = per_gear[static_cast<std::size_t>(g - 1)];
      if (!o.feasible) continue;
      double j = o.cost + stored;
      if (o.engine_coupled && g != gear_) j += opt_.shift_penalty;
      if (j < best_cost) {
        best_cost = j;
        best = {x, g};
      }
    }
  };
  consider(0.0);
  if (hyd)
    for (double x : xs) consider(x);
  return best;
}

void EcmsStrategy::observe(const OperatingPoint& o) {
  mode_ = VehiclePlant::mode_of(o);
  if (o.engine_coupled) gear_ = o.gear;
}

void EcmsStrategy::signals(std::span<double> out) const {
  out[0] = s_;
  out[1] = target_;
}

}  // namespace hhv::ctl
