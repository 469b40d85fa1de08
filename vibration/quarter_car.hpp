// Quarter-vehicle model, thesis §7.5, eq (7.14)–(7.18), Table 7.5 (CEV, IEV, IHV).
//
//   m_s ẍ_s = −k_s (x_s − x_u) − c_s (ẋ_s − ẋ_u)
//   m_u ẍ_u =  k_s (x_s − x_u) + c_s (ẋ_s − ẋ_u) − k_t (x_u − x_g)           (7.14)
// (tyre damping c_t, ignored by the thesis, is kept as an optional term − c_t (ẋ_u − ẋ_g)).
// State X = [x_s, ẋ_s, x_u, ẋ_u], input U = x_g (road; the thesis's "U = [x_s]" is a misprint),
// outputs Y = [ẍ_s, ẍ_u, x_s − x_u, x_u − x_g] (eq 7.16–7.18):
//   A = [0 1 0 0; −k_s/m_s −c_s/m_s k_s/m_s c_s/m_s; 0 0 0 1; k_s/m_u c_s/m_u −(k_s+k_t)/m_u −c_s/m_u]
//   B = [0 0 0 k_t/m_u]ᵀ,  C = [A row 2; A row 4; 1 0 −1 0; 0 0 1 0],  D = [0 k_t/m_u 0 −1]ᵀ.
// Natural frequencies: undamped, the roots of the 2-DOF characteristic equation
//   m_s m_u ω⁴ − (k_s m_s + k_s m_u + k_t m_s) ω² + k_s k_t = 0   (closed form, the usual reference);
// damped, |λ|/2π of the eigenvalues of A. FRFs Y(iω)/U = C (iω I − A)⁻¹ B + D (Fig. 7.12).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <string>
#include <vector>

namespace hhv::vibration {

struct QuarterCarParams {
  std::string name;
  std::string description;
  double sprung_mass = 0.0;           // kg      (sprung_mass_kg)
  double unsprung_mass = 0.0;         // kg      (unsprung_mass_kg)
  double suspension_stiffness = 0.0;  // N/m     (suspension_stiffness_N_per_m)
  double suspension_damping = 0.0;    // N·s/m   (suspension_damping_Ns_per_m)
  double tyre_stiffness = 0.0;        // N/m     (tyre_stiffness_N_per_m)
  double tyre_damping = 0.0;          // N·s/m   (tyre_damping_Ns_per_m, optional, default 0)

  /// @throws InputError "<source>: <key> = v must be > 0".
  void validate(const std::string& source) const;
};

/// Parses TOML text with the keys above (plus name, description, source). @throws InputError.
QuarterCarParams parse_quarter_car(const std::string& toml_text, const std::string& source);
/// Preset name (cev, iev, ihv: data/quarter_cars/NAME.toml along $HHV_DATA_PATH and the project's
/// data/) or a TOML file path. @throws InputError listing the presets.
QuarterCarParams load_quarter_car(const std::string& name_or_path);

struct QuarterCarStateSpace {
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
  Eigen::Matrix4d C;
  Eigen::Vector4d D;
};
QuarterCarStateSpace state_space(const QuarterCarParams& q);

/// The two undamped natural frequencies (Hz), ascending, from the closed form.
std::array<double, 2> undamped_frequencies_Hz(const QuarterCarParams& q);
/// The damped natural frequencies |λ|/2π (Hz) of the two oscillatory modes, ascending, and their
/// damping ratios. Overdamped (real) eigenvalues give no frequency and are left out.
struct QuarterCarModes {
  std::vector<double> natural_frequencies_Hz;
  std::vector<double> damping_ratios;
};
QuarterCarModes damped_modes(const QuarterCarParams& q);

/// Output names of Y, in order.
const std::array<const char*, 4>& quarter_car_outputs();
/// FRFs of the four outputs to road displacement at angular frequencies `omega` (rad/s): row
/// o = output o (units: 1/s² for the accelerations, 1 for the deflections), column k = omega[k].
Eigen::MatrixXcd quarter_car_frf(const QuarterCarParams& q, const std::vector<double>& omega);

}  // namespace hhv::vibration
