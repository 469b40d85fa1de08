#include "experiments/ems_study.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/units.hpp"

namespace hhv::cli {
void add_run_summary(Summary& s, const ctl::EmsCase& c, const ctl::EvaluatedRun& r, const DriveCycle& cycle) {
  const ctl::RunMetrics& m = r.metrics;
  const bool hyd = c.problem.has_hydraulics();
  const double distance = cycle.statistics().distance_m;
  s.add("fuel_g", m.fuel * 1e3, "g");
  s.add("fuel_corrected_g", m.fuel_corrected * 1e3, "g");
  s.add("fuel_L_per_100km", distance > 0 ? units::fuel_L_per_100km(m.fuel_corrected, distance) : 0.0, "L/100km");
  if (hyd) {
    s.add("p_initial_MPa", m.p_initial / 1e6, "MPa").add("p_final_MPa", m.p_final / 1e6, "MPa");
    s.add("hpa_energy_change_kWh", units::J_to_kWh(m.hpa_energy_change), "kWh");
    s.add("equivalent_fuel_g", m.equivalent_fuel * 1e3, "g");
    s.add("hpm_mean_efficiency", m.hpm_mean_efficiency, "1");
    s.add("hpm_eff_above_075_share", m.hpm_eff_above_075_share, "1");
  }
  s.add("engine_energy_kWh", units::J_to_kWh(m.engine_energy), "kWh");
  s.add("engine_mean_bsfc_g_per_kWh", m.engine_mean_bsfc / units::kGramPerKWhToKgPerJ, "g/kWh");
  s.add("braking_energy_kWh", units::J_to_kWh(m.braking_energy), "kWh");
  s.add("recovered_energy_kWh", units::J_to_kWh(m.recovered_energy), "kWh");
  s.add("recovery_rate", m.recovery_rate, "1");
  if (hyd) {
    s.add("braking_energy_hpm_range_kWh", units::J_to_kWh(m.braking_energy_hpm_range), "kWh");
    s.add("recovery_rate_hpm_range", m.recovery_rate_hpm_range, "1");
  }
  s.add("mechanical_brake_energy_kWh", units::J_to_kWh(m.mechanical_brake_energy), "kWh");
  s.add("shift_count", static_cast<long long>(m.shift_count));
  s.add("capped_steps", static_cast<long long>(m.capped_steps));
  NamedValues modes, gears;
  for (int i = 0; i < dp::kDriveModeCount; ++i)
    modes.emplace_back(dp::to_string(static_cast<dp::DriveMode>(i)), m.mode_share[static_cast<std::size_t>(i)]);
  for (std::size_t g = 0; g < m.gear_share.size(); ++g) gears.emplace_back(std::to_string(g + 1), m.gear_share[g]);
  s.add("mode_share", modes, "1").add("gear_share", gears, "1");
  const ctl::EnergyBalance& b = m.balance;
  s.add("energy_balance_kWh",
        NamedValues{{"engine", units::J_to_kWh(b.engine)},
                    {"hydraulic", units::J_to_kWh(b.hydraulic)},
                    {"wheel", units::J_to_kWh(b.wheel)},
                    {"brakes", units::J_to_kWh(b.brakes)},
                    {"mesh_losses", units::J_to_kWh(b.mesh_losses)},
                    {"slip_losses", units::J_to_kWh(b.slip_losses)},
                    {"hpm_losses", units::J_to_kWh(b.hpm_losses)},
                    {"residual", units::J_to_kWh(b.residual)},
                    {"stored_change", units::J_to_kWh(b.stored_change)},
                    {"hpa_step_defect", units::J_to_kWh(b.hpa_step_defect)}},
        "kWh");
  s.add("seconds", r.solve_seconds, "s");
}

void write_run(ResultFile& f, const ctl::EmsCase& c, const ctl::Run& run, const DriveCycle& cycle, const std::string& prefix) {
  const std::size_t n = run.points.size();
  const auto names = c.problem.signal_names();
  const auto unit = c.problem.signal_units();
  const std::size_t ns = names.size(), ne = run.extra_names.size();
  std::vector<double> rows(n * ns);
  for (std::size_t k = 0; k < n; ++k) c.problem.signals_of(run.points[k], std::span<double>(rows.data() + k * ns, ns));
  const auto series = [&](const std::string& name, const std::vector<double>& v, const std::string& u) {
    if (prefix.empty())
      f.write_series(name, v, u);
    else
      f.write_dataset(prefix + "/series/" + name, v, {v.size()}, u);
  };
  std::vector<double> col(n);
  for (std::size_t k = 0; k < n; ++k) col[k] = cycle.time_s()[k];
  series("time_s", col, "s");
  for (std::size_t i = 0; i < ns; ++i) {
    for (std::size_t k = 0; k < n; ++k) col[k] = rows[k * ns + i];
    series(names[i], col, unit[i]);
  }
  for (std::size_t i = 0; i < ne; ++i) {
    for (std::size_t k = 0; k < n; ++k) col[k] = run.extra[k * ne + i];
    series(run.extra_names[i], col, run.extra_units[i]);
  }
  if (c.problem.has_hydraulics()) {
    std::vector<double> p(run.pressure.size());
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = run.pressure[k] / 1e6;
    f.write_dataset((prefix.empty() ? "" : prefix) + "/trajectory/pressure_MPa", p, {p.size()}, "MPa");
  }
  std::vector<double> es, et;  // engine operating points (Fig. 3.12)
  for (const auto& o : run.points)
    if (o.engine_coupled && o.engine_torque > 0.0) {
      es.push_back(units::rad_per_s_to_rpm(o.engine_speed));
      et.push_back(o.engine_torque);
    }
  f.write_dataset((prefix.empty() ? "" : prefix) + "/engine_points/speed_rpm", es, {es.size()}, "rpm");
  f.write_dataset((prefix.empty() ? "" : prefix) + "/engine_points/torque_Nm", et, {et.size()}, "N*m");
  std::string modes;
  for (int m = 0; m < dp::kDriveModeCount; ++m)
    modes += std::to_string(m) + "=" + dp::to_string(static_cast<dp::DriveMode>(m)) + (m + 1 < dp::kDriveModeCount ? "," : "");
  f.write_attribute(prefix.empty() ? "/series" : prefix + "/series", "mode_codes", modes);
}

void write_schedule(ResultFile& f, const ctl::ShiftSchedule& s, const std::string& group) {
  const auto names = s.column_names();
  const auto cols = s.columns_kmh();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string n = names[i];
    f.write_dataset(group + "/" + n, cols[i], {cols[i].size()}, i == 0 ? "1" : "km/h");
  }
  f.write_attribute(group, "name", s.name());
}

void write_gear_distribution(ResultFile& f, const ctl::EmsCase& c, const ctl::Run& run, const std::string& group) {
  std::vector<double> v, a, g;
  for (const ctl::GearSample& q : ctl::gear_samples(c.plant, run)) {
    v.push_back(units::mps_to_kmh(q.speed));
    a.push_back(q.pedal);
    g.push_back(static_cast<double>(q.gear));
  }
  f.write_dataset(group + "/speed_kmh", v, {v.size()}, "km/h");
  f.write_dataset(group + "/pedal", a, {a.size()}, "1");
  f.write_dataset(group + "/gear", g, {g.size()}, "1");
}

void write_braking_curves(ResultFile& f, const ctl::EmsCase& c, const std::string& group) {
  const ctl::BrakingCurves b = ctl::braking_curves(ctl::RegenBrakingRule{}, c.plant.braking());
  const auto w = [&](const char* n, const std::vector<double>& v, const char* u) {
    f.write_dataset(group + "/" + n, v, {v.size()}, u);
  };
  w("braking_intensity", b.z, "1");
  w("front_mech_N", b.front, "N");
  w("rear_mech_N", b.rear_mech, "N");
  w("regen_N", b.regen, "N");
  w("regen_ratio", b.regen_ratio, "1");
  w("i_curve_front_N", b.ideal_front, "N");
  w("i_curve_rear_N", b.ideal_rear, "N");
  w("beta_line_front_N", b.beta_front, "N");
  w("beta_line_rear_N", b.beta_rear, "N");
  w("rear_lock_line_front_N", b.lock_front, "N");
  w("rear_lock_line_rear_N", b.lock_rear, "N");
  const BrakingGeometry& g = c.plant.braking();
  f.write_attribute(group, "geometry", "L_a = " + format_number(g.la) + " m, L_b = " + format_number(g.lb) +
                                           " m, H_g = " + format_number(g.hg) + " m, beta = " + format_number(g.beta) +
                                           ", mass = " + format_number(g.mass) + " kg");
}

}  // namespace hhv::cli
