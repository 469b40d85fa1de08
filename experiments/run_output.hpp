// The HDF5 groups of a run (thesis §3.4–3.5, Table 3.1, Fig. 3.8–3.19), shared by the commands and
// studies that write runs: /series (time and the plant's signals, core/plant/signals.hpp, plus the
// strategy's own), the pressure trajectory, the engine operating points, a shift schedule, the gear
// distribution and the braking curves; and the series of a time-domain trajectory.
#pragma once

#include <string>
#include <vector>

#include "controllers/ems_case.hpp"
#include "controllers/transient/hybrid_system.hpp"
#include "core/drive_cycle.hpp"
#include "core/plant/vehicle_plant.hpp"
#include "core/result_file.hpp"

namespace hhv::experiments {

/// One signal of a run, per step, with its unit.
struct RunSeries {
  std::string name, units;
  std::vector<double> values;
};
/// The columns of /series: time_s, the plant's signals (core/plant/signals.hpp), the strategy's extras.
std::vector<RunSeries> run_series(const ctl::Run& run, const DriveCycle& cycle);

/// <prefix>/series/* (time_s, the plant's signals, the strategy's extras), <prefix>/trajectory and
/// <prefix>/engine_points; prefix "" writes /series.
void write_run(ResultFile& f, const plant::VehiclePlant& plant, const ctl::Run& run, const DriveCycle& cycle,
               const std::string& prefix);
void write_schedule(ResultFile& f, const ctl::ShiftSchedule& s, const std::string& group);
/// The gear distribution of a run (Fig. 3.8): speed_kmh, pedal, gear of its engine-driving steps.
void write_gear_distribution(ResultFile& f, const plant::VehiclePlant& plant, const ctl::Run& run,
                             const std::string& group);
/// A time-domain trajectory (controllers/transient/): <group>/time_s and every signal, with units.
void write_trajectory(ResultFile& f, const transient::Trajectory& trajectory, const std::string& group);
/// Fig. 3.3–3.4 curves of the plant's braking geometry under `group`.
void write_braking_curves(ResultFile& f, const plant::VehiclePlant& plant, const std::string& group);

}  // namespace hhv::experiments
