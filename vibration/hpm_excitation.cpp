#include "vibration/hpm_excitation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::vibration {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double wrap(double phi) {  // to [0, 2π)
  double w = std::fmod(phi, 2.0 * kPi);
  return w < 0.0 ? w + 2.0 * kPi : w;
}

double table(const std::vector<std::pair<double, double>>& t, double phi) {
  if (t.empty() || phi <= t.front().first || phi >= t.back().first) return 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (phi <= t[k].first) {
      const auto& [x0, y0] = t[k - 1];
      const auto& [x1, y1] = t[k];
      return x1 > x0 ? y0 + (y1 - y0) * (phi - x0) / (x1 - x0) : y1;
    }
  }
  return 0.0;
}

}  // namespace

HpmExcitationParams HpmExcitationParams::from_hpm(const HpmParams& hpm) {
  HpmExcitationParams p;
  p.displacement = hpm.displacement;
  p.oil_density = hpm.oil_density;
  p.bulk_modulus = hpm.oil_bulk_modulus;
  return p;
}

double HpmExcitationParams::piston_area() const { return 0.25 * kPi * piston_diameter * piston_diameter; }
double HpmExcitationParams::pitch_radius() const {
  return displacement / (2.0 * pistons * piston_area() * std::tan(max_swash_angle));
}
int HpmExcitationParams::samples_per_revolution() const {
  const int n = static_cast<int>(std::lround(2.0 * kPi / step));
  return std::max(pistons, n / pistons * pistons);
}

double HpmExcitationParams::port_a(double phi) const {
  static const std::vector<std::pair<double, double>> kDefault = {
      {4.0 * kDeg, 0.0}, {16.0 * kDeg, 0.05}, {36.0 * kDeg, 1.0}, {156.0 * kDeg, 1.0}, {176.0 * kDeg, 0.0}};
  return table(port_a_timing.empty() ? kDefault : port_a_timing, wrap(phi));
}
double HpmExcitationParams::port_b(double phi) const { return port_a(phi - kPi); }

void HpmExcitationParams::validate() const {
  auto need = [](bool ok, const std::string& what) { HHV_THROW_UNLESS(ok, "HPM excitation: " + what); };
  need(pistons >= 3 && pistons <= 15, "pistons = " + std::to_string(pistons) + " must be in 3..15");
  need(std::isfinite(displacement) && displacement > 0.0, "displacement must be > 0");
  need(std::isfinite(piston_diameter) && piston_diameter > 0.0, "piston diameter must be > 0");
  need(max_swash_angle > 0.0 && max_swash_angle < 30.0 * kDeg, "max swash angle must be in (0, 30) deg");
  need(std::isfinite(dead_volume) && dead_volume > 0.0, "dead volume must be > 0");
  need(std::isfinite(port_area) && port_area > 0.0, "port area must be > 0");
  need(discharge_coefficient > 0.0 && discharge_coefficient <= 1.0, "discharge coefficient must be in (0, 1]");
  need(transition_pressure > 0.0, "transition pressure must be > 0");
  need(oil_density > 0.0 && bulk_modulus > 0.0, "oil density and bulk modulus must be > 0");
  need(step > 0.0 && step <= 1.0 * kDeg, "step must be in (0, 1] deg");
  for (std::size_t k = 0; k < port_a_timing.size(); ++k) {
    const auto& [x, y] = port_a_timing[k];
    need(x >= 0.0 && x <= kPi && y >= 0.0 && y <= 1.0,
         "port timing points must lie in [0, 180] deg with area in [0, 1]");
    need(k == 0 || x >= port_a_timing[k - 1].first, "port timing angles must not decrease");
  }
}

HpmTorque hpm_torque(const HpmExcitationParams& p, const HpmOperatingPoint& op) {
  p.validate();
  HHV_THROW_UNLESS(std::isfinite(op.speed) && op.speed > 0.0, "HPM speed must be > 0");
  HHV_THROW_UNLESS(std::isfinite(op.high_pressure) && std::isfinite(op.low_pressure) && op.low_pressure >= 0.0 &&
                       op.high_pressure > op.low_pressure,
                   "HPM pressures: need 0 <= low < high (high " + format_number(op.high_pressure / 1e6) + " MPa, low " +
                       format_number(op.low_pressure / 1e6) + " MPa)");
  HHV_THROW_UNLESS(op.displacement_fraction > 0.0 && op.displacement_fraction <= 1.0,
                   "HPM displacement fraction " + format_number(op.displacement_fraction) + " must be in (0, 1]");
  const int n = p.samples_per_revolution();
  const double h = 2.0 * kPi / n;
  const double a = p.piston_area(), r = p.pitch_radius();
  const double tan_a = op.displacement_fraction * std::tan(p.max_swash_angle);
  const double v_c0 = p.dead_volume + 2.0 * r * a * std::tan(p.max_swash_angle);
  const double w = op.speed;
  // Port A (shrinking half) is the delivery port of a pump; a motor takes high pressure on the
  // expanding half (port B).
  const bool motor = op.operation == HpmOperation::Motor;
  const double pa = motor ? op.low_pressure : op.high_pressure;
  const double pb = motor ? op.high_pressure : op.low_pressure;
  const double k_orifice = p.discharge_coefficient * p.port_area * std::sqrt(2.0 / p.oil_density);
  auto flow = [&](double ad, double pr, double pd, double& dq) {  // out of the cylinder, and dQ/dp
    const double d = pr - pd, s = std::abs(d) + p.transition_pressure, root = std::sqrt(s);
    dq += k_orifice * ad * (1.0 / root - 0.5 * std::abs(d) / (s * root));
    return k_orifice * ad * d / root;
  };

  HpmTorque out;
  out.pressure.assign(static_cast<std::size_t>(n), 0.0);
  double pr = op.low_pressure;
  for (int rev = 0; rev < 2; ++rev) {
    for (int k = 0; k < n; ++k) {
      if (rev == 1) out.pressure[static_cast<std::size_t>(k)] = pr;
      const double phi = (k + 1) * h;
      const double v = v_c0 - r * a * (1.0 - std::cos(phi)) * tan_a;
      const double ad = p.port_a(phi), bd = p.port_b(phi);
      const double disp = a * r * tan_a * w * std::sin(phi);  // −dV/dt
      const double c = p.bulk_modulus / (w * v);
      const double prev = pr;
      // g(x) = x − prev − h c (disp − Q(x)) = 0, g' = 1 + h c dQ/dx > 0: Newton, bracketed.
      double lo = std::min({prev, pa, pb}) - 1e9, hi = std::max({prev, pa, pb}) + 1e9;
      double x = prev;
      for (int it = 0; it < 60; ++it) {
        double dq = 0.0;
        const double q = flow(ad, x, pa, dq) + flow(bd, x, pb, dq);
        const double g = x - prev - h * c * (disp - q);
        if (g > 0.0)
          hi = x;
        else
          lo = x;
        const double step = g / (1.0 + h * c * dq);
        double next = x - step;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (std::abs(next - x) <= 1e-9 * std::max(1.0, std::abs(x))) {
          x = next;
          break;
        }
        x = next;
      }
      pr = std::max(x, 0.0);  // no tension in the oil: cavitation floor at 0 Pa absolute
    }
  }
  out.shaft_angle.resize(static_cast<std::size_t>(n));
  out.discharge_area_a.resize(static_cast<std::size_t>(n));
  out.discharge_area_b.resize(static_cast<std::size_t>(n));
  out.torque.assign(static_cast<std::size_t>(n), 0.0);
  const int shift = n / p.pistons;
  for (int k = 0; k < n; ++k) {
    const double th = k * h;
    out.shaft_angle[static_cast<std::size_t>(k)] = th;
    out.discharge_area_a[static_cast<std::size_t>(k)] = p.port_a(th);
    out.discharge_area_b[static_cast<std::size_t>(k)] = p.port_b(th);
    double t = 0.0;
    for (int i = 0; i < p.pistons; ++i) {
      const int j = (k + i * shift) % n;  // piston i at φ = θ + 2π i / z
      t -= a * out.pressure[static_cast<std::size_t>(j)] * tan_a * r * std::sin(j * h);  // (4.21)
    }
    out.torque[static_cast<std::size_t>(k)] = t;
  }
  const double ideal = (op.high_pressure - op.low_pressure) * op.displacement_fraction * p.displacement / (2.0 * kPi);
  out.ideal_torque = motor ? ideal : -ideal;
  return out;
}

}  // namespace hhv::vibration
