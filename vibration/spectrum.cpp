#include "vibration/spectrum.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace hhv::vibration {

double OrderSpectrum::max_harmonic_ratio() const {
  if (amplitudes.empty()) return 0.0;
  const double a = *std::max_element(amplitudes.begin(), amplitudes.end());
  if (mean == 0.0) return std::numeric_limits<double>::infinity();
  return a / std::abs(mean);
}

std::size_t OrderSpectrum::largest() const {
  return static_cast<std::size_t>(std::max_element(amplitudes.begin(), amplitudes.end()) - amplitudes.begin());
}

OrderSpectrum order_spectrum(std::span<const double> x, double revolutions_per_period) {
  const std::size_t n = x.size();
  HHV_THROW_UNLESS(n >= 2, "order spectrum: need at least 2 samples per period");
  HHV_THROW_UNLESS(std::isfinite(revolutions_per_period) && revolutions_per_period > 0.0,
                   "order spectrum: revolutions per period must be > 0");
  std::vector<double> in(x.begin(), x.end());
  std::vector<fftw_complex> out(n / 2 + 1);
  // FFTW's planner is not thread-safe; plans are made under a lock (FFTW_ESTIMATE: no timing runs,
  // so the result does not depend on the machine's planning).
  fftw_plan plan;
#pragma omp critical(hhv_fftw_planner)
  plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), in.data(), out.data(), FFTW_ESTIMATE);
  fftw_execute(plan);
#pragma omp critical(hhv_fftw_planner)
  fftw_destroy_plan(plan);

  OrderSpectrum s;
  const double dn = static_cast<double>(n);
  s.mean = out[0][0] / dn;
  for (std::size_t k = 1; k <= n / 2; ++k) {
    const bool nyquist = (n % 2 == 0) && k == n / 2;
    const std::complex<double> X(out[k][0], out[k][1]);
    const std::complex<double> c = X * ((nyquist ? 1.0 : 2.0) / dn);
    s.orders.push_back(static_cast<double>(k) / revolutions_per_period);
    s.amplitudes.push_back(std::abs(c));
    s.phases_rad.push_back(std::arg(c));
    s.coefficients.push_back(c);
  }
  return s;
}

double lowest_order(const OrderSpectrum& sp, double relative_threshold) {
  if (sp.amplitudes.empty()) return 0.0;
  const double top = sp.amplitudes[sp.largest()];
  for (std::size_t k = 0; k < sp.amplitudes.size(); ++k) {
    if (sp.amplitudes[k] >= relative_threshold * top && top > 0.0) return sp.orders[k];
  }
  return 0.0;
}

std::vector<double> synthesize(double mean, std::span<const std::complex<double>> c, std::size_t samples) {
  HHV_THROW_UNLESS(samples >= 2, "synthesize: need at least 2 samples");
  std::vector<fftw_complex> in(samples / 2 + 1);
  for (auto& v : in) v[0] = v[1] = 0.0;
  in[0][0] = mean;
  // Only k < N/2 round-trips through a real signal without aliasing onto the Nyquist bin.
  const std::size_t kmax = std::min(c.size(), (samples - 1) / 2);
  for (std::size_t k = 1; k <= kmax; ++k) {
    in[k][0] = 0.5 * c[k - 1].real();
    in[k][1] = 0.5 * c[k - 1].imag();
  }
  std::vector<double> out(samples);
  fftw_plan plan;
#pragma omp critical(hhv_fftw_planner)
  plan = fftw_plan_dft_c2r_1d(static_cast<int>(samples), in.data(), out.data(), FFTW_ESTIMATE);
  fftw_execute(plan);
#pragma omp critical(hhv_fftw_planner)
  fftw_destroy_plan(plan);
  return out;
}

}  // namespace hhv::vibration
