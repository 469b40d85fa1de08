#include "controllers/shift_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"

namespace hhv::ctl {
namespace {

std::string pair_name(const char* dir, std::size_t i) {
  return dir == std::string("up") ? "up_" + std::to_string(i + 1) + "_" + std::to_string(i + 2) + "_kmh"
                                  : "down_" + std::to_string(i + 2) + "_" + std::to_string(i + 1) + "_kmh";
}

// m/s at which the engine in gear (1-based) turns at engine speed w.
double speed_at(const VehiclePlant& p, int gear, double w) {
  const auto& c = p.vehicle();
  return w * c.vehicle.wheel_radius /
         (c.driveline.final_drive_ratio * c.driveline.gear_ratios[static_cast<std::size_t>(gear - 1)]);
}

// Fuel rate (kg/s) in gear at speed v delivering wheel force f, engine coupled; +inf if the engine
// cannot (below idle, above max speed or above full load).
double fuel_in_gear(const VehiclePlant& p, int gear, double v, double f) {
  const auto& c = p.vehicle();
  const auto& dl = c.driveline;
  const std::size_t g = static_cast<std::size_t>(gear - 1);
  const EngineModel& e = p.engine();
  const double w = v / c.vehicle.wheel_radius * dl.final_drive_ratio * dl.gear_ratios[g];
  if (w < e.idle_speed() || w > e.max_speed()) return kInf;
  const double t = wheel_to_machine_torque(f * c.vehicle.wheel_radius, dl.gear_ratios[g] * dl.final_drive_ratio,
                                           dl.gear_efficiencies[g] * dl.final_drive_efficiency);
  if (t > e.max_torque(w)) return kInf;
  return e.fuel_rate(w, t);
}

// Acceleration (eq 3.16) in gear at speed v and throttle a; -inf if the engine would overspeed.
double accel_in_gear(const VehiclePlant& p, int gear, double v, double a) {
  const auto& c = p.vehicle();
  const auto& dl = c.driveline;
  const std::size_t g = static_cast<std::size_t>(gear - 1);
  const EngineModel& e = p.engine();
  const double w = v / c.vehicle.wheel_radius * dl.final_drive_ratio * dl.gear_ratios[g];
  if (w > e.max_speed()) return -kInf;
  const double t = a * e.max_torque(std::max(w, e.idle_speed()));
  const double fw = machine_to_wheel_torque(t, dl.gear_ratios[g] * dl.final_drive_ratio,
                                            dl.gear_efficiencies[g] * dl.final_drive_efficiency) /
                    c.vehicle.wheel_radius;
  const double hr = p.has_hydraulics() ? c.hpm.gear_ratio : 0.0;
  const double delta = rotational_inertia_factor(c.vehicle, dl, c.vehicle.mass, g, true, hr);
  return (fw - road_load_force(c.vehicle, c.vehicle.mass, v)) / (delta * c.vehicle.mass);
}

// Interpolate (x_k, y_k) pairs (any order) at x, held beyond the ends.
double interp_pairs(std::vector<std::pair<double, double>> xy, double x) {
  std::sort(xy.begin(), xy.end());
  if (x <= xy.front().first) return xy.front().second;
  if (x >= xy.back().first) return xy.back().second;
  for (std::size_t i = 1; i < xy.size(); ++i) {
    if (x <= xy[i].first) {
      const double d = xy[i].first - xy[i - 1].first;
      const double f = d > 0 ? (x - xy[i - 1].first) / d : 1.0;
      return xy[i - 1].second + f * (xy[i].second - xy[i - 1].second);
    }
  }
  return xy.back().second;
}

// Boundaries b[i][j] (m/s) → a drivable schedule: up/down around b by `up_off`/`down_off`, the
// downshift speed never below gear i+2's idle speed, the upshift below gear i+1's max speed
// where the hysteresis allows, upshift − downshift ≥ hysteresis.
ShiftSchedule make_schedule(const VehiclePlant& p, std::string name, const ScheduleOptions& o,
                            const std::vector<std::vector<double>>& b, double up_off, double down_off) {
  const EngineModel& e = p.engine();
  const std::size_t pairs = b.size();
  std::vector<std::vector<double>> up(pairs), down(pairs);
  for (std::size_t i = 0; i < pairs; ++i) {
    const int g = static_cast<int>(i) + 1;
    const double lo = speed_at(p, g + 1, e.idle_speed());
    const double hi = 0.98 * speed_at(p, g, e.max_speed());
    for (std::size_t j = 0; j < o.pedal.size(); ++j) {
      double dn = std::max(b[i][j] - down_off, lo);
      double u = std::max(b[i][j] + up_off, dn + o.hysteresis);
      if (u > hi) {
        u = hi;
        dn = std::max(std::min(dn, u - o.hysteresis), std::min(lo, u));
      }
      up[i].push_back(u);
      down[i].push_back(std::min(dn, u));
    }
  }
  return ShiftSchedule(std::move(name), o.pedal, std::move(up), std::move(down));
}

}  // namespace

ShiftSchedule::ShiftSchedule(std::string name, std::vector<double> pedal, std::vector<std::vector<double>> up,
                             std::vector<std::vector<double>> down)
    : name_(std::move(name)), pedal_(std::move(pedal)), up_(std::move(up)), down_(std::move(down)) {
  HHV_THROW_UNLESS(!pedal_.empty(), "shift schedule " + name_ + ": no pedal point");
  for (std::size_t j = 0; j < pedal_.size(); ++j) {
    HHV_THROW_UNLESS(pedal_[j] >= 0.0 && pedal_[j] <= 1.0, "shift schedule " + name_ + ": pedal must be in [0, 1]");
    HHV_THROW_UNLESS(j == 0 || pedal_[j] > pedal_[j - 1], "shift schedule " + name_ + ": pedal must increase");
  }
  HHV_THROW_UNLESS(up_.size() == down_.size(), "shift schedule " + name_ + ": as many downshift as upshift lines");
  for (std::size_t i = 0; i < up_.size(); ++i) {
    HHV_THROW_UNLESS(up_[i].size() == pedal_.size() && down_[i].size() == pedal_.size(),
                     "shift schedule " + name_ + ": every line needs a speed per pedal point");
    for (std::size_t j = 0; j < pedal_.size(); ++j) {
      HHV_THROW_UNLESS(std::isfinite(up_[i][j]) && std::isfinite(down_[i][j]) && down_[i][j] >= 0.0,
                       "shift schedule " + name_ + ": speeds must be finite and >= 0");
      HHV_THROW_UNLESS(down_[i][j] <= up_[i][j], "shift schedule " + name_ + ": " + pair_name("down", i) +
                                                     " must not exceed " + pair_name("up", i) + " (pedal " +
                                                     format_number(pedal_[j]) + ")");
    }
  }
}

double ShiftSchedule::interp(const std::vector<double>& line, double a) const {
  if (a <= pedal_.front()) return line.front();
  if (a >= pedal_.back()) return line.back();
  const std::size_t j =
      static_cast<std::size_t>(std::upper_bound(pedal_.begin(), pedal_.end(), a) - pedal_.begin()) - 1;
  const double f = (a - pedal_[j]) / (pedal_[j + 1] - pedal_[j]);
  return line[j] + f * (line[j + 1] - line[j]);
}

ShiftSchedule ShiftSchedule::shifted(double up_offset, double down_offset) const {
  std::vector<std::vector<double>> up = up_, down = down_;
  for (std::size_t i = 0; i < up.size(); ++i)
    for (std::size_t j = 0; j < pedal_.size(); ++j) {
      up[i][j] = std::max(0.0, up[i][j] + up_offset);
      down[i][j] = std::min(up[i][j], std::max(0.0, down[i][j] + down_offset));
    }
  return ShiftSchedule(name_, pedal_, std::move(up), std::move(down));
}

int ShiftSchedule::next_gear(int g, double v, double a) const {
  const int n = static_cast<int>(gears());
  g = std::clamp(g, 1, n);
  for (int it = 0; it < 2 * n; ++it) {
    if (g < n && v > up_speed(static_cast<std::size_t>(g - 1), a)) {
      ++g;
    } else if (g > 1 && v < down_speed(static_cast<std::size_t>(g - 2), a)) {
      --g;
    } else {
      break;
    }
  }
  return g;
}

std::vector<std::string> ShiftSchedule::column_names() const {
  std::vector<std::string> n{"pedal"};
  for (std::size_t i = 0; i < up_.size(); ++i) {
    n.push_back(pair_name("up", i));
    n.push_back(pair_name("down", i));
  }
  return n;
}

std::vector<std::vector<double>> ShiftSchedule::columns_kmh() const {
  std::vector<std::vector<double>> c{pedal_};
  for (std::size_t i = 0; i < up_.size(); ++i) {
    std::vector<double> u, d;
    for (std::size_t j = 0; j < pedal_.size(); ++j) {
      u.push_back(units::mps_to_kmh(up_[i][j]));
      d.push_back(units::mps_to_kmh(down_[i][j]));
    }
    c.push_back(u);
    c.push_back(d);
  }
  return c;
}

void ShiftSchedule::write_csv(const std::filesystem::path& file) const {
  const auto names = column_names();
  const auto cols = columns_kmh();
  std::string text;
  for (std::size_t c = 0; c < names.size(); ++c) text += (c ? "," : "") + names[c];
  text += "\n";
  char b[64];
  for (std::size_t j = 0; j < pedal_.size(); ++j) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      std::snprintf(b, sizeof b, "%s%.10g", c ? "," : "", cols[c][j]);
      text += b;
    }
    text += "\n";
  }
  write_file_atomically(file, text);
}

ShiftSchedule ShiftSchedule::read_csv(const std::filesystem::path& file) {
  const CsvTable t = CsvTable::read(file);
  std::vector<double> pedal = t.numeric_column("pedal");
  std::vector<std::vector<double>> up, down;
  for (std::size_t i = 0;; ++i) {
    const std::string u = pair_name("up", i), d = pair_name("down", i);
    if (!t.has_column(u)) {
      HHV_THROW_UNLESS(i > 0, file.string() + ": a shift schedule needs columns pedal, up_1_2_kmh, down_2_1_kmh, ...");
      break;
    }
    auto cu = t.numeric_column(u), cd = t.numeric_column(d);
    for (double& v : cu) v = units::kmh_to_mps(v);
    for (double& v : cd) v = units::kmh_to_mps(v);
    up.push_back(std::move(cu));
    down.push_back(std::move(cd));
  }
  try {
    return ShiftSchedule(file.stem().string(), std::move(pedal), std::move(up), std::move(down));
  } catch (const InputError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

ShiftSchedule economic_schedule(const VehiclePlant& p, const ScheduleOptions& o) {
  const EngineModel& e = p.engine();
  const std::size_t pairs = p.gears() - 1;
  std::vector<std::vector<double>> b(pairs);
  for (std::size_t i = 0; i < pairs; ++i) {
    const int g = static_cast<int>(i) + 1;
    const double v0 = speed_at(p, g + 1, e.idle_speed()), v1 = speed_at(p, g, e.max_speed());
    for (double a : o.pedal) {
      double shift = v1;
      for (double v = v0; v <= v1; v += o.speed_step) {
        const double f = std::max(a, 0.02) * p.envelope_force(v);
        const double lo = fuel_in_gear(p, g, v, f), hi = fuel_in_gear(p, g + 1, v, f);
        if ((hi < kInf && hi <= lo) || (lo == kInf && hi < kInf)) {
          shift = v;
          break;
        }
      }
      b[i].push_back(shift);
    }
  }
  return make_schedule(p, "economic", o, b, 0.0, o.hysteresis);
}

ShiftSchedule dynamic_schedule(const VehiclePlant& p, const ScheduleOptions& o) {
  const EngineModel& e = p.engine();
  const std::size_t pairs = p.gears() - 1;
  std::vector<std::vector<double>> b(pairs);
  for (std::size_t i = 0; i < pairs; ++i) {
    const int g = static_cast<int>(i) + 1;
    const double v0 = speed_at(p, g + 1, e.idle_speed()), v1 = speed_at(p, g, e.max_speed());
    std::vector<std::pair<double, double>> pts;  // (pedal at the shift point, shift speed)
    for (double a : o.pedal) {
      const double th = std::max(a, 0.02);
      double shift = v1;
      for (double v = v0; v <= v1; v += o.speed_step) {
        if (accel_in_gear(p, g + 1, v, th) >= accel_in_gear(p, g, v, th)) {
          shift = v;
          break;
        }
      }
      const double env = p.envelope_force(shift);
      pts.emplace_back(env > 0 ? std::min(1.0, th * p.gear_force_max(g, std::min(shift, v1)) / env) : th, shift);
    }
    for (double a : o.pedal) b[i].push_back(interp_pairs(pts, a));
  }
  return make_schedule(p, "dynamic", o, b, 0.0, o.hysteresis);
}

ShiftSchedule schedule_from_samples(const VehiclePlant& p, const std::vector<GearSample>& samples,
                                    const ScheduleOptions& o) {
  const std::size_t pairs = p.gears() - 1, np = o.pedal.size();
  const ShiftSchedule eco = economic_schedule(p, o);
  std::vector<std::vector<double>> b(pairs, std::vector<double>(np, 0.0));
  // nearest pedal grid point of each sample
  std::vector<std::size_t> bin(samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < np; ++j)
      if (std::abs(o.pedal[j] - samples[s].pedal) < std::abs(o.pedal[best] - samples[s].pedal)) best = j;
    bin[s] = best;
  }
  for (std::size_t i = 0; i < pairs; ++i) {
    const int g = static_cast<int>(i) + 1;
    std::vector<std::pair<double, double>> defined;  // (pedal, boundary)
    for (std::size_t j = 0; j < np; ++j) {
      // (speed, +cost for gear g placed above, −cost for gear g+1 placed below)
      std::vector<std::pair<double, double>> pts;
      double w_low = 0, w_high = 0;
      for (std::size_t s = 0; s < samples.size(); ++s) {
        const GearSample& q = samples[s];
        if (bin[s] != j || (q.gear != g && q.gear != g + 1)) continue;
        const bool low = q.gear == g;
        double c = q.weight;
        if (q.fuel_by_gear.size() >= static_cast<std::size_t>(g + 1)) {
          const double own = q.fuel_by_gear[static_cast<std::size_t>(q.gear - 1)];
          const double other = q.fuel_by_gear[static_cast<std::size_t>(low ? g : g - 1)];
          c = (other < kInf ? std::max(other - own, 0.0) : 0.01) + 1e-7 * q.weight;  // tie-break by time
        }
        pts.emplace_back(q.speed, low ? c : -c);
        (low ? w_low : w_high) += c;
      }
      if (w_low <= 0 || w_high <= 0) continue;
      std::sort(pts.begin(), pts.end());
      // threshold after position m: cost = gear-g samples above + gear-(g+1) samples at or below
      double best_cost = w_low, best_s = pts.front().first;  // threshold below all
      double low_below = 0, high_below = 0;
      for (std::size_t m = 0; m < pts.size(); ++m) {
        (pts[m].second > 0 ? low_below : high_below) += std::abs(pts[m].second);
        if (m + 1 < pts.size() && pts[m + 1].first == pts[m].first) continue;
        const double cost = (w_low - low_below) + high_below;
        if (cost < best_cost) {
          best_cost = cost;
          best_s = m + 1 < pts.size() ? 0.5 * (pts[m].first + pts[m + 1].first) : pts[m].first;
        }
      }
      defined.emplace_back(o.pedal[j], best_s);
    }
    for (std::size_t j = 0; j < np; ++j) {
      b[i][j] = defined.empty() ? eco.up()[i][j] - 0.5 * o.hysteresis : interp_pairs(defined, o.pedal[j]);
      if (j > 0) b[i][j] = std::max(b[i][j], b[i][j - 1]);                 // upshifts later at more pedal
      if (i > 0) b[i][j] = std::max(b[i][j], b[i - 1][j] + o.hysteresis);  // ordered across gears
    }
  }
  return make_schedule(p, "dp", o, b, 0.5 * o.hysteresis, 0.5 * o.hysteresis);
}

}  // namespace hhv::ctl
