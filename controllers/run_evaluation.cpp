#include "controllers/run_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/accumulator.hpp"
#include "core/units.hpp"

namespace hhv::ctl {

RunMetrics evaluate_run(const VehiclePlant& plant, const Run& run) {
  const VehicleConfig& cfg = plant.vehicle();
  const bool hyd = plant.has_hydraulics();
  const double Rw = cfg.vehicle.wheel_radius;
  RunMetrics m;
  m.mode_share.assign(kDriveModeCount, 0.0);
  m.gear_share.assign(plant.gears(), 0.0);
  double t_total = 0, t_moving_engine = 0, eta_time = 0, t_eta075 = 0;
  int last_moving_gear = 0;
  const std::size_t n = run.points.size();
  const auto& steps = plant.steps();
  for (std::size_t k = 0; k < n; ++k) {
    const OperatingPoint& o = run.points[k];
    const double dt = steps[k].dt_s;
    const double ww = o.speed / Rw;
    const bool moving = o.mode != DriveMode::Standstill;
    m.fuel += o.cost;
    m.distance += o.speed * dt;
    t_total += dt;
    m.mode_share[static_cast<std::size_t>(o.mode)] += dt;
    if (moving) {
      if (last_moving_gear != 0 && o.gear != last_moving_gear) ++m.shift_count;
      last_moving_gear = o.gear;
    }
    const double pw = o.wheel_torque * ww * dt;
    if (o.engine_coupled) {
      if (o.engine_torque >= 0) m.engine_energy += o.engine_torque * o.engine_speed * dt;
      if (moving) {
        m.gear_share[static_cast<std::size_t>(o.gear - 1)] += dt;
        t_moving_engine += dt;
      }
    }
    if (hyd && o.hpm_engaged) {
      const double shaft = o.hpm_torque * o.hpm_speed * dt;
      (shaft > 0 ? m.hpm_shaft_energy_out : m.hpm_shaft_energy_in) += std::abs(shaft);
      if (o.hpm_displacement != 0.0 && o.hpm_efficiency > 0.0) {
        m.hpm_working_time += dt;
        eta_time += o.hpm_efficiency * dt;
        if (o.hpm_efficiency > 0.75) t_eta075 += dt;
      }
    }
    if (o.wheel_torque < 0.0 && moving) {
      m.braking_energy += -pw;
      if (hyd && plant.hpm().clutch_engaged(o.hpm_speed)) m.braking_energy_hpm_range += -pw;
      if (hyd)
        m.recovered_energy +=
            std::max(0.0, plant.hpa().energy(run.pressure[k + 1]) - plant.hpa().energy(run.pressure[k]));
    }
  }
  m.bookkeeping = bookkeeping_balance(plant, run);
  m.audit = energy_audit(plant, run);
  m.mechanical_brake_energy = m.audit.mechanical_brake_work;
  m.capped_steps = static_cast<int>(plant.capped_steps().size());
  for (double& s : m.mode_share) s = t_total > 0 ? s / t_total : 0.0;
  for (double& s : m.gear_share) s = t_moving_engine > 0 ? s / t_moving_engine : 0.0;
  m.engine_mean_bsfc = m.engine_energy > 0 ? m.fuel / m.engine_energy : 0.0;
  if (hyd && !run.pressure.empty()) {
    m.p_initial = run.pressure.front();
    m.p_final = run.pressure.back();
    const Accumulator& hpa = plant.hpa();
    m.hpa_energy_change = hpa.energy(m.p_final) - hpa.energy(m.p_initial);
    m.hpm_mean_efficiency = m.hpm_working_time > 0 ? eta_time / m.hpm_working_time : 0.0;
    m.hpm_eff_above_075_share = m.hpm_working_time > 0 ? t_eta075 / m.hpm_working_time : 0.0;
    m.equivalent_fuel = equivalent_fuel(m.hpa_energy_change, m.hpm_mean_efficiency, m.engine_mean_bsfc);
    m.recovery_rate = m.braking_energy > 0 ? m.recovered_energy / m.braking_energy : 0.0;
    m.recovery_rate_hpm_range = m.braking_energy_hpm_range > 0 ? m.recovered_energy / m.braking_energy_hpm_range : 0.0;
  }
  m.fuel_corrected = m.fuel - m.equivalent_fuel;
  return m;
}

void add_run_summary(Summary& s, const RunMetrics& m, bool hyd) {
  const auto kWh = [](double J) { return units::J_to_kWh(J); };
  s.add("fuel_g", m.fuel * 1e3, "g");
  s.add("fuel_corrected_g", m.fuel_corrected * 1e3, "g");
  s.add("fuel_L_per_100km", m.distance > 0 ? units::fuel_L_per_100km(m.fuel_corrected, m.distance) : 0.0, "L/100km");
  s.add("distance_km", m.distance / 1e3, "km");
  s.add("diesel_density_kg_per_L", units::kDieselDensity, "kg/L");
  if (hyd) {
    s.add("p_initial_MPa", m.p_initial / 1e6, "MPa").add("p_final_MPa", m.p_final / 1e6, "MPa");
    s.add("hpa_energy_change_kWh", kWh(m.hpa_energy_change), "kWh");
    s.add("equivalent_fuel_g", m.equivalent_fuel * 1e3, "g");
    s.add("hpm_mean_efficiency", m.hpm_mean_efficiency, "1");
    s.add("hpm_eff_above_075_share", m.hpm_eff_above_075_share, "1");
    s.add("hpm_shaft_energy_out_kWh", kWh(m.hpm_shaft_energy_out), "kWh");
    s.add("hpm_shaft_energy_in_kWh", kWh(m.hpm_shaft_energy_in), "kWh");
  }
  s.add("engine_energy_kWh", kWh(m.engine_energy), "kWh");
  s.add("engine_mean_bsfc_g_per_kWh", m.engine_mean_bsfc / units::kGramPerKWhToKgPerJ, "g/kWh");
  s.add("braking_energy_kWh", kWh(m.braking_energy), "kWh");
  s.add("recovered_energy_kWh", kWh(m.recovered_energy), "kWh");
  s.add("recovery_rate", m.recovery_rate, "1");
  if (hyd) {
    s.add("braking_energy_hpm_range_kWh", kWh(m.braking_energy_hpm_range), "kWh");
    s.add("recovery_rate_hpm_range", m.recovery_rate_hpm_range, "1");
  }
  s.add("mechanical_brake_energy_kWh", kWh(m.mechanical_brake_energy), "kWh");
  s.add("shift_count", static_cast<long long>(m.shift_count));
  s.add("capped_steps", static_cast<long long>(m.capped_steps));
  NamedValues modes, gears;
  for (int i = 0; i < kDriveModeCount; ++i)
    modes.emplace_back(plant::to_string(static_cast<DriveMode>(i)), m.mode_share[static_cast<std::size_t>(i)]);
  for (std::size_t g = 0; g < m.gear_share.size(); ++g) gears.emplace_back(std::to_string(g + 1), m.gear_share[g]);
  s.add("mode_share", modes, "1").add("gear_share", gears, "1");
  s.add("bookkeeping_balance_kWh", bookkeeping_values(m.bookkeeping), "kWh");
  s.add("energy_audit", energy_audit_values(m.audit), "");
}

}  // namespace hhv::ctl
