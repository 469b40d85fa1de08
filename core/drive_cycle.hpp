// Driving cycles: a speed trace v(t) in SI units, loaded from CSV or generated from a regulation
// table, validated once at construction, resampled to a fixed step, and summarized.
//
// Between samples the speed is linear in time (piecewise-linear trace). The solvers step over the
// intervals [t_k, t_k+1] and use, per step (CycleStep):
//   mean speed   v̄_k = (v_k + v_k+1) / 2            (exact mean of the linear segment)
//   acceleration a_k = (v_k+1 − v_k) / (t_k+1 − t_k)  (forward difference = the segment's slope)
// so that Σ v̄_k Δt_k is the trapezoidal distance ∫v dt and the kinetic energy change over a step is
// m v̄_k a_k Δt_k exactly. Statistics follow ../shared/data/PROVENANCE.md: distance = trapezoidal
// ∫v dt; mean = distance/duration; an interval is idle when both its ends are below 0.01 km/h; the
// mean moving speed excludes idle time; a stop is a run of standing samples (< 0.01 km/h) entered
// from motion.
//
// Built-in cycles: the NEDC of UN ECE R83 Annex 4a / EEC Directive 90/C81/01 — four ECE-15
// elementary urban cycles and one EUDC (extra-urban) — generated from the segment tables in
// drive_cycle.cpp.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/csv.hpp"

namespace hhv {

/// Plausibility limits applied to every cycle (input validation, not physics).
struct CycleLimits {
  double max_speed_mps = 200.0 / 3.6;     ///< faster than 200 km/h is not a road-vehicle cycle
  double min_step_s = 1.0e-3;             ///< samples closer than 1 ms are a unit or format error
  double max_step_s = 600.0;              ///< a 10-minute gap between two samples is a hole in the data
  double max_duration_s = 48.0 * 3600.0;  ///< two days
};

/// One interval [t_s, t_s + dt_s] of a cycle, as the DP and the forward simulator use it.
struct CycleStep {
  double t_s;             ///< start time
  double dt_s;            ///< length
  double v0_mps;          ///< speed at the start
  double v1_mps;          ///< speed at the end
  double mean_speed_mps;  ///< (v0 + v1) / 2
  double accel_mps2;      ///< (v1 − v0) / dt
  bool operator==(const CycleStep&) const = default;
};

struct CycleStats {
  double duration_s = 0.0;
  double distance_m = 0.0;  ///< trapezoidal ∫v dt
  double max_speed_mps = 0.0;
  double mean_speed_mps = 0.0;         ///< distance / duration
  double mean_moving_speed_mps = 0.0;  ///< distance / (duration − idle time); 0 if always idle
  double idle_share = 0.0;             ///< share of time in intervals with both ends < 0.01 km/h
  int stops = 0;                       ///< runs of standing samples entered from motion
  double max_accel_mps2 = 0.0;         ///< largest step acceleration (≥ 0)
  double max_decel_mps2 = 0.0;         ///< most negative step acceleration (≤ 0)
  std::size_t samples = 0;
};

/// Speeds below this count as standing (PROVENANCE.md: 0.01 km/h).
inline constexpr double kStandstillSpeedMps = 0.01 / 3.6;

class DriveCycle {
 public:
  /// @param time_s strictly increasing sample times [s]; @param speed_mps speeds [m/s] (≥ 0).
  /// @param source names the origin in error messages ("sample k" is appended).
  /// @throws InputError if any rule of CycleLimits or the list in from_table is broken.
  DriveCycle(std::string name, std::vector<double> time_s, std::vector<double> speed_mps,
             const CycleLimits& limits = {}, std::string source = {});

  /// Reads `time_s,speed_kmh` or `time_s,speed_mps` (extra columns ignored). The name is the file
  /// stem. @throws InputError naming file:line and the rule broken.
  static DriveCycle from_csv(const std::filesystem::path& file, const CycleLimits& limits = {});
  /// As from_csv, from an already split table.
  static DriveCycle from_table(const CsvTable& table, std::string name, const CycleLimits& limits = {});

  const std::string& name() const { return name_; }
  const std::vector<double>& time_s() const { return time_s_; }
  const std::vector<double>& speed_mps() const { return speed_mps_; }
  std::size_t samples() const { return time_s_.size(); }
  double duration_s() const { return time_s_.back() - time_s_.front(); }

  /// Speed at time t by linear interpolation. @throws InputError outside [t_0, t_end].
  double speed_at(double t_s) const;
  /// The cycle on the grid t_0 + k·step for k = 0 … ⌊duration/step⌋ (linear interpolation); a tail
  /// shorter than one step is dropped so that every step is exactly `step_s` long.
  /// @throws InputError unless 0 < step_s ≤ duration and the result has at most 10⁷ samples.
  DriveCycle resampled(double step_s) const;
  /// Per-interval view (samples() − 1 entries), see the header comment.
  std::vector<CycleStep> steps() const;
  /// Step accelerations (v_k+1 − v_k)/Δt_k [m/s²], samples() − 1 entries.
  std::vector<double> acceleration_mps2() const;
  CycleStats statistics() const;

 private:
  struct Checked {};  // the trace was validated by the caller
  DriveCycle(std::string name, std::vector<double> time_s, std::vector<double> speed_mps, Checked)
      : name_(std::move(name)), time_s_(std::move(time_s)), speed_mps_(std::move(speed_mps)) {}

  std::string name_;
  std::vector<double> time_s_;
  std::vector<double> speed_mps_;
};

/// Checks a trace against the rules; where(k) names sample k ("file:line") in messages.
/// @throws InputError "WHERE: RULE" for the first sample that breaks a rule.
void validate_cycle(const std::vector<double>& time_s, const std::vector<double>& speed_mps, const CycleLimits& limits,
                    const std::function<std::string(std::size_t)>& where, const std::string& source);

/// One row of a regulation segment table: over `duration_s` the speed goes linearly from the
/// previous row's end speed to `end_speed_kmh` (idle, acceleration, cruise or deceleration).
struct CycleSegment {
  const char* operation;  ///< "idle", "accelerate", "cruise", "decelerate", "gear change"
  int duration_s;
  double end_speed_kmh;
};

/// A 1 Hz cycle from a segment table starting at standstill at t = 0.
DriveCycle cycle_from_segments(std::string name, const std::vector<CycleSegment>& segments);

/// The segment tables (as data, source in drive_cycle.cpp).
const std::vector<CycleSegment>& ece15_segments();
const std::vector<CycleSegment>& eudc_segments();

DriveCycle ece15_cycle();  ///< 195 s, 0.9940 km
DriveCycle eudc_cycle();   ///< 400 s, 6.9549 km
DriveCycle nedc_cycle();   ///< 4 × ECE-15 + EUDC, shared zero samples merged: 1180 s, 10.931 km

/// Names of the built-in cycles: {"nedc", "ece15", "eudc"}.
const std::vector<std::string>& builtin_cycle_names();

/// A built-in cycle by name, a named cycle along the data path (core/data_path.hpp, sub-folders
/// cycles/ and drive_cycles/), or a CSV file. @throws InputError for unknown names and bad files.
DriveCycle load_drive_cycle(std::string_view name_or_file, const std::filesystem::path& data_dir = {},
                            const CycleLimits& limits = {});

}  // namespace hhv
