#include "design/power_analysis.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"

namespace hhv {

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

PowerAnalysis analyse_power(const VehicleConfig& config, const DriveCycle& cycle, const PowerAnalysisOptions& options) {
  const auto& v = config.vehicle;
  const auto& d = config.driveline;
  const double mass = v.mass;
  HHV_THROW_UNLESS(mass > 0.0, "vehicle.mass_kg must be > 0");

  PowerAnalysis r;
  r.inertia_factor = rotational_inertia_factor(v, d, mass, 0, /*engine_engaged=*/false, config.hpm.gear_ratio);
  const auto steps = cycle.steps();
  const std::size_t n = steps.size();
  for (auto* s : {&r.time_s, &r.speed_mps, &r.accel_mps2, &r.wheel_force_N, &r.wheel_torque_Nm, &r.wheel_power_W,
                  &r.driveshaft_torque_Nm, &r.hpm_torque_Nm, &r.hpm_speed_rad_per_s}) {
    s->resize(n);
  }
  std::vector<double> traction_power;
  double driving_time = 0.0, above_time = 0.0;
  std::size_t driving_steps = 0, driving_covered = 0, braking_steps = 0, braking_covered = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& s = steps[k];
    const double force = r.inertia_factor * mass * s.accel_mps2 + road_load_force(v, mass, s.mean_speed_mps);
    const double torque = force * v.wheel_radius;
    const double power = force * s.mean_speed_mps;
    const double shaft = wheel_to_machine_torque(torque, d.final_drive_ratio, d.final_drive_efficiency);
    const double hpm = wheel_to_machine_torque(shaft, config.hpm.gear_ratio, config.hpm.gear_efficiency);
    r.time_s[k] = s.t_s;
    r.speed_mps[k] = s.mean_speed_mps;
    r.accel_mps2[k] = s.accel_mps2;
    r.wheel_force_N[k] = force;
    r.wheel_torque_Nm[k] = torque;
    r.wheel_power_W[k] = power;
    r.driveshaft_torque_Nm[k] = shaft;
    r.hpm_torque_Nm[k] = hpm;
    r.hpm_speed_rad_per_s[k] = s.mean_speed_mps / v.wheel_radius * d.final_drive_ratio * config.hpm.gear_ratio;

    r.max_wheel_power_W = std::max(r.max_wheel_power_W, power);
    r.max_wheel_torque_Nm = std::max(r.max_wheel_torque_Nm, torque);
    r.min_wheel_torque_Nm = std::min(r.min_wheel_torque_Nm, torque);
    r.max_hpm_torque_Nm = std::max(r.max_hpm_torque_Nm, std::abs(hpm));
    r.max_hpm_speed_rad_per_s = std::max(r.max_hpm_speed_rad_per_s, r.hpm_speed_rad_per_s[k]);
    if (power > 0.0) {
      r.traction_energy_J += power * s.dt_s;
      traction_power.push_back(power);
      driving_time += s.dt_s;
      if (power > options.power_threshold_W) above_time += s.dt_s;
      ++driving_steps;
      driving_covered += hpm <= options.hpm_max_torque_Nm;
    } else if (power < 0.0) {
      r.braking_energy_J -= power * s.dt_s;
      ++braking_steps;
      braking_covered += -hpm <= options.hpm_max_torque_Nm;
    }
  }
  const auto stats = cycle.statistics();
  r.duration_s = stats.duration_s;
  r.distance_m = stats.distance_m;
  r.share_above_power_threshold = driving_time > 0.0 ? above_time / driving_time : 0.0;
  r.traction_power_p50_W = percentile(traction_power, 50);
  r.traction_power_p90_W = percentile(traction_power, 90);
  r.traction_power_p95_W = percentile(traction_power, 95);
  r.traction_power_p99_W = percentile(traction_power, 99);
  r.hpm_torque_coverage =
      driving_steps ? static_cast<double>(driving_covered) / static_cast<double>(driving_steps) : 0.0;
  r.hpm_braking_coverage =
      braking_steps ? static_cast<double>(braking_covered) / static_cast<double>(braking_steps) : 0.0;
  return r;
}

Summary PowerAnalysis::summary(const PowerAnalysisOptions& options) const {
  Summary s("power analysis");
  s.add("duration_s", duration_s, "s")
      .add("distance_km", distance_m / 1000.0, "km")
      .add("inertia_factor", inertia_factor, "1")
      .add("max_wheel_power_kW", max_wheel_power_W / units::kKW, "kW")
      .add("max_wheel_torque_Nm", max_wheel_torque_Nm, "N*m")
      .add("min_wheel_torque_Nm", min_wheel_torque_Nm, "N*m")
      .add("max_hpm_torque_Nm", max_hpm_torque_Nm, "N*m")
      .add("max_hpm_speed_rpm", units::rad_per_s_to_rpm(max_hpm_speed_rad_per_s), "rpm")
      .add("traction_energy_kWh", units::J_to_kWh(traction_energy_J), "kWh")
      .add("braking_energy_kWh", units::J_to_kWh(braking_energy_J), "kWh")
      .add("traction_power_p50_kW", traction_power_p50_W / units::kKW, "kW")
      .add("traction_power_p90_kW", traction_power_p90_W / units::kKW, "kW")
      .add("traction_power_p95_kW", traction_power_p95_W / units::kKW, "kW")
      .add("traction_power_p99_kW", traction_power_p99_W / units::kKW, "kW")
      .add("share_above_" + std::to_string(static_cast<int>(options.power_threshold_W / units::kKW)) + "kW",
           share_above_power_threshold, "1");
  if (options.hpm_max_torque_Nm > 0.0) {
    s.add("hpm_torque_available_Nm", options.hpm_max_torque_Nm, "N*m")
        .add("hpm_traction_coverage", hpm_torque_coverage, "1")
        .add("hpm_braking_coverage", hpm_braking_coverage, "1");
  }
  return s;
}

}  // namespace hhv
