// Hydraulic pump/motor (HPM): a variable-displacement axial-piston unit on the driveshaft through
// a fixed gear (thesis §2.2.2, eq (2.14)–(2.15), Table 2.2; efficiency trends of Fig. 2.7).
//
// Eq (2.15) gives the shaft torque as the ideal torque x·D·Δp/(2π) times (motor) or divided by
// (pump) a mechanical efficiency. Here that efficiency is not a fitted map but comes from a
// physics-based loss model of the Wilson / McCandlish–Dorey form, with the coefficient set
// Pourmovahed et al. (1992b) published for a 107 cm³/rev variable-displacement axial-piston unit:
//
//   d = D/(2π)                                  [m³/rad]
//   torque loss   T_loss = Cv·μ·d·|ω|                    viscous
//                        + Cf·d·|Δp|                     Coulomb (pressure-proportional)
//                        + |x|·Ch·ρ·d^(5/3)·ω²/2          hydrodynamic (churning)
//   flow loss     Q_loss = Cs·d·Δp/μ                     laminar leakage
//                        + Cst·d^(2/3)·√(2|Δp|/ρ)         turbulent leakage (Cst = 0 by default)
//                        + |x·d·ω|·|Δp|/B                 compressibility
//
// Sign conventions (x ∈ [−1, 1], ω signed, Δp = P_HPA − P_LPA, normally > 0):
//   T_ideal = x·d·Δp   torque the hydraulics put on the shaft, + drives the shaft in +ω direction
//   T_shaft = T_ideal − sgn(ω)·T_loss                (losses always oppose the motion)
//   Q_ideal = x·d·ω    displaced flow, + leaves the HPA
//   q_hpa   = Q_ideal + sgn(Δp)·Q_loss                (leakage always runs from HPA to LPA)
// so the mode follows the sign of x·ω (for Δp > 0): x·ω > 0 is motoring (T_shaft = x·d·Δp − T_loss,
// Q_in = x·d·ω + Q_loss), x·ω < 0 is pumping (|T_shaft| = |x|·d·Δp + T_loss absorbed,
// |Q_out| = |x·d·ω| − Q_loss). Power balance: Δp·q_hpa − T_shaft·ω = T_loss·|ω| + |Δp|·|Q_loss| ≥ 0.
//
// Edge cases:
//   x = 0   with isolate_at_zero_displacement (default) the unit's isolation valve is closed: no
//           flow, no pressure-driven loss, only the viscous drag −sgn(ω)·Cv·μ·d·|ω| while it spins.
//           Without it the unit stays connected: leakage flows and Coulomb friction acts.
//           In the vehicle (core/plant/vehicle_plant.hpp) the HPM clutch
//           is open at x = 0 (Table 4.1), so there the unit is not even spinning and this choice
//           only matters for the bare Hpm (maps, excitation).
//   ω = 0   no flow is displaced; leakage still flows. Coulomb friction is static: it opposes the
//           impending motion (the direction of T_ideal) and never exceeds |T_ideal|, so the
//           breakaway torque is sgn(T_ideal)·max(|T_ideal| − Cf·d·|Δp|, 0).
//   Δp = 0  no hydraulic torque, no leakage: the unit only drags (mode Idle, efficiencies 0).
//   losses larger than the ideal output: T_shaft or q_hpa may change sign (the unit then consumes
//           on both sides); the efficiencies are clamped to [0, 1], never negative or NaN.
// What the default coefficients give (motor mode; pump mode within ≈ 0.01, tests/core/hpm_test.cpp):
// η rises monotonically with |x| (20 % / 60 % / 100 % at 20 MPa, 1500 rpm: 0.62 / 0.85 / 0.89),
// as in Fig. 2.7. The best pressure grows about linearly with speed (viscous and churning losses
// fall with Δp, leakage and compressibility rise with it): ≈ 5 MPa at 500 rpm, 10–11 MPa at 1000,
// 16–18.5 MPa at 1500, 23–26.5 MPa at 2000 rpm, so the thesis's 10–18 MPa band is this model's
// optimum at 1000–1500 rpm HPM speed (about 18–27 km/h through gear 2 and reducer 4.55). The model
// has no speed-independent torque loss, so its absolute maximum (0.92) drifts to low speed and low
// pressure (250 rpm, 2 MPa); inside the working range 16–40 MPa, ≥ 250 rpm it is 0.90 at 16 MPa,
// ≈ 950 rpm, full displacement.
//
// The HPM gear (gear_ratio, HPM shaft speed / driveshaft speed, and its mesh efficiency
// gear_efficiency) belongs to the unit's installation; the driveline computations apply the
// efficiency with the convention of core/vehicle.hpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "core/table.hpp"
#include "core/units.hpp"

namespace hhv {

/// HPM parameters: Table 2.2 and the Pourmovahed et al. (1992b) loss coefficients
/// (via PTO-Comparison HHEA_WEC_noHECM/Calc_Eff.m; see ../shared/data/PROVENANCE.md §4).
/// SI inside; each comment names the TOML key (with its unit suffix where not SI).
struct HpmParams {
  double displacement = 107e-6;                      // hpm.displacement_cc (m³/rev inside) — Table 2.2
  double pressure_nominal = 40e6;                    // hpm.pressure_nominal_MPa (Pa inside) — Table 2.2
  double pressure_peak = 45e6;                       // hpm.pressure_peak_MPa (Pa inside) — Table 2.2
  double speed_max = 3550.0 * units::kRpmToRadPerS;  // hpm.speed_max_rpm (rad/s inside) — Table 2.2
  double gear_ratio = 2.0;                           // hpm.gear_ratio (HPM speed / driveshaft speed) — §2.3.2
  double gear_efficiency = 0.98;             // hpm.gear_efficiency — one spur mesh (our choice, ≈0.98–0.99)
  bool isolate_at_zero_displacement = true;  // hpm.isolate_at_zero_displacement (valve closed at x = 0)

  // Loss coefficients, Pourmovahed et al. (1992b), 107 cm³/rev variable-displacement axial piston.
  double coeff_laminar_leak = 4.26e-9;  // hpm.loss_laminar_leak_Cs (−), Q = Cs·d·Δp/μ
  double coeff_turbulent_leak = 0.0;  // hpm.loss_turbulent_leak_Cst (−), Q = Cst·d^(2/3)·√(2Δp/ρ); source sets 0
  double coeff_viscous = 23.5e3;      // hpm.loss_viscous_Cv (−), T = Cv·μ·d·ω
  double coeff_coulomb = 53.7e-3;     // hpm.loss_coulomb_Cf (−), T = Cf·d·Δp
  double coeff_hydrodynamic = 53.6;   // hpm.loss_hydrodynamic_Ch (−), T = x·Ch·ρ·d^(5/3)·ω²/2
  // Fluid the coefficients were identified with (same source).
  double oil_kinematic_viscosity = 32e-6;  // hpm.oil_viscosity_cSt (m²/s inside)
  double oil_density = 870.0;              // hpm.oil_density (kg/m³)
  double oil_bulk_modulus = 1.7e9;         // hpm.oil_bulk_modulus_GPa (Pa inside)

  /// Ideal torque at nominal pressure and full displacement, D·p_nom/(2π) (Table 2.2: 681 N·m).
  double torque_nominal() const;
  /// @throws InputError naming the TOML key, its value (in the key's unit) and the rule broken,
  ///         e.g. "hpm.displacement_cc = -3 must be in [1, 2000]" (a ParameterError with the key).
  void validate() const;
  bool operator==(const HpmParams&) const = default;
};

/// Which way energy flows through the unit.
enum class HpmMode {
  Idle,   ///< no hydraulic power (x = 0 or Δp = 0): the unit only drags
  Motor,  ///< hydraulic → mechanical: x·ω > 0 (or ω = 0 with torque), HPA discharges
  Pump,   ///< mechanical → hydraulic: x·ω < 0, HPA charges
};

/// Everything about one operating point (SI, signs as in the header comment).
struct HpmPoint {
  HpmMode mode = HpmMode::Idle;
  double torque_ideal = 0.0;   ///< N·m, x·d·Δp
  double torque_loss = 0.0;    ///< N·m ≥ 0, magnitude of the friction torque acting
  double torque_shaft = 0.0;   ///< N·m, torque the HPM puts on its shaft
  double flow_ideal = 0.0;     ///< m³/s, x·d·ω (+ out of the HPA)
  double flow_loss = 0.0;      ///< m³/s, leakage + compressibility, sign of Δp (HPA → LPA)
  double flow_from_hpa = 0.0;  ///< m³/s, + HPA discharges, − HPA charges
  double eta_mech = 0.0;       ///< η_mh ∈ [0, 1]
  double eta_vol = 0.0;        ///< η_v ∈ [0, 1]
  double eta = 0.0;            ///< overall η = η_mh·η_v ∈ [0, 1]

  /// W, hydraulic power taken from the HPA side, Δp·q_hpa (negative when pumping).
  double power_hydraulic(double dp) const { return dp * flow_from_hpa; }
  /// W, mechanical power delivered to the shaft, T_shaft·ω (negative when pumping).
  double power_shaft(double omega) const { return torque_shaft * omega; }
};

/// Result of the inverse model: the displacement fraction for a wanted shaft torque.
struct HpmDisplacement {
  double x = 0.0;          ///< displacement fraction ∈ [−1, 1]
  bool saturated = false;  ///< true if the wanted torque is out of reach; x is then the best one
};

/// Which efficiency a table holds.
enum class HpmEfficiency { Overall, Mechanical, Volumetric };

/// The HPM model: validated parameters plus precomputed loss constants. Immutable and cheap to
/// copy; every member is a pure function, safe to call from many threads.
class Hpm {
 public:
  /// @throws InputError if params.validate() fails.
  explicit Hpm(const HpmParams& params);

  const HpmParams& params() const { return params_; }
  /// m³/rad, D/(2π).
  double displacement_per_rad() const { return d_; }

  /// Full operating point at displacement fraction x ∈ [−1, 1], pressure difference dp [Pa] and
  /// HPM shaft speed omega [rad/s]. x outside [−1, 1] is the caller's bug (asserted in debug).
  HpmPoint evaluate(double x, double dp, double omega) const noexcept;

  /// N·m, x·D·Δp/(2π), eq (2.15) without losses.
  double torque_ideal(double x, double dp) const noexcept { return x * d_ * dp; }
  double torque_shaft(double x, double dp, double omega) const noexcept { return evaluate(x, dp, omega).torque_shaft; }
  double flow_from_hpa(double x, double dp, double omega) const noexcept {
    return evaluate(x, dp, omega).flow_from_hpa;
  }
  double efficiency(double x, double dp, double omega) const noexcept { return evaluate(x, dp, omega).eta; }

  /// Displacement fraction that gives shaft torque `torque` [N·m] at (dp, omega). The loss model
  /// is linear in |x| at fixed (Δp, ω), so T_shaft(x) is piecewise linear with a kink at x = 0
  /// and the inverse is exact (no iteration). T_shaft is increasing in x while
  /// d·Δp > Ch·ρ·d^(5/3)·ω²/2 (true above ≈ 2.2 MPa at 3550 rpm with the default coefficients);
  /// when the branch needed is not increasing the torque is out of reach and x = 0 (saturated).
  /// Out-of-range torques give x = ±1 with saturated = true. The connected-unit model is inverted
  /// (the isolated x = 0 state is a separate choice for the caller).
  HpmDisplacement displacement_for_torque(double torque, double dp, double omega) const noexcept;

  /// Displacement fraction that makes the flow from the HPA `flow` [m³/s] at (dp, omega), the
  /// inverse of flow_from_hpa() for the connected unit (exact: on each side of x = 0 the flow is
  /// x·d·ω·(1 ± Δp/B) plus the x-independent leakage). ω = 0 or a flow beyond x = ±1 gives the
  /// nearest reachable x with saturated = true.
  HpmDisplacement displacement_for_flow(double flow, double dp, double omega) const noexcept;

  /// HPM shaft speed [rad/s] from driveshaft speed (gear ratio of §2.3.2).
  double speed_from_driveshaft(double omega_driveshaft) const noexcept { return params_.gear_ratio * omega_driveshaft; }
  /// Driveshaft torque [N·m] from HPM shaft torque (ideal gear).
  double driveshaft_torque(double torque_shaft) const noexcept { return params_.gear_ratio * torque_shaft; }
  /// False above the maximum speed: the HPM clutch opens (Table 2.2, §2.1).
  bool clutch_engaged(double omega) const noexcept { return std::abs(omega) <= params_.speed_max; }

  // ---- array forms for hot loops (spans of equal length; no allocation, no exceptions) ------
  void torque_shaft(std::span<const double> x, std::span<const double> dp, std::span<const double> omega,
                    std::span<double> out) const noexcept;
  void flow_from_hpa(std::span<const double> x, std::span<const double> dp, std::span<const double> omega,
                     std::span<double> out) const noexcept;
  void efficiency(std::span<const double> x, std::span<const double> dp, std::span<const double> omega,
                  std::span<double> out) const noexcept;
  /// Shaft torque and HPA flow together (what a DP step needs).
  void torque_and_flow(std::span<const double> x, std::span<const double> dp, std::span<const double> omega,
                       std::span<double> torque_out, std::span<double> flow_out) const noexcept;
  /// out_x[i] = displacement_for_torque(torque[i], dp[i], omega[i]).x; out_saturated may be empty.
  void displacement_for_torque(std::span<const double> torque, std::span<const double> dp,
                               std::span<const double> omega, std::span<double> out_x,
                               std::span<bool> out_saturated = {}) const noexcept;

  /// Efficiency over a grid: axes "displacement_fraction" (−), "pressure_difference_Pa" and
  /// "speed_rad_per_s", values (i, j, k) = η(x_i, Δp_j, ω_k).
  /// @throws InputError if an axis is not strictly increasing or has fewer than 2 points.
  Table3 efficiency_table(HpmEfficiency which, std::vector<double> x_axis, std::vector<double> dp_axis,
                          std::vector<double> speed_axis, Extrapolate policy = Extrapolate::Error) const;
  /// Same with default axes: x = 0.05…1 (20 points), Δp = 1 MPa…peak pressure (45), ω = 100 rpm…
  /// maximum speed (24). Pump mode mirrors motor mode closely; tabulate x < 0 explicitly if needed.
  Table3 efficiency_table(HpmEfficiency which = HpmEfficiency::Overall) const;

 private:
  HpmParams params_;
  double d_ = 0.0;         // m³/rad
  double k_visc_ = 0.0;    // N·m per rad/s
  double k_coul_ = 0.0;    // N·m per Pa
  double k_hydro_ = 0.0;   // N·m per (rad/s)²
  double k_lam_ = 0.0;     // m³/s per Pa
  double k_turb_ = 0.0;    // m³/s per √Pa
  double inv_bulk_ = 0.0;  // 1/Pa
};

// ---- inline hot path -----------------------------------------------------------------------

inline HpmPoint Hpm::evaluate(double x, double dp, double omega) const noexcept {
  HHV_ASSERT(x >= -1.0 && x <= 1.0);
  HpmPoint p;
  const double abs_w = std::abs(omega);
  const double abs_dp = std::abs(dp);
  const double sgn_dp = dp > 0.0 ? 1.0 : (dp < 0.0 ? -1.0 : 0.0);
  const double t_visc = k_visc_ * abs_w;
  if (x == 0.0 && params_.isolate_at_zero_displacement) {
    p.torque_loss = t_visc;
    p.torque_shaft = omega > 0.0 ? -t_visc : (omega < 0.0 ? t_visc : 0.0);
    return p;
  }
  const double abs_x = std::abs(x);
  p.torque_ideal = x * d_ * dp;
  p.flow_ideal = x * d_ * omega;
  const double t_coul = k_coul_ * abs_dp;
  const double t_hydro = abs_x * k_hydro_ * omega * omega;
  const double q_leak = k_lam_ * abs_dp + k_turb_ * std::sqrt(abs_dp) + std::abs(p.flow_ideal) * abs_dp * inv_bulk_;
  p.flow_loss = sgn_dp * q_leak;
  p.flow_from_hpa = p.flow_ideal + p.flow_loss;

  if (omega != 0.0) {
    p.torque_loss = t_visc + t_coul + t_hydro;
    p.torque_shaft = p.torque_ideal - (omega > 0.0 ? p.torque_loss : -p.torque_loss);
  } else {  // static friction: opposes the impending motion, never reverses it
    const double abs_ti = std::abs(p.torque_ideal);
    p.torque_loss = std::min(t_coul, abs_ti);
    const double mag = abs_ti - p.torque_loss;
    p.torque_shaft = p.torque_ideal > 0.0 ? mag : -mag;
  }

  const double p_ideal = p.torque_ideal * omega;  // = Δp·Q_ideal
  if (p.torque_ideal == 0.0) {
    p.mode = HpmMode::Idle;
    return p;
  }
  p.mode = (p_ideal > 0.0 || omega == 0.0) ? HpmMode::Motor : HpmMode::Pump;
  const auto clamp01 = [](double v) { return v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0; };
  if (p.mode == HpmMode::Motor) {
    p.eta_mech = clamp01(p.torque_shaft / p.torque_ideal);
    p.eta_vol = p.flow_from_hpa != 0.0 ? clamp01(p.flow_ideal / p.flow_from_hpa) : 0.0;
  } else {
    p.eta_mech = clamp01(p.torque_ideal / p.torque_shaft);
    p.eta_vol = clamp01(p.flow_from_hpa / p.flow_ideal);
  }
  p.eta = p.eta_mech * p.eta_vol;
  return p;
}

}  // namespace hhv
