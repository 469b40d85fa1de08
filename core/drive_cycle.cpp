#include "core/drive_cycle.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

namespace hhv {
namespace {

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

// How speeds are shown in messages: as in the file's column (speed_kmh or speed_mps).
struct SpeedDisplay {
  std::string label = "speed_mps";
  double per_mps = 1.0;
  std::string unit = "m/s";
};

void validate(const std::vector<double>& t, const std::vector<double>& v, const CycleLimits& limits,
              const std::function<std::string(std::size_t)>& where, const std::string& source,
              const SpeedDisplay& show) {
  HHV_THROW_UNLESS(t.size() == v.size(),
                   source + ": " + std::to_string(t.size()) + " times but " + std::to_string(v.size()) + " speeds");
  HHV_THROW_UNLESS(t.size() >= 2, (t.empty() ? source : where(0)) + ": " + std::to_string(t.size()) +
                                      " sample(s); a driving cycle needs at least 2");
  const double v_limit = limits.max_speed_mps * show.per_mps;
  for (std::size_t k = 0; k < t.size(); ++k) {
    HHV_THROW_UNLESS(std::isfinite(t[k]), where(k) + ": time_s is not a finite number");
    HHV_THROW_UNLESS(std::isfinite(v[k]), where(k) + ": " + show.label + " is not a finite number");
    HHV_THROW_UNLESS(v[k] >= 0.0, where(k) + ": " + show.label + " = " + num(v[k] * show.per_mps) +
                                      " is negative; speeds must be >= 0");
    HHV_THROW_UNLESS(v[k] <= limits.max_speed_mps, where(k) + ": " + show.label + " = " + num(v[k] * show.per_mps) +
                                                       " is above the plausible limit of " + num(v_limit) + " " +
                                                       show.unit);
    if (k == 0) continue;
    const double dt = t[k] - t[k - 1];
    HHV_THROW_UNLESS(t[k] != t[k - 1], where(k) + ": time_s = " + num(t[k]) +
                                           " duplicates the previous sample; time must be strictly increasing");
    HHV_THROW_UNLESS(dt > 0.0, where(k) + ": time_s = " + num(t[k]) + " is before the previous sample's " +
                                   num(t[k - 1]) + "; time must be strictly increasing");
    HHV_THROW_UNLESS(dt >= limits.min_step_s,
                     where(k) + ": time step " + num(dt) + " s is shorter than " + num(limits.min_step_s) + " s");
    HHV_THROW_UNLESS(dt <= limits.max_step_s, where(k) + ": time step " + num(dt) + " s is longer than " +
                                                  num(limits.max_step_s) + " s (a gap in the data?)");
  }
  const double duration = t.back() - t.front();
  HHV_THROW_UNLESS(duration <= limits.max_duration_s, where(t.size() - 1) + ": duration " + num(duration) +
                                                          " s is longer than the limit of " +
                                                          num(limits.max_duration_s) + " s");
}

// UN ECE Regulation No. 83, Annex 4a, Appendix 1, Table 1 (= EEC Directive 90/C81/01, MVEG-A):
// the elementary urban cycle (ECE-15), written by phase. Within phases 6 (0→32 km/h), 10 (0→50 km/h)
// and 14 (35→0 km/h) the regulation lists gear-change operations; as in the DieselNet / ADVISOR
// trace (and the 0.9941 km quoted for ECE-15) each phase is run at its mean constant acceleration,
// i.e. the gear changes are folded into the ramp. Total 195 s, 0.9940 km; idle 60 s (30.8 %).
const std::vector<CycleSegment> kEce15 = {
    {"idle", 11, 0.0},         //  1    0–11 s
    {"accelerate", 4, 15.0},   //  2   11–15 s  1.04 m/s²
    {"cruise", 8, 15.0},       //  3   15–23 s
    {"decelerate", 5, 0.0},    //  4   23–28 s  15→10→0 km/h
    {"idle", 21, 0.0},         //  5   28–49 s
    {"accelerate", 12, 32.0},  //  6   49–61 s  0→15, gear change, 15→32 km/h
    {"cruise", 24, 32.0},      //  7   61–85 s
    {"decelerate", 11, 0.0},   //  8   85–96 s  32→10→0 km/h
    {"idle", 21, 0.0},         //  9   96–117 s
    {"accelerate", 26, 50.0},  // 10  117–143 s 0→15→35→50 km/h with two gear changes
    {"cruise", 12, 50.0},      // 11  143–155 s
    {"decelerate", 8, 35.0},   // 12  155–163 s 0.52 m/s²
    {"cruise", 13, 35.0},      // 13  163–176 s
    {"decelerate", 12, 0.0},   // 14  176–188 s 35→32 (gear change), →10, →0 km/h
    {"idle", 7, 0.0},          // 15  188–195 s
};

// UN ECE Regulation No. 83, Annex 4a, Appendix 1, Table 2 (= 90/C81/01): the extra-urban driving
// cycle (EUDC), by operation; during a gear change the speed is held. 400 s, 6.9549 km.
const std::vector<CycleSegment> kEudc = {
    {"idle", 20, 0.0},          //  1    0–20 s
    {"accelerate", 5, 15.0},    //  2   20–25 s  0.83 m/s²
    {"gear change", 2, 15.0},   //  3   25–27 s
    {"accelerate", 9, 35.0},    //  4   27–36 s  0.62 m/s²
    {"gear change", 2, 35.0},   //  5   36–38 s
    {"accelerate", 8, 50.0},    //  6   38–46 s  0.52 m/s²
    {"gear change", 2, 50.0},   //  7   46–48 s
    {"accelerate", 13, 70.0},   //  8   48–61 s  0.43 m/s²
    {"cruise", 50, 70.0},       //  9   61–111 s
    {"decelerate", 8, 50.0},    // 10  111–119 s −0.69 m/s²
    {"cruise", 69, 50.0},       // 11  119–188 s
    {"accelerate", 13, 70.0},   // 12  188–201 s 0.43 m/s²
    {"cruise", 50, 70.0},       // 13  201–251 s
    {"accelerate", 35, 100.0},  // 14  251–286 s 0.24 m/s²
    {"cruise", 30, 100.0},      // 15  286–316 s
    {"accelerate", 20, 120.0},  // 16  316–336 s 0.28 m/s²
    {"cruise", 10, 120.0},      // 17  336–346 s
    {"decelerate", 16, 80.0},   // 18  346–362 s −0.69 m/s²
    {"decelerate", 8, 50.0},    // 19  362–370 s −1.04 m/s²
    {"decelerate", 10, 0.0},    // 20  370–380 s −1.39 m/s², clutch disengaged
    {"idle", 20, 0.0},          // 21  380–400 s
};

}  // namespace

void validate_cycle(const std::vector<double>& time_s, const std::vector<double>& speed_mps, const CycleLimits& limits,
                    const std::function<std::string(std::size_t)>& where, const std::string& source) {
  validate(time_s, speed_mps, limits, where, source, SpeedDisplay{});
}

DriveCycle::DriveCycle(std::string name, std::vector<double> time_s, std::vector<double> speed_mps,
                       const CycleLimits& limits, std::string source)
    : name_(std::move(name)), time_s_(std::move(time_s)), speed_mps_(std::move(speed_mps)) {
  if (source.empty()) source = "cycle '" + name_ + "'";
  validate_cycle(
      time_s_, speed_mps_, limits, [&](std::size_t k) { return source + ": sample " + std::to_string(k); }, source);
}

DriveCycle DriveCycle::from_csv(const std::filesystem::path& file, const CycleLimits& limits) {
  return from_table(CsvTable::read(file), file.stem().string(), limits);
}

DriveCycle DriveCycle::from_table(const CsvTable& table, std::string name, const CycleLimits& limits) {
  const bool kmh = table.has_column("speed_kmh");
  const bool mps = table.has_column("speed_mps");
  HHV_THROW_UNLESS(!(kmh && mps), table.source() + ": both speed_kmh and speed_mps columns; keep one");
  if (!table.has_column("time_s") || !(kmh || mps)) {
    std::string have;
    for (const auto& h : table.header()) have += (have.empty() ? "" : ", ") + h;
    throw InputError(table.source() + ":1: a cycle needs columns time_s and speed_kmh or speed_mps (have " + have +
                     ")");
  }
  std::vector<double> t = table.numeric_column("time_s");
  std::vector<double> v = table.numeric_column(kmh ? "speed_kmh" : "speed_mps");
  SpeedDisplay show;
  if (kmh) {
    show = {"speed_kmh", 3.6, "km/h"};
    for (double& x : v) x = units::kmh_to_mps(x);
  }
  validate(
      t, v, limits, [&](std::size_t k) { return table.where(k); }, table.source(), show);
  return DriveCycle(std::move(name), std::move(t), std::move(v), Checked{});
}

double DriveCycle::speed_at(double t) const {
  HHV_THROW_UNLESS(t >= time_s_.front() && t <= time_s_.back(), "cycle '" + name_ + "': time " + num(t) +
                                                                    " s is outside [" + num(time_s_.front()) + ", " +
                                                                    num(time_s_.back()) + "] s");
  const auto it = std::upper_bound(time_s_.begin(), time_s_.end(), t);
  if (it == time_s_.end()) return speed_mps_.back();
  const std::size_t k = static_cast<std::size_t>(it - time_s_.begin()) - 1;
  const double w = (t - time_s_[k]) / (time_s_[k + 1] - time_s_[k]);
  return speed_mps_[k] + w * (speed_mps_[k + 1] - speed_mps_[k]);
}

DriveCycle DriveCycle::resampled(double step_s) const {
  const double duration = duration_s();
  HHV_THROW_UNLESS(std::isfinite(step_s) && step_s > 0.0 && step_s <= duration,
                   "cycle '" + name_ + "': resampling step " + num(step_s) + " s must be > 0 and <= the duration " +
                       num(duration) + " s");
  const double n_steps = std::floor(duration / step_s + 1e-9);
  HHV_THROW_UNLESS(n_steps < 1e7, "cycle '" + name_ + "': resampling step " + num(step_s) + " s gives " +
                                      num(n_steps + 1) + " samples, more than 1e7");
  const auto n = static_cast<std::size_t>(n_steps) + 1;
  std::vector<double> t(n), v(n);
  std::size_t k = 0;  // segment index, advanced monotonically
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = time_s_.front() + static_cast<double>(i) * step_s;
    if (t[i] > time_s_.back()) t[i] = time_s_.back();  // rounding at the last sample
    while (k + 2 < time_s_.size() && time_s_[k + 1] < t[i]) ++k;
    const double w = std::clamp((t[i] - time_s_[k]) / (time_s_[k + 1] - time_s_[k]), 0.0, 1.0);
    v[i] = speed_mps_[k] + w * (speed_mps_[k + 1] - speed_mps_[k]);
  }
  return DriveCycle(name_, std::move(t), std::move(v), Checked{});  // a valid trace, resampled
}

std::vector<CycleStep> DriveCycle::steps() const {
  std::vector<CycleStep> out(samples() - 1);
  for (std::size_t k = 0; k + 1 < samples(); ++k) {
    const double dt = time_s_[k + 1] - time_s_[k];
    const double v0 = speed_mps_[k];
    const double v1 = speed_mps_[k + 1];
    out[k] = {time_s_[k], dt, v0, v1, 0.5 * (v0 + v1), (v1 - v0) / dt};
  }
  return out;
}

std::vector<double> DriveCycle::acceleration_mps2() const {
  std::vector<double> a(samples() - 1);
  for (std::size_t k = 0; k + 1 < samples(); ++k) {
    a[k] = (speed_mps_[k + 1] - speed_mps_[k]) / (time_s_[k + 1] - time_s_[k]);
  }
  return a;
}

CycleStats DriveCycle::statistics() const {
  CycleStats s;
  s.samples = samples();
  s.duration_s = duration_s();
  double idle_time = 0.0;
  bool moving = false;
  for (std::size_t k = 0; k < samples(); ++k) {
    const double v = speed_mps_[k];
    s.max_speed_mps = std::max(s.max_speed_mps, v);
    const bool standing = v < kStandstillSpeedMps;
    if (standing && moving) ++s.stops;
    moving = !standing;
    if (k + 1 == samples()) break;
    const double dt = time_s_[k + 1] - time_s_[k];
    const double v1 = speed_mps_[k + 1];
    s.distance_m += 0.5 * (v + v1) * dt;
    if (standing && v1 < kStandstillSpeedMps) idle_time += dt;
    const double a = (v1 - v) / dt;
    s.max_accel_mps2 = std::max(s.max_accel_mps2, a);
    s.max_decel_mps2 = std::min(s.max_decel_mps2, a);
  }
  s.mean_speed_mps = s.distance_m / s.duration_s;
  s.idle_share = idle_time / s.duration_s;
  const double moving_time = s.duration_s - idle_time;
  s.mean_moving_speed_mps = moving_time > 0.0 ? s.distance_m / moving_time : 0.0;
  return s;
}

DriveCycle cycle_from_segments(std::string name, const std::vector<CycleSegment>& segments) {
  std::vector<double> t{0.0};
  std::vector<double> v{0.0};
  for (const auto& seg : segments) {
    const double v0 = v.back();
    const double v1 = units::kmh_to_mps(seg.end_speed_kmh);
    for (int i = 1; i <= seg.duration_s; ++i) {
      t.push_back(t.back() + 1.0);
      v.push_back(v0 + (v1 - v0) * static_cast<double>(i) / seg.duration_s);
    }
  }
  return DriveCycle(std::move(name), std::move(t), std::move(v));
}

const std::vector<CycleSegment>& ece15_segments() { return kEce15; }
const std::vector<CycleSegment>& eudc_segments() { return kEudc; }

DriveCycle ece15_cycle() { return cycle_from_segments("ece15", kEce15); }
DriveCycle eudc_cycle() { return cycle_from_segments("eudc", kEudc); }

DriveCycle nedc_cycle() {
  // Consecutive parts share their zero end/start sample (merged), as the regulation's 1180 s.
  std::vector<CycleSegment> all;
  for (int i = 0; i < 4; ++i) all.insert(all.end(), kEce15.begin(), kEce15.end());
  all.insert(all.end(), kEudc.begin(), kEudc.end());
  return cycle_from_segments("nedc", all);
}

const std::vector<std::string>& builtin_cycle_names() {
  static const std::vector<std::string> names{"nedc", "ece15", "eudc"};
  return names;
}

DriveCycle load_drive_cycle(std::string_view name_or_file, const std::filesystem::path& data_dir,
                            const CycleLimits& limits) {
  std::string lower(name_or_file);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "nedc") return nedc_cycle();
  if (lower == "ece15" || lower == "ece-15" || lower == "ece") return ece15_cycle();
  if (lower == "eudc") return eudc_cycle();
  DataLookup lookup;
  lookup.kind = "cycle";
  lookup.subfolders = {"cycles", "drive_cycles"};
  lookup.data_dir = data_dir;
  lookup.builtin_names = builtin_cycle_names();
  lookup.listable = [](const std::filesystem::path& file) {  // list only files that look like cycles
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line) && (line.empty() || line[0] == '#')) {
    }
    return line.rfind("time_s,", 0) == 0;
  };
  return DriveCycle::from_csv(find_data_file(name_or_file, lookup), limits);
}

}  // namespace hhv
