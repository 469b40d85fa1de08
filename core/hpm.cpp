// HPM loss model, inverse and tables (eq (2.14)–(2.15), Table 2.2); see core/hpm.hpp.
#include "core/hpm.hpp"

#include <array>
#include <charconv>
#include <string>

#include "core/error.hpp"
#include "core/range.hpp"

namespace hhv {

double HpmParams::torque_nominal() const { return displacement * pressure_nominal / (2.0 * units::kPi); }

void HpmParams::validate() const {
  using units::kMPa;
  require_in_range("hpm.displacement_cc", displacement, Range::closed(1.0, 2000.0), units::kCubicCm);
  // Physical ranges: the unit's size and pressures those of road-vehicle pump/motors; a loss
  // coefficient at most the one whose loss alone, at 40 MPa and 3550 rpm on Table 2.2's unit, is of
  // the order of the ideal torque or flow (the Pourmovahed et al. values are 10^2 to 10^3 below it),
  // and Cf < 1 exactly: at Cf = 1 Coulomb friction alone cancels the ideal torque at any pressure.
  require_in_range("hpm.pressure_nominal_MPa", pressure_nominal, Range::open_closed(0.0, 100.0), kMPa);
  require_in_range("hpm.pressure_peak_MPa", pressure_peak, Range::open_closed(0.0, 100.0), kMPa);
  require_parameter(pressure_peak >= pressure_nominal, "hpm.pressure_peak_MPa", units::Pa_to_MPa(pressure_peak),
                    ">= hpm.pressure_nominal_MPa = " + format_number(units::Pa_to_MPa(pressure_nominal)));
  require_in_range("hpm.speed_max_rpm", speed_max, Range::closed(100.0, 20000.0), units::kRpmToRadPerS);
  require_in_range("hpm.gear_ratio", gear_ratio, Range::closed(0.2, 10.0));
  require_in_range("hpm.gear_efficiency", gear_efficiency, Range::open_closed(0.0, 1.0));
  require_in_range("hpm.loss_laminar_leak_Cs", coeff_laminar_leak, Range::closed(0.0, 1e-6));
  require_in_range("hpm.loss_turbulent_leak_Cst", coeff_turbulent_leak, Range::closed(0.0, 0.1));
  require_in_range("hpm.loss_viscous_Cv", coeff_viscous, Range::closed(0.0, 1e6));
  require_in_range("hpm.loss_coulomb_Cf", coeff_coulomb, Range{0.0, 1.0, false, true});
  require_in_range("hpm.loss_hydrodynamic_Ch", coeff_hydrodynamic, Range::closed(0.0, 1000.0));
  // Hydraulic oils: a few cSt hot to ~10^4 near their pour point; 0.1 GPa is an aerated oil's
  // bulk modulus, 5 GPa beyond any fluid's.
  require_in_range("hpm.oil_viscosity_cSt", oil_kinematic_viscosity, Range::closed(1.0, 10000.0), units::kCentistokes);
  require_in_range("hpm.oil_density", oil_density, Range::closed(500.0, 1500.0));
  require_in_range("hpm.oil_bulk_modulus_GPa", oil_bulk_modulus, Range::closed(0.1, 5.0), units::kGPa);
}

Hpm::Hpm(const HpmParams& params) : params_(params) {
  params_.validate();
  d_ = params_.displacement / (2.0 * units::kPi);
  const double mu = params_.oil_kinematic_viscosity * params_.oil_density;  // Pa·s
  k_visc_ = params_.coeff_viscous * mu * d_;
  k_coul_ = params_.coeff_coulomb * d_;
  k_hydro_ = 0.5 * params_.coeff_hydrodynamic * params_.oil_density * std::pow(d_, 5.0 / 3.0);
  k_lam_ = params_.coeff_laminar_leak * d_ / mu;
  k_turb_ = params_.coeff_turbulent_leak * std::pow(d_, 2.0 / 3.0) * std::sqrt(2.0 / params_.oil_density);
  inv_bulk_ = 1.0 / params_.oil_bulk_modulus;
}

namespace {
// x limited to [−1, 1], saturated beyond it; rounding of a value computed at x = ±1 does not count.
HpmDisplacement clamped_to_full_displacement(HpmDisplacement r) {
  constexpr double kRoundOff = 1e-12;
  if (r.x > 1.0) {
    r.saturated = r.x > 1.0 + kRoundOff;
    r.x = 1.0;
  } else if (r.x < -1.0) {
    r.saturated = r.x < -1.0 - kRoundOff;
    r.x = -1.0;
  }
  return r;
}
}  // namespace

HpmDisplacement Hpm::displacement_for_torque(double torque, double dp, double omega) const noexcept {
  HpmDisplacement r;
  const double a = d_ * dp;  // ideal torque per unit x
  const double t_coul = k_coul_ * std::abs(dp);
  if (omega == 0.0) {
    // T(x) = sgn(x)·max(|x|·a − Tc, 0) for a > 0 (static friction, see evaluate()).
    if (torque == 0.0) return r;
    if (a <= 0.0) {
      r.saturated = true;
      return r;
    }
    r.x = torque > 0.0 ? (torque + t_coul) / a : (torque - t_coul) / a;
  } else {
    // T(x) = x·a − c0 − s·|x|·Th,  s = sgn(ω), c0 = s·(Tv + Tc): linear on each side of x = 0.
    const double s = omega > 0.0 ? 1.0 : -1.0;
    const double c0 = s * (k_visc_ * std::abs(omega) + t_coul);
    const double h = s * k_hydro_ * omega * omega;
    const double rhs = torque + c0;  // = T − T(0)
    if (rhs == 0.0) return r;
    const double slope = rhs > 0.0 ? a - h : a + h;  // slope of the branch that moves T towards `torque`
    if (!(slope > 0.0)) {
      r.saturated = true;  // that branch cannot raise (lower) the torque: x = 0 is the extreme
      return r;
    }
    r.x = rhs / slope;
  }
  return clamped_to_full_displacement(r);
}

HpmDisplacement Hpm::displacement_for_flow(double flow, double dp, double omega) const noexcept {
  HpmDisplacement r;
  const double abs_dp = std::abs(dp);
  const double sgn_dp = dp > 0.0 ? 1.0 : (dp < 0.0 ? -1.0 : 0.0);
  const double leak = sgn_dp * (k_lam_ * abs_dp + k_turb_ * std::sqrt(abs_dp));  // flow at x → 0
  const double rhs = flow - leak;
  if (rhs == 0.0) return r;
  const double dw = d_ * omega;
  if (dw == 0.0) {
    r.saturated = true;
    return r;
  }
  // x·dw + sgn_dp·|x·dw|·|Δp|/B = rhs: on the side where x·dw has the sign of rhs the factor is
  // (1 + sgn_dp·|Δp|/B) (the compressibility term adds to |flow| when it has the sign of Δp).
  const double factor = 1.0 + (rhs > 0.0 ? sgn_dp : -sgn_dp) * abs_dp * inv_bulk_;
  r.x = rhs / (dw * factor);
  return clamped_to_full_displacement(r);
}

void Hpm::torque_shaft(std::span<const double> x, std::span<const double> dp, std::span<const double> omega,
                       std::span<double> out) const noexcept {
  HHV_ASSERT(x.size() == out.size() && dp.size() == out.size() && omega.size() == out.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = evaluate(x[i], dp[i], omega[i]).torque_shaft;
}

void Hpm::flow_from_hpa(std::span<const double> x, std::span<const double> dp, std::span<const double> omega,
                        std::span<double> out) const noexcept {
  HHV_ASSERT(x.size() == out.size() && dp.size() == out.size() && omega.size() == out.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = evaluate(x[i], dp[i], omega[i]).flow_from_hpa;
}

void Hpm::efficiency(std::span<const double> x, std::span<const double> dp, std::span<const double> omega,
                     std::span<double> out) const noexcept {
  HHV_ASSERT(x.size() == out.size() && dp.size() == out.size() && omega.size() == out.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = evaluate(x[i], dp[i], omega[i]).eta;
}

void Hpm::torque_and_flow(std::span<const double> x, std::span<const double> dp, std::span<const double> omega,
                          std::span<double> torque_out, std::span<double> flow_out) const noexcept {
  HHV_ASSERT(x.size() == torque_out.size() && dp.size() == torque_out.size() && omega.size() == torque_out.size() &&
             flow_out.size() == torque_out.size());
  for (std::size_t i = 0; i < torque_out.size(); ++i) {
    const HpmPoint p = evaluate(x[i], dp[i], omega[i]);
    torque_out[i] = p.torque_shaft;
    flow_out[i] = p.flow_from_hpa;
  }
}

void Hpm::displacement_for_torque(std::span<const double> torque, std::span<const double> dp,
                                  std::span<const double> omega, std::span<double> out_x,
                                  std::span<bool> out_saturated) const noexcept {
  HHV_ASSERT(torque.size() == out_x.size() && dp.size() == out_x.size() && omega.size() == out_x.size());
  HHV_ASSERT(out_saturated.empty() || out_saturated.size() == out_x.size());
  for (std::size_t i = 0; i < out_x.size(); ++i) {
    const HpmDisplacement r = displacement_for_torque(torque[i], dp[i], omega[i]);
    out_x[i] = r.x;
    if (!out_saturated.empty()) out_saturated[i] = r.saturated;
  }
}

Table3 Hpm::efficiency_table(HpmEfficiency which, std::vector<double> x_axis, std::vector<double> dp_axis,
                             std::vector<double> speed_axis, Extrapolate policy) const {
  const char* name = which == HpmEfficiency::Overall      ? "hpm_efficiency"
                     : which == HpmEfficiency::Mechanical ? "hpm_mechanical_efficiency"
                                                          : "hpm_volumetric_efficiency";
  std::array<Axis, 3> axes{Axis("displacement_fraction", std::move(x_axis)),
                           Axis("pressure_difference_Pa", std::move(dp_axis)),
                           Axis("speed_rad_per_s", std::move(speed_axis))};
  HHV_THROW_UNLESS(axes[0].lo() >= -1.0 && axes[0].hi() <= 1.0,
                   std::string("table '") + name + "': displacement_fraction axis must lie in [-1, 1]");
  std::vector<double> values;
  values.reserve(axes[0].size() * axes[1].size() * axes[2].size());
  for (double x : axes[0].points()) {
    for (double dp : axes[1].points()) {
      for (double w : axes[2].points()) {
        const HpmPoint p = evaluate(x, dp, w);
        values.push_back(which == HpmEfficiency::Overall      ? p.eta
                         : which == HpmEfficiency::Mechanical ? p.eta_mech
                                                              : p.eta_vol);
      }
    }
  }
  return Table3(name, std::move(axes), std::move(values), policy);
}

Table3 Hpm::efficiency_table(HpmEfficiency which) const {
  std::vector<double> speed = linspace(units::rpm_to_rad_per_s(100.0), params_.speed_max, 24);
  std::vector<double> dp = linspace(units::MPa_to_Pa(1.0), params_.pressure_peak, 45);
  return efficiency_table(which, linspace(0.05, 1.0, 20), std::move(dp), std::move(speed));
}

}  // namespace hhv
