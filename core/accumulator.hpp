// Hydraulic accumulators (thesis §2.2.3, eq (2.16); design point §2.3.2; eq (3.17) of §3.4).
//
// High-pressure accumulator (HPA): a bladder accumulator whose gas follows a polytropic law
// P·V_gas^k = P0·V0^k (adiabatic, k = 1.4 by default; thermal loss neglected as in the thesis).
// P0 is the pre-charge = minimum working pressure, V0 the gas volume at P0 (design point 17 MPa,
// 70 L, maximum 40 MPa; the rule-based runs start at 30 MPa). Oil volume is counted from the P0
// state (no usable oil at P0), and the stored energy is relative to P0, eq (2.16):
//
//   V_gas(P) = V0·(P0/P)^(1/k),   V_oil(P) = V0 − V_gas(P),
//   E(P)     = P0·V0/(k − 1)·[(P/P0)^((k−1)/k) − 1]   (= ∫ P dV_oil from P0 to P).
//
// One step of the DP or the forward simulator moves an oil volume ΔV_oil into the HPA
// (ΔV_oil = −q_hpa·Δt with the HPM flow of core/hpm.hpp); the new pressure is
// P' = P·(V_gas/(V_gas − ΔV_oil))^k, and +inf when the gas would be compressed to nothing. The work
// of that step is exactly E(P') − E(P) = ∫P dV_oil = P̄·ΔV_oil with the step's mean pressure
//   P̄ = P/((k − 1) u) · [(1 − u)^(1−k) − 1],   u = ΔV_oil/V_gas(P)            (mean_pressure())
// Below P0 the polytropic curve is continued mathematically; such states (and those above P_max)
// are infeasible: a caller checks feasible(P) and gives them +inf cost.
//
// Low-pressure accumulator (LPA): the thesis only says it stores oil and is charged with a low
// pressure against cavitation. It is modelled as a polytropic gas coupled to the HPA by oil
// conservation (the circuit is closed: the oil that leaves the HPA, leakage included, ends in the
// LPA): with P_L0 and V_L0 its pressure and gas volume while the HPA is at P0,
// P_LPA = P_L0·(V_L0/(V_L0 + V_oil,HPA))^k. Its pressure is a function of the HPA pressure, so
// Δp = P_HPA − P_LPA(P_HPA) adds no state to the DP; its gas gives the work ∫P_LPA dV of a step
// back, so the HPM works against the step's mean Δp (mean_pressure_difference()). The default, 1 MPa with 150 L of gas
// (about twice the HPA gas volume), lets the LPA fall only to 0.76 MPa when the HPA is full; the alternative `constant`
// model (P_LPA = P_L0) is what a single-state model without LPA data would assume, and is available for comparison.
#pragma once

#include <cmath>
#include <limits>
#include <span>

#include "core/units.hpp"

namespace hhv {

/// HPA parameters (design point of §2.3.2). SI inside; comments name the TOML keys.
struct AccumulatorParams {
  double pressure_min = 17e6;      // hpa.pressure_min_MPa (Pa inside): pre-charge P0 = minimum pressure
  double gas_volume = 70e-3;       // hpa.gas_volume_L (m³ inside): gas volume V0 at P0
  double pressure_max = 40e6;      // hpa.pressure_max_MPa (Pa inside)
  double polytropic_index = 1.4;   // hpa.polytropic_index (−), k > 1
  double pressure_initial = 30e6;  // hpa.pressure_initial_MPa (Pa inside): start of forward simulations (§3.4)

  /// @throws InputError naming the key, its value and the rule, e.g.
  ///         "hpa.gas_volume_L = -2 must be in [0.1, 10000]" (a ParameterError with the key).
  void validate() const;
  bool operator==(const AccumulatorParams&) const = default;
};

/// The HPA gas model: pure functions of pressure and oil volume (state belongs to the caller).
class Accumulator {
 public:
  /// @throws InputError if params.validate() fails.
  explicit Accumulator(const AccumulatorParams& params);

  const AccumulatorParams& params() const { return params_; }

  /// m³, gas volume at pressure p [Pa] (p > 0).
  double gas_volume(double p) const noexcept { return v0_ * std::pow(p0_ / p, inv_k_); }
  /// Pa, pressure at gas volume v [m³]; +inf for v ≤ 0.
  double pressure_from_gas_volume(double v) const noexcept {
    return v > 0.0 ? p0_ * std::pow(v0_ / v, k_) : std::numeric_limits<double>::infinity();
  }
  /// m³, oil volume stored relative to the P0 state (negative below P0).
  double oil_volume(double p) const noexcept { return v0_ - gas_volume(p); }
  /// Pa, pressure holding oil volume v_oil [m³] (relative to P0); +inf for v_oil ≥ V0.
  double pressure_from_oil_volume(double v_oil) const noexcept { return pressure_from_gas_volume(v0_ - v_oil); }
  /// J, stored energy relative to P0, eq (2.16).
  double energy(double p) const noexcept { return e_scale_ * (std::pow(p / p0_, exp_e_) - 1.0); }
  /// Pa, pressure that stores energy e [J] relative to P0 (inverse of eq (2.16)); e ≥ −P0·V0/(k−1).
  double pressure_from_energy(double e) const noexcept { return p0_ * std::pow(1.0 + e / e_scale_, 1.0 / exp_e_); }
  /// J, energy stored going from p_from to p_to (negative when discharging).
  double energy_between(double p_from, double p_to) const noexcept { return energy(p_to) - energy(p_from); }
  /// Pa, pressure after oil volume dv_in [m³] flows in (dv_in < 0: out) starting from p;
  /// +inf if the gas would vanish. P' = P·(V_gas/(V_gas − ΔV))^k.
  double pressure_after_oil_flow(double p, double dv_in) const noexcept {
    const double vg = gas_volume(p);
    const double vg_next = vg - dv_in;
    return vg_next > 0.0 ? p * std::pow(vg / vg_next, k_) : std::numeric_limits<double>::infinity();
  }
  /// Pa, mean pressure over the step in which oil volume dv_in [m³] flows in from p: the exact work
  /// (E(P') − E(P))/dv_in of eq (2.16), in a form free of cancellation (expm1, log1p); p at
  /// dv_in = 0, +inf if the gas would vanish.
  double mean_pressure(double p, double dv_in) const noexcept;
  /// P0 ≤ p ≤ P_max (exact; NaN is infeasible).
  bool feasible(double p) const noexcept { return p >= p0_ && p <= params_.pressure_max; }
  /// m³, oil volume between P0 and P_max.
  double usable_oil_volume() const noexcept { return oil_volume(params_.pressure_max); }
  /// J, energy between P0 and P_max.
  double capacity() const noexcept { return energy(params_.pressure_max); }

  // ---- array forms (equal-length spans; no allocation, no exceptions) ------------------------
  void pressure_after_oil_flow(std::span<const double> p, std::span<const double> dv_in,
                               std::span<double> out) const noexcept;
  void energy(std::span<const double> p, std::span<double> out) const noexcept;
  void oil_volume(std::span<const double> p, std::span<double> out) const noexcept;
  void pressure_from_oil_volume(std::span<const double> v_oil, std::span<double> out) const noexcept;

 private:
  AccumulatorParams params_;
  double p0_ = 0.0, v0_ = 0.0, k_ = 0.0, inv_k_ = 0.0, exp_e_ = 0.0, e_scale_ = 0.0;
};

/// How the LPA pressure is modelled (see the header comment).
enum class LpaModel {
  Polytropic,  ///< gas spring coupled to the HPA by oil conservation (default)
  Constant,    ///< fixed pressure P_L0
};

/// LPA parameters. SI inside; comments name the TOML keys.
struct LpaParams {
  LpaModel model = LpaModel::Polytropic;  // lpa.model = "polytropic" | "constant"
  double pressure_precharge = 1.0e6;      // lpa.pressure_precharge_MPa (Pa inside): P_L0, while the HPA is at P0
  double gas_volume = 150e-3;             // lpa.gas_volume_L (m³ inside): V_L0, while the HPA is at P0
  double polytropic_index = 1.4;          // lpa.polytropic_index (−)

  /// @throws InputError naming the key, its value and the rule.
  void validate() const;
  bool operator==(const LpaParams&) const = default;
};

/// The LPA: pressure as a function of the oil volume held by the HPA.
class LowPressureAccumulator {
 public:
  /// @throws InputError if params.validate() fails.
  explicit LowPressureAccumulator(const LpaParams& params);
  const LpaParams& params() const { return params_; }

  /// Pa, LPA pressure when the HPA holds oil volume hpa_oil_volume [m³] (relative to its P0);
  /// +inf if the LPA gas would vanish.
  double pressure(double hpa_oil_volume) const noexcept {
    if (params_.model == LpaModel::Constant) return params_.pressure_precharge;
    const double v = params_.gas_volume + hpa_oil_volume;
    return v > 0.0 ? params_.pressure_precharge * std::pow(params_.gas_volume / v, params_.polytropic_index)
                   : std::numeric_limits<double>::infinity();
  }
  /// Pa, mean LPA pressure while the HPA's oil volume grows by dv [m³] from hpa_oil_volume: the
  /// exact work ∫P_LPA dV of its gas over the step per unit volume (cancellation-free); the
  /// pressure itself at dv = 0, +inf if the gas would vanish.
  double mean_pressure(double hpa_oil_volume, double dv) const noexcept;

 private:
  LpaParams params_;
};

/// Cross-check of the two accumulators: the LPA must stay below the HPA minimum pressure so that
/// Δp > 0 in every feasible state. @throws InputError naming both keys.
void validate_accumulator_pair(const AccumulatorParams& hpa, const LpaParams& lpa);

/// Pa, HPM working pressure Δp = P_HPA − P_LPA at HPA pressure p_hpa (thesis §2.2.2).
inline double pressure_difference(const Accumulator& hpa, const LowPressureAccumulator& lpa, double p_hpa) noexcept {
  return p_hpa - lpa.pressure(hpa.oil_volume(p_hpa));
}
/// Pa, the mean working pressure of a step that moves oil volume dv_in [m³] into the HPA from
/// p_hpa: the exact work ∫(P_HPA − P_LPA) dV of the step over dv_in, i.e. [ΔE_HPA − W_LPA]/ΔV with
/// eq (2.16) and the LPA gas's work; pressure_difference() at dv_in = 0.
inline double mean_pressure_difference(const Accumulator& hpa, const LowPressureAccumulator& lpa, double p_hpa,
                                       double dv_in) noexcept {
  return hpa.mean_pressure(p_hpa, dv_in) - lpa.mean_pressure(hpa.oil_volume(p_hpa), dv_in);
}
/// Array form of pressure_difference().
void pressure_difference(const Accumulator& hpa, const LowPressureAccumulator& lpa, std::span<const double> p_hpa,
                         std::span<double> out) noexcept;

/// kg, equivalent fuel of energy left in the HPA at the end of a cycle, eq (3.17):
/// Equ_fuel = E_HPA·eff_HPM·BSFC_Eng.
/// @param stored_energy J (E_HPA, relative to the start of the cycle)
/// @param hpm_efficiency average HPM efficiency over the cycle (−)
/// @param bsfc kg/J, average engine BSFC (g/kWh · units::kGramPerKWhToKgPerJ)
constexpr double equivalent_fuel(double stored_energy, double hpm_efficiency, double bsfc) noexcept {
  return stored_energy * hpm_efficiency * bsfc;
}

}  // namespace hhv
