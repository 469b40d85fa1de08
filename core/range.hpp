// Allowed ranges of parameter values, and the check that a parameter struct's validate() makes with
// them (STYLE.md lessons 4 and 11).
//
// A parameter is stored in SI and named by its TOML key, whose unit suffix may differ from SI
// (`engine.bore_mm` holds metres). require_in_range() takes the range in the key's unit and `unit`,
// the SI value of one unit of the key (units::kMillimetre for _mm, 1 for SI keys). It compares in SI
// against bound × unit, the same product the config loader forms from the TOML text, so a value
// written exactly at a bound is accepted; and it reports the value in the key's unit (to 12
// significant digits when converted back from SI):
//     engine.bore_mm = 40 must be in [50, 300]
// as a ParameterError carrying the key, which the config loader turns into the file and line.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace hhv {

/// An interval of allowed values; each end closed, open, or absent (±∞). NaN and ±∞ are never in it.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }                          ///< [lo, hi]
  static Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }                      ///< (lo, hi]
  static Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }  ///< > lo
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }

  bool admits(double v) const {
    return std::isfinite(v) && (min_exclusive ? v > min : v >= min) && (max_exclusive ? v < max : v <= max);
  }
  /// Both ends multiplied by `factor` (> 0): the range in another unit.
  Range scaled(double factor) const { return {min * factor, max * factor, min_exclusive, max_exclusive}; }
  /// "must be in [0, 1]", "must be > 0", "must be a finite number", ... for messages.
  std::string describe() const;
};

/// @throws ParameterError "<key> = <value> must be <rule>" unless ok; `value` in the key's unit (shown
/// to 12 significant digits). For rules that involve other keys ("> hpa.pressure_min_MPa = 17").
void require_parameter(bool ok, const std::string& key, double value, const std::string& rule);

/// @throws ParameterError "<key> = <si_value / unit> <range.describe()>" unless `range` (in the key's
/// unit) admits si_value / unit, compared in SI as the header comment says.
void require_in_range(const std::string& key, double si_value, const Range& range, double unit = 1.0);
/// The same for every entry of a list key: "<key>[i] = <value> <rule>".
void require_each_in_range(const std::string& key, const std::vector<double>& si_values, const Range& range,
                           double unit = 1.0);

}  // namespace hhv
