// The statistics of a driving cycle as `hhv cycle info` prints them (--json) and the Python
// package's Cycle.stats() returns them: one Summary, so the keys cannot drift apart.
#pragma once

#include "core/drive_cycle.hpp"
#include "core/summary.hpp"

namespace hhv::experiments {

/// name, duration_s, distance_km, max/mean/mean_moving speed (km/h), idle_share, stops,
/// max_accel_mps2, max_decel_mps2, samples (core/drive_cycle.hpp CycleStats).
Summary cycle_summary(const DriveCycle& cycle);

}  // namespace hhv::experiments
