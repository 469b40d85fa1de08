// The per-step signals of a run: one list of (name, unit, value of an OperatingPoint), the columns
// of /series in every result file, whichever strategy produced the run. Names carry their unit
// where it is not SI or dimensionless (`pressure_MPa`, `fuel_rate_g_per_s`).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/plant/operating_point.hpp"

namespace hhv::plant {

struct SignalColumn {
  const char* name;
  const char* unit;
  double (*value)(const OperatingPoint&);
};

/// Every signal, in the order of the columns.
std::span<const SignalColumn> signal_columns();
std::vector<std::string> signal_names();
std::vector<std::string> signal_units();
/// The values of signal_columns() for one point; out.size() == signal_columns().size().
void signal_values(const OperatingPoint& point, std::span<double> out);

}  // namespace hhv::plant
