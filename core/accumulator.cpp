// HPA gas model (eq (2.16)), LPA pressure model and their validation; see core/accumulator.hpp.
#include "core/accumulator.hpp"

#include <array>
#include <charconv>
#include <string>

#include "core/error.hpp"
#include "core/range.hpp"

namespace hhv {
void AccumulatorParams::validate() const {
  using units::kMPa;
  using units::Pa_to_MPa;
  require_in_range("hpa.pressure_min_MPa", pressure_min, Range::closed(0.5, 100.0), kMPa);
  require_in_range("hpa.gas_volume_L", gas_volume, Range::closed(0.1, 10000.0), units::kLitre);
  require_in_range("hpa.pressure_max_MPa", pressure_max, Range::closed(0.5, 100.0), kMPa);
  require_parameter(pressure_max > pressure_min, "hpa.pressure_max_MPa", Pa_to_MPa(pressure_max),
                    "> hpa.pressure_min_MPa = " + format_number(Pa_to_MPa(pressure_min)));
  // Eq (2.16) divides by k − 1; 1.67 is a monatomic gas's adiabatic index, the largest possible.
  require_in_range("hpa.polytropic_index", polytropic_index, Range::open_closed(1.0, 1.67));
  if (!(pressure_initial >= pressure_min && pressure_initial <= pressure_max)) {
    throw ParameterError("hpa.pressure_initial_MPa",
                         "hpa.pressure_initial_MPa = " + format_number(Pa_to_MPa(pressure_initial), 12) +
                             " must lie in [" + format_number(Pa_to_MPa(pressure_min)) + ", " +
                             format_number(Pa_to_MPa(pressure_max)) + "] (hpa.pressure_min_MPa, hpa.pressure_max_MPa)");
  }
}

Accumulator::Accumulator(const AccumulatorParams& params) : params_(params) {
  params_.validate();
  p0_ = params_.pressure_min;
  v0_ = params_.gas_volume;
  k_ = params_.polytropic_index;
  inv_k_ = 1.0 / k_;
  exp_e_ = (k_ - 1.0) / k_;
  e_scale_ = p0_ * v0_ / (k_ - 1.0);
}

// ∫P dV_oil from V_gas to V_gas(1 − u) of P·V_gas^k = const is P·V_gas/(k − 1)·[(1 − u)^(1−k) − 1].
double Accumulator::mean_pressure(double p, double dv_in) const noexcept {
  if (dv_in == 0.0) return p;
  const double u = dv_in / gas_volume(p);
  if (!(u < 1.0)) return std::numeric_limits<double>::infinity();
  return p * std::expm1(-(k_ - 1.0) * std::log1p(-u)) / ((k_ - 1.0) * u);
}

void Accumulator::pressure_after_oil_flow(std::span<const double> p, std::span<const double> dv_in,
                                          std::span<double> out) const noexcept {
  HHV_ASSERT(p.size() == out.size() && dv_in.size() == out.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = pressure_after_oil_flow(p[i], dv_in[i]);
}

void Accumulator::energy(std::span<const double> p, std::span<double> out) const noexcept {
  HHV_ASSERT(p.size() == out.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = energy(p[i]);
}

void Accumulator::oil_volume(std::span<const double> p, std::span<double> out) const noexcept {
  HHV_ASSERT(p.size() == out.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = oil_volume(p[i]);
}

void Accumulator::pressure_from_oil_volume(std::span<const double> v_oil, std::span<double> out) const noexcept {
  HHV_ASSERT(v_oil.size() == out.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = pressure_from_oil_volume(v_oil[i]);
}

void LpaParams::validate() const {
  require_in_range("lpa.pressure_precharge_MPa", pressure_precharge, Range::open_closed(0.0, 20.0), units::kMPa);
  require_in_range("lpa.gas_volume_L", gas_volume, Range::closed(0.1, 10000.0), units::kLitre);
  require_in_range("lpa.polytropic_index", polytropic_index, Range::closed(1.0, 1.67));
}

LowPressureAccumulator::LowPressureAccumulator(const LpaParams& params) : params_(params) { params_.validate(); }

// The LPA gas V_L = V_L0 + V_oil,HPA grows by dv: ∫P_L dV_L = P_L·V_L/(k − 1)·[1 − (1 + w)^(1−k)],
// w = dv/V_L (P_L·V_L·ln(1 + w) for k = 1).
double LowPressureAccumulator::mean_pressure(double hpa_oil_volume, double dv) const noexcept {
  const double p = pressure(hpa_oil_volume);
  if (dv == 0.0 || params_.model == LpaModel::Constant) return p;
  const double w = dv / (params_.gas_volume + hpa_oil_volume);
  if (!(w > -1.0)) return std::numeric_limits<double>::infinity();
  const double km1 = params_.polytropic_index - 1.0, l = std::log1p(w);
  return km1 == 0.0 ? p * l / w : -p * std::expm1(-km1 * l) / (km1 * w);
}

void validate_accumulator_pair(const AccumulatorParams& hpa, const LpaParams& lpa) {
  hpa.validate();
  lpa.validate();
  // The LPA pressure is highest when the HPA holds least oil, i.e. at P0: that is P_L0.
  require_parameter(lpa.pressure_precharge < hpa.pressure_min, "lpa.pressure_precharge_MPa",
                    units::Pa_to_MPa(lpa.pressure_precharge),
                    "< hpa.pressure_min_MPa = " + format_number(units::Pa_to_MPa(hpa.pressure_min)));
}

void pressure_difference(const Accumulator& hpa, const LowPressureAccumulator& lpa, std::span<const double> p_hpa,
                         std::span<double> out) noexcept {
  HHV_ASSERT(p_hpa.size() == out.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = pressure_difference(hpa, lpa, p_hpa[i]);
}

}  // namespace hhv
