// Response of a driveline to its engine's or HPM's torque over the source's speed range (thesis
// §4.5.3, Fig. 4.16).
//
// At each source speed n (rpm) of a geometric grid, the source's torque over one period
// (vibration/excitation.hpp) is normalized to 1 N·m mean, T(t)/|a_0|, its harmonics up to
// `max_order` drive the system at the source's DOF, and each DOF's steady amplitude is half the
// peak-to-peak of its periodic response (vibration/response.hpp):
//     fundamental Ω = (2π n / 60) / revolutions_per_period,   harmonic k at k Ω.
// The speeds are independent: they are solved in parallel (OpenMP), and the result does not depend
// on the thread count.
//
// Default speed range, from the vehicle's engine and HPM:
//  - engine excitation: the engine's idle .. max speed;
//  - HPM excitation with the engine in the system (hybrid driving): the same range reflected to the
//    HPM by the speed ratio (eq 4.27: n_h = n_e i_h / i_g), capped at the HPM's maximum speed;
//  - HPM excitation without the engine (HPM driving): 10 rpm .. the HPM's maximum speed.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/vehicle_config.hpp"
#include "vibration/excitation.hpp"
#include "vibration/network.hpp"

namespace hhv::vibration {

struct SpeedRange {
  double min_rpm = 0.0;
  double max_rpm = 0.0;
};

/// The default source speed range of the header comment for `source` driving `system`.
/// @throws InputError if the source is not a node of the system.
SpeedRange default_speed_range(const System& system, ExcitationSource source, const VehicleConfig& vehicle);

struct SpeedSweepOptions {
  ExcitationSource source = ExcitationSource::Engine;
  /// Operating point of the source; its speed is swept. hpm_step, if unset, is `hpm_step` below.
  ExcitationOptions excitation;
  std::optional<double> speed_min_rpm;  ///< unset: default_speed_range()
  std::optional<double> speed_max_rpm;  ///< unset: default_speed_range()
  int points = 200;                     ///< speeds, geometrically spaced; [2, 100000]
  std::optional<double> max_order;      ///< highest excitation order used; unset: default_max_order()
  /// HPM integration step for the sweep (rad): 0.05°, coarser than the single-speed 0.01°.
  double hpm_step = 0.05 * 3.14159265358979323846 / 180.0;
};

/// Amplitudes over speed, DOFs in the system's order.
struct SpeedResponse {
  SpeedRange range;                ///< the range swept (defaults resolved)
  double max_order = 0.0;          ///< the order limit applied
  std::vector<double> speeds_rpm;  ///< source shaft speed, ascending
  /// Vehicle speed at each source speed; 0 when the network has no vehicle node with a radius.
  std::vector<double> vehicle_speed_km_per_h;
  std::vector<double> excitation_max_harmonic_ratio;  ///< largest harmonic / |mean| at each speed
  /// rad per N·m of mean torque, row-major (DOF, speed): amplitude[d * speeds + k].
  std::vector<double> amplitude;

  std::size_t speeds() const { return speeds_rpm.size(); }
  double amplitude_at(std::size_t dof, std::size_t speed) const { return amplitude[dof * speeds() + speed]; }
  /// The speed index of the largest amplitude of `dof` (the lowest such speed on ties).
  std::size_t peak_index(std::size_t dof) const;
};

/// The sweep of the header comment. `system` is assembled from `network` (which names the vehicle
/// node); `vehicle` gives the engine and HPM.
/// @throws ParameterError (keys "points", "speed_min_rpm", "speed_max_rpm", "max_order") for bad
///         options; InputError for a source not in the system or an operating point the torque
///         models refuse (the one at the lowest such speed).
SpeedResponse speed_response(const Network& network, const System& system, const VehicleConfig& vehicle,
                             const SpeedSweepOptions& options);

}  // namespace hhv::vibration
