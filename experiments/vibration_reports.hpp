// The reports of the vibration analyses the Python package shares with the command layer
// (thesis chapter 4 and §7.5): `hhv modal` (natural frequencies, damping ratios and mode shapes of a
// driveline network) and `hhv quarter-car` (eq 7.14–7.18, Fig. 7.12). Each computes through
// vibration/ and builds the Summary the command prints (--json) and stores, besides the arrays its
// JSON and result file carry; experiments/cli and python/ both call these, so their keys and
// numbers cannot drift apart.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "core/result_file.hpp"
#include "core/summary.hpp"
#include "vibration/modal.hpp"
#include "vibration/network.hpp"
#include "vibration/quarter_car.hpp"

namespace hhv::experiments {

/// model, mode ("as-file" without one), gear and gear_ratio (geared networks), vehicle_mass_kg (a
/// vehicle node with a mass), dofs: the items every driveline command's summary starts with.
void add_model_summary(Summary& s, const vibration::Network& network, const vibration::System& system);

/// Comma-separated names, as the result files store DOF names.
std::string join_names(const std::vector<std::string>& names);

/// `hhv modal`: the undamped modes and the damped natural frequencies of one assembled system.
struct ModalReport {
  std::vector<std::string> dof_names;
  vibration::ModalResult modes;                       ///< undamped, ascending; shapes per column
  std::vector<double> damped_natural_frequencies_Hz;  ///< |λ|/2π of the modes that are not overdamped
  std::vector<double> damping_ratios;                 ///< of the same modes
  std::string network_toml;                           ///< the network as run (result files' config_toml)
  /// add_model_summary's items, rigid_body_modes, highest_frequency_Hz, highest_damped_natural_frequency_Hz.
  Summary summary{"modal"};
};
/// @throws InputError when the system's inertia matrix is not positive definite.
ModalReport modal_report(const vibration::Network& network, const vibration::System& system);
/// /modes: frequencies_Hz, damped_natural_frequencies_Hz, damping_ratios, shapes_mass_normalized and
/// shapes_plot (row-major dof × mode), the dof_names attribute.
void write_modal_report(ResultFile& f, const ModalReport& report);

/// The frequencies of the quarter car's FRF: `points` from f_min_Hz to f_max_Hz
/// (vibration::frequency_grid_rad); the defaults of `hhv quarter-car`.
struct FrfRange {
  double f_min_Hz = 0.1;
  double f_max_Hz = 30.0;
  int points = 600;
};

/// `hhv quarter-car`: the two natural frequencies and the four road FRFs of a quarter vehicle.
struct QuarterCarReport {
  vibration::QuarterCarParams params;
  std::array<double, 2> undamped_frequencies_Hz{};
  vibration::QuarterCarModes modes;    ///< damped natural frequencies |λ|/2π and damping ratios
  std::vector<double> frequencies_Hz;  ///< of the FRF
  Eigen::MatrixXcd frf;                ///< vibration::quarter_car_outputs() × frequencies
  /// vehicle, sprung_mass_kg, unsprung_mass_kg, frf_peak_frequency_Hz, frf_peak_amplitude.
  Summary summary{"quarter-car"};
};
/// @throws InputError for a bad frequency range.
QuarterCarReport quarter_car_report(const vibration::QuarterCarParams& params, const FrfRange& range);
/// The parameters as TOML (result files' config_toml).
std::string quarter_car_toml(const vibration::QuarterCarParams& q);
/// /quarter_car (frequencies_Hz, damping_ratios, undamped_frequencies_Hz) and /frf (frequencies_Hz,
/// each output's amplitude and <output>_phase).
void write_quarter_car_report(ResultFile& f, const QuarterCarReport& report);

}  // namespace hhv::experiments
