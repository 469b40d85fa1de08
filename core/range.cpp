#include "core/range.hpp"

#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv {

std::string Range::describe() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return "must be in " + std::string(min_exclusive ? "(" : "[") + format_number(min) + ", " + format_number(max) +
           (max_exclusive ? ")" : "]");
  }
  if (has_min) return std::string("must be ") + (min_exclusive ? "> " : ">= ") + format_number(min);
  if (has_max) return std::string("must be ") + (max_exclusive ? "< " : "<= ") + format_number(max);
  return "must be a finite number";
}

namespace {

// A value converted back from SI carries the conversion's round-off: 12 significant digits hide it.
std::string shown(double si_value, double unit) {
  return unit == 1.0 ? format_number(si_value) : format_number(si_value / unit, 12);
}

}  // namespace

void require_parameter(bool ok, const std::string& key, double value, const std::string& rule) {
  if (!ok) throw ParameterError(key, key + " = " + format_number(value, 12) + " must be " + rule);
}

void require_in_range(const std::string& key, double si_value, const Range& range, double unit) {
  if (range.scaled(unit).admits(si_value)) return;
  throw ParameterError(key, key + " = " + shown(si_value, unit) + " " + range.describe());
}

void require_each_in_range(const std::string& key, const std::vector<double>& si_values, const Range& range,
                           double unit) {
  const Range si = range.scaled(unit);
  for (std::size_t i = 0; i < si_values.size(); ++i) {
    if (si.admits(si_values[i])) continue;
    throw ParameterError(key,
                         key + "[" + std::to_string(i) + "] = " + shown(si_values[i], unit) + " " + range.describe());
  }
}

}  // namespace hhv
