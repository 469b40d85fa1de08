#include "vibration/speed_response.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/range.hpp"
#include "vibration/response.hpp"

namespace hhv::vibration {
namespace {

constexpr double kRadPerSToRpm = 30.0 / std::numbers::pi;

void check(const SpeedSweepOptions& o, const SpeedRange& range, double max_order) {
  require_in_range("points", o.points, Range::closed(2.0, 100000.0));
  require_in_range("speed_min_rpm", range.min_rpm, Range::above(0.0));
  require_parameter(std::isfinite(range.max_rpm) && range.max_rpm > range.min_rpm, "speed_max_rpm", range.max_rpm,
                    "> speed_min_rpm = " + format_number(range.min_rpm));
  require_in_range("max_order", max_order, Range::above(0.0));
}

// Writes the amplitude of every DOF d at one source speed to amplitude_out[d * stride]; returns the
// excitation's largest harmonic ratio there.
double respond_at(const System& sys, int input, const VehicleConfig& v, ExcitationSource source,
                  const ExcitationOptions& excitation, double max_order, double rpm, double* amplitude_out,
                  std::size_t stride) {
  const ExcitationSignal sig = compute_excitation(source, rpm, v, excitation);
  const auto& sp = sig.spectrum;
  std::vector<std::complex<double>> c;
  for (std::size_t h = 0; h < sp.orders.size() && sp.orders[h] <= max_order + 1e-9; ++h)
    c.push_back(sp.coefficients[h] / std::abs(sp.mean));  // 1 N·m mean torque
  const double fundamental = rpm / kRadPerSToRpm / sig.revolutions_per_period;
  const std::vector<double> a = periodic_response_amplitude(sys, input, fundamental, c);
  for (std::size_t d = 0; d < a.size(); ++d) amplitude_out[d * stride] = a[d];
  return sp.max_harmonic_ratio();
}

}  // namespace

std::size_t SpeedResponse::peak_index(std::size_t dof) const {
  std::size_t best = 0;
  for (std::size_t k = 1; k < speeds(); ++k)
    if (amplitude_at(dof, k) > amplitude_at(dof, best)) best = k;
  return best;
}

SpeedRange default_speed_range(const System& sys, ExcitationSource source, const VehicleConfig& v) {
  const int input = sys.dof_of(source_name(source));
  const Eigen::VectorXd ratio = speed_ratios(sys, input);  // ω_dof / ω_source
  int engine_dof = -1;
  for (int d = 0; d < sys.size(); ++d)
    for (const auto& m : sys.members[static_cast<std::size_t>(d)])
      if (m == "engine") engine_dof = d;
  SpeedRange r;
  if (source == ExcitationSource::Engine || engine_dof >= 0) {
    const double s = source == ExcitationSource::Engine ? 1.0 : 1.0 / ratio(engine_dof);
    r.min_rpm = v.engine.idle_speed * kRadPerSToRpm * s;
    r.max_rpm = v.engine.max_speed * kRadPerSToRpm * s;
    if (source == ExcitationSource::Hpm) r.max_rpm = std::min(r.max_rpm, v.hpm.speed_max * kRadPerSToRpm);
    if (r.max_rpm <= r.min_rpm) r.max_rpm = 1.01 * r.min_rpm;
  } else {
    r.min_rpm = 10.0;
    r.max_rpm = v.hpm.speed_max * kRadPerSToRpm;
  }
  return r;
}

SpeedResponse speed_response(const Network& n, const System& sys, const VehicleConfig& v, const SpeedSweepOptions& o) {
  const int input = sys.dof_of(source_name(o.source));
  const Eigen::VectorXd ratio = speed_ratios(sys, input);
  const SpeedRange defaults = default_speed_range(sys, o.source, v);
  SpeedResponse r;
  r.range.min_rpm = o.speed_min_rpm.value_or(defaults.min_rpm);
  r.range.max_rpm = o.speed_max_rpm.value_or(defaults.max_rpm);
  r.max_order = o.max_order.value_or(default_max_order(o.source));
  check(o, r.range, r.max_order);
  r.speeds_rpm = geometric_grid(r.range.min_rpm, r.range.max_rpm, o.points);

  ExcitationOptions excitation = o.excitation;
  if (!excitation.hpm_step) excitation.hpm_step = o.hpm_step;
  const std::size_t nd = static_cast<std::size_t>(sys.size()), ns = r.speeds_rpm.size();
  r.amplitude.assign(nd * ns, 0.0);
  r.excitation_max_harmonic_ratio.assign(ns, 0.0);
  // The first failing speed's error is reported, whatever the thread that met it.
  int failed_at = std::numeric_limits<int>::max();
  std::string error;
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < static_cast<int>(ns); ++k) {
    const std::size_t ks = static_cast<std::size_t>(k);
    try {
      r.excitation_max_harmonic_ratio[ks] =
          respond_at(sys, input, v, o.source, excitation, r.max_order, r.speeds_rpm[ks], r.amplitude.data() + ks, ns);
    } catch (const InputError& e) {
#pragma omp critical(hhv_speed_response_error)
      if (k < failed_at) {
        failed_at = k;
        error = e.what();
      }
    }
  }
  if (!error.empty()) throw InputError(error);

  r.vehicle_speed_km_per_h.assign(ns, 0.0);
  const int vdof = n.vehicle_node.empty() ? -1 : sys.dof_of(n.vehicle_node);
  const Inertia* vin = n.find_inertia(n.vehicle_node);
  if (vdof >= 0 && vin != nullptr && vin->radius)
    for (std::size_t k = 0; k < ns; ++k)
      r.vehicle_speed_km_per_h[k] = r.speeds_rpm[k] / kRadPerSToRpm * ratio(vdof) * *vin->radius * 3.6;
  return r;
}

}  // namespace hhv::vibration
