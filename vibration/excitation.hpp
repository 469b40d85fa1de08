// The torque a vehicle's engine or HPM puts on its shaft at a steady speed, and its order spectrum
// (thesis §4.2, Fig. 4.2, 4.4, 4.5): one period of the engine torque of eq (4.17)–(4.18)
// (vibration/engine_excitation.hpp) or of the HPM torque of eq (4.19)–(4.21)
// (vibration/hpm_excitation.hpp), with the geometry taken from the vehicle's [engine] and [hpm]
// parameters, and the spectrum by FFT (vibration/spectrum.hpp).
//
// Speeds are in rpm of the source's own shaft (the HPM turns at n_e i_h / i_g, eq 4.27), as on the
// thesis's axes; pressures in Pa.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/vehicle_config.hpp"
#include "vibration/hpm_excitation.hpp"
#include "vibration/spectrum.hpp"

namespace hhv::vibration {

enum class ExcitationSource { Engine, Hpm };

/// "engine" or "hpm": also the name of the driveline node the source drives.
const char* source_name(ExcitationSource source);
/// The inverse of source_name(). @throws ParameterError (key "source") listing the valid names.
ExcitationSource parse_excitation_source(std::string_view name);

/// The highest order listed and summed by default: 12 for the four-cylinder engine (its firing orders
/// 2, 4, …, 12), 72 for the nine-piston HPM (its 18 pulses per revolution up to the fourth multiple).
double default_max_order(ExcitationSource source);

/// The operating point of the source, its speed apart. Defaults: engine at full load; HPM motoring
/// at full displacement between 30 MPa (HPA) and 1 MPa (LPA).
struct ExcitationOptions {
  double engine_load = 1.0;                ///< fraction of the full-load brake torque, [0, 1]
  double hpm_high_pressure = 30e6;         ///< Pa, high-pressure (HPA) port
  double hpm_low_pressure = 1e6;           ///< Pa, low-pressure (LPA) port
  double hpm_displacement_fraction = 1.0;  ///< x in (0, 1]
  HpmOperation hpm_operation = HpmOperation::Motor;
  /// HPM integration and sample step (rad); unset: HpmExcitationParams' own (0.01°).
  std::optional<double> hpm_step;
};

/// One period of a source's torque and its order spectrum at a shaft speed.
struct ExcitationSignal {
  ExcitationSource source = ExcitationSource::Engine;
  double speed_rpm = 0.0;               ///< of the source's own shaft
  double revolutions_per_period = 1.0;  ///< 2 for the four-stroke engine
  std::vector<double> angle_rad;        ///< crank angle ζ (engine) or shaft angle θ (HPM)
  std::vector<double> torque;           ///< N·m
  std::vector<double> pressure;         ///< Pa: cylinder 1 / piston 0
  OrderSpectrum spectrum;               ///< of `torque`
  // engine only
  std::vector<double> gas_torque, inertia_torque;  ///< N·m, eq (4.17) and (4.18)
  double brake_torque = 0.0;                       ///< N·m, load × full-load torque of the engine map
  double friction_torque = 0.0;                    ///< N·m
  double heat_per_cycle = 0.0;                     ///< J per cylinder and cycle
  double peak_pressure = 0.0;                      ///< Pa
  // HPM only
  std::vector<double> discharge_area_a, discharge_area_b;  ///< normalized valve-plate areas
  double ideal_torque = 0.0;                               ///< N·m, ± Δp x D / 2π
};

/// The excitation of `source` of `vehicle` at `speed_rpm`.
/// @throws ParameterError (key "speed_rpm") for a speed that is not > 0; InputError for a vehicle
///         without an HPM asked for HPM excitation and for operating points the torque models refuse
///         (engine speed outside idle .. max, load outside [0, 1], pressures, displacement).
ExcitationSignal compute_excitation(ExcitationSource source, double speed_rpm, const VehicleConfig& vehicle,
                                    const ExcitationOptions& options = {});

}  // namespace hhv::vibration
