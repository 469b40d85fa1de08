// AMT shift schedules of thesis §3.3.3 (Fig. 3.6–3.9, eq 3.16) as data.
//
// A schedule is two-parameter: vehicle speed and the driver's pedal. Per adjacent gear pair
// (g, g+1) and per pedal grid point it holds an upshift speed (g → g+1 when the speed rises above
// it) and a downshift speed (g+1 → g when the speed falls below it), the downshift below the
// upshift by a hysteresis offset so that a speed wandering around a shift point does not make
// the gearbox hunt (the thesis's "upshifting schedules offset against the downshifting ones").
// Lines are linear in pedal between grid points and held beyond its ends.
//
// The pedal is gear-independent: the traction force demanded over the engine's full-load
// traction envelope at that speed (Plant::pedal), so a shift does not move the operating point
// on the schedule (with a per-gear throttle an upshift raises the throttle, which can trigger the
// downshift line: the feedback that needs the thesis's A′/A″ construction).
//
// Three ways to build one:
//  - economic (Fig. 3.6): for each pedal, the speed above which gear g+1 burns less fuel than
//    gear g at the same traction force (engine map, both gears at or above idle speed);
//  - dynamic (eq 3.16, Fig. 3.7): for each engine throttle, the speed above which gear g+1 gives
//    more acceleration a = (T_e i_g i_f η − T_L)/(δ M R_w) than gear g, else g's maximum speed;
//  - from a DP run (Fig. 3.8–3.9): per pedal bin, the speed that best separates the DP's steps in
//    gears ≤ g from those in gears > g (least time misclassified), made non-decreasing in pedal
//    and in gear, offset ± half the hysteresis.
// Every schedule is then made drivable: the downshift speed never lets gear g+1 fall below idle
// speed, the upshift speed is below g's maximum engine speed where that leaves room.
//
// Files: CSV `pedal,up_1_2_kmh,down_2_1_kmh,up_2_3_kmh,down_3_2_kmh,…` one row per pedal point
// (write_csv/read_csv); the result files of `hhv simulate` hold the same under /schedule.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "controllers/plant_names.hpp"

namespace hhv::ctl {

class ShiftSchedule {
 public:
  ShiftSchedule() = default;
  /// up[i][j], down[i][j]: m/s for the pair (gear i+1, gear i+2) at pedal[j].
  /// @throws InputError if sizes mismatch, pedal is not increasing in [0, 1] or down > up.
  ShiftSchedule(std::string name, std::vector<double> pedal, std::vector<std::vector<double>> up,
                std::vector<std::vector<double>> down);

  const std::string& name() const { return name_; }
  std::size_t gears() const { return up_.size() + 1; }
  const std::vector<double>& pedal() const { return pedal_; }
  const std::vector<std::vector<double>>& up() const { return up_; }
  const std::vector<std::vector<double>>& down() const { return down_; }
  /// m/s, the upshift speed of pair i (gear i+1 → i+2) at pedal a.
  double up_speed(std::size_t i, double a) const { return interp(up_[i], a); }
  double down_speed(std::size_t i, double a) const { return interp(down_[i], a); }

  /// The gear after this step: from `current` (1-based) at speed v [m/s] and pedal a; several
  /// shifts in one step are allowed (a launch from standstill in a high gear).
  int next_gear(int current, double v, double a) const;
  /// The schedule with `up_offset` added to every upshift speed and `down_offset` to every
  /// downshift speed [m/s], each held at ≥ 0 and the downshift at most the upshift.
  ShiftSchedule shifted(double up_offset, double down_offset) const;

  /// Writes the CSV atomically (core/output_file.hpp). @throws InputError, OutputError as it does.
  void write_csv(const std::filesystem::path& file) const;
  /// @throws InputError naming file:line for a bad file.
  static ShiftSchedule read_csv(const std::filesystem::path& file);
  /// Columns as written (pedal, then per pair up/down in km/h), for HDF5.
  std::vector<std::string> column_names() const;
  std::vector<std::vector<double>> columns_kmh() const;

 private:
  double interp(const std::vector<double>& line, double a) const;
  std::string name_;
  std::vector<double> pedal_;
  std::vector<std::vector<double>> up_, down_;
};

struct ScheduleOptions {
  std::vector<double> pedal = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  double hysteresis = 3.0 / 3.6;   ///< m/s between upshift and downshift speeds (3 km/h; our choice)
  double speed_step = 0.05 / 3.6;  ///< m/s resolution of the economic/dynamic scans
};

ShiftSchedule economic_schedule(const VehiclePlant& plant, const ScheduleOptions& options = {});
ShiftSchedule dynamic_schedule(const VehiclePlant& plant, const ScheduleOptions& options = {});

/// One sample of a gear distribution (a DP step with the engine driving).
struct GearSample {
  double speed = 0, pedal = 0, weight = 1;  ///< m/s, −, s
  int gear = 1;
  /// kg, the step's fuel in each gear at the DP's state and displacement (+inf where the plant
  /// cannot); empty when unknown.
  std::vector<double> fuel_by_gear;
};
/// The two-parameter schedule of Fig. 3.9 from a gear distribution (Fig. 3.8). For the pair
/// (g, g+1) and a pedal bin, the boundary is the speed that minimizes the cost of the samples in
/// gear g or g+1 that it puts on the other side: the extra fuel the other gear would burn in that
/// step (fuel_by_gear; an impossible gear costs 10 g), or the sample's weight when fuel is
/// unknown. Pairs with no sample on either side take the economic schedule's line.
ShiftSchedule schedule_from_samples(const VehiclePlant& plant, const std::vector<GearSample>& samples,
                                    const ScheduleOptions& options = {});

}  // namespace hhv::ctl
