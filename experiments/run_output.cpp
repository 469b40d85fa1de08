#include "experiments/run_output.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/plant/signals.hpp"
#include "core/units.hpp"

namespace hhv::experiments {

std::vector<RunSeries> run_series(const ctl::Run& run, const DriveCycle& cycle) {
  const std::size_t n = run.points.size();
  const auto names = plant::signal_names();
  const auto unit = plant::signal_units();
  const std::size_t ns = names.size(), ne = run.extra_names.size();
  std::vector<double> rows(n * ns);
  for (std::size_t k = 0; k < n; ++k) plant::signal_values(run.points[k], std::span<double>(rows.data() + k * ns, ns));
  std::vector<RunSeries> out;
  out.push_back({"time_s", "s", std::vector<double>(cycle.time_s().begin(), cycle.time_s().begin() + n)});
  for (std::size_t i = 0; i < ns; ++i) {
    std::vector<double> col(n);
    for (std::size_t k = 0; k < n; ++k) col[k] = rows[k * ns + i];
    out.push_back({names[i], unit[i], std::move(col)});
  }
  for (std::size_t i = 0; i < ne; ++i) {
    std::vector<double> col(n);
    for (std::size_t k = 0; k < n; ++k) col[k] = run.extra[k * ne + i];
    out.push_back({run.extra_names[i], run.extra_units[i], std::move(col)});
  }
  return out;
}

void write_run(ResultFile& f, const plant::VehiclePlant& plant, const ctl::Run& run, const DriveCycle& cycle,
               const std::string& prefix) {
  for (const RunSeries& s : run_series(run, cycle)) {
    if (prefix.empty())
      f.write_series(s.name, s.values, s.units);
    else
      f.write_dataset(prefix + "/series/" + s.name, s.values, {s.values.size()}, s.units);
  }
  if (plant.has_hydraulics()) {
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
  f.write_attribute(prefix.empty() ? "/series" : prefix + "/series", "mode_codes", plant::drive_mode_codes());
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

void write_gear_distribution(ResultFile& f, const plant::VehiclePlant& plant, const ctl::Run& run,
                             const std::string& group) {
  std::vector<double> v, a, g;
  for (const ctl::GearSample& q : ctl::gear_samples(plant, run)) {
    v.push_back(units::mps_to_kmh(q.speed));
    a.push_back(q.pedal);
    g.push_back(static_cast<double>(q.gear));
  }
  f.write_dataset(group + "/speed_kmh", v, {v.size()}, "km/h");
  f.write_dataset(group + "/pedal", a, {a.size()}, "1");
  f.write_dataset(group + "/gear", g, {g.size()}, "1");
}

void write_braking_curves(ResultFile& f, const plant::VehiclePlant& plant, const std::string& group) {
  const BrakingCurves b = braking_curves(RegenBrakingRule{}, plant.braking());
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
  const BrakingGeometry& g = plant.braking();
  f.write_attribute(group, "geometry",
                    "L_a = " + format_number(g.la) + " m, L_b = " + format_number(g.lb) +
                        " m, H_g = " + format_number(g.hg) + " m, beta = " + format_number(g.beta) +
                        ", mass = " + format_number(g.mass) + " kg");
}

void write_trajectory(ResultFile& f, const transient::Trajectory& trajectory, const std::string& group) {
  f.write_dataset(group + "/time_s", trajectory.time, {trajectory.time.size()}, "s");
  for (const auto& s : trajectory.signals) {
    const auto column = trajectory.column(s.name);
    f.write_dataset(group + "/" + s.name, column, {column.size()}, s.unit);
  }
}

}  // namespace hhv::experiments
