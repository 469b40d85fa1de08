#include "vibration/response.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "vibration/modal.hpp"
#include "vibration/spectrum.hpp"

namespace hhv::vibration {

std::vector<double> periodic_response_amplitude(const System& sys, int input, double fundamental,
                                                std::span<const std::complex<double>> c, std::size_t samples) {
  HHV_THROW_UNLESS(std::isfinite(fundamental) && fundamental > 0.0, "response: fundamental frequency must be > 0");
  HHV_THROW_UNLESS(!c.empty(), "response: no harmonic given");
  if (samples == 0) samples = std::max<std::size_t>(64, 8 * c.size());
  HHV_THROW_UNLESS(samples >= 2 * c.size() + 2, "response: too few samples for the harmonics");
  std::vector<double> w(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) w[k] = fundamental * static_cast<double>(k + 1);
  const Eigen::MatrixXcd H = frf(sys, input, w);
  std::vector<double> amp(static_cast<std::size_t>(sys.size()));
  std::vector<std::complex<double>> r(c.size());
  for (int d = 0; d < sys.size(); ++d) {
    for (std::size_t k = 0; k < c.size(); ++k) r[k] = H(d, static_cast<Eigen::Index>(k)) * c[k];
    const std::vector<double> x = synthesize(0.0, r, samples);
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    amp[static_cast<std::size_t>(d)] = 0.5 * (*hi - *lo);
  }
  return amp;
}

std::vector<double> geometric_grid(double lo, double hi, int n) {
  HHV_THROW_UNLESS(n >= 2 && std::isfinite(lo) && std::isfinite(hi) && lo > 0.0 && hi > lo,
                   "grid: need at least 2 points and 0 < min < max");
  std::vector<double> g(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) g[static_cast<std::size_t>(k)] = lo * std::pow(hi / lo, static_cast<double>(k) / (n - 1));
  g.back() = hi;
  return g;
}

}  // namespace hhv::vibration
