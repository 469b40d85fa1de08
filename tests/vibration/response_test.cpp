// Periodic response (vibration/response.hpp) against single-harmonic closed forms.
#include "vibration/response.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "core/error.hpp"
#include "vibration/modal.hpp"

namespace hhv::vibration {
namespace {

Network spring_mass(double j, double k, double c) {
  return parse_network("name = \"sdof\"\n[[inertia]]\nname = \"m\"\ninertia_kg_m2 = " + std::to_string(j) +
                           "\n[[shaft]]\nname = \"s\"\nfrom = \"ground\"\nto = \"m\"\nstiffness_Nm_per_rad = " +
                           std::to_string(k) + "\ndamping_Nms_per_rad = " + std::to_string(c) + "\n",
                       "sdof");
}

TEST(PeriodicResponse, OneHarmonicGivesTheReceptanceTimesTheAmplitude) {
  const System s = assemble(spring_mass(2.0, 800.0, 3.0));
  const double w = 15.0;  // rad/s, below √(k/J) = 20
  const std::vector<std::complex<double>> c = {std::polar(4.0, 0.3)};
  const auto a = periodic_response_amplitude(s, 0, w, c, 256);
  const std::complex<double> h = 1.0 / std::complex<double>(800.0 - w * w * 2.0, w * 3.0);
  EXPECT_NEAR(a[0], 4.0 * std::abs(h), 1e-3 * 4.0 * std::abs(h));  // peak sampled on 256 points
}

// Half peak-to-peak of the summed harmonics, not the sum of their amplitudes: phases matter.
// cos t + cos 2t spans −1.125 .. 2; the quadrature case is checked against a brute-force evaluation
// of Σ Re(H(kω) c_k e^{ikωt}) on a fine time grid.
TEST(PeriodicResponse, PhasesMatterHalfPeakToPeakNotTheSum) {
  const double j = 1.0, k = 50.0, c = 0.4;
  const System s = assemble(spring_mass(j, k, c));
  const double a1 = periodic_response_amplitude(assemble(spring_mass(1.0, 1.0e6, 0.0)), 0, 1.0,
                                                std::vector<std::complex<double>>{1.0, 1.0}, 4096)[0];
  EXPECT_NEAR(a1 * 1e6, (2.0 + 1.125) / 2.0, 1e-3);
  const std::vector<std::complex<double>> q = {1.0, std::complex<double>(0.0, 1.0), 0.3};
  const double w = 3.0;
  const double a2 = periodic_response_amplitude(s, 0, w, q, 4096)[0];
  double lo = 1e300, hi = -1e300;
  for (int n = 0; n < 20000; ++n) {
    const double t = n * (2.0 * 3.14159265358979323846 / w) / 20000;
    double x = 0.0;
    for (std::size_t h = 0; h < q.size(); ++h) {
      const double wh = w * static_cast<double>(h + 1);
      const std::complex<double> H = 1.0 / std::complex<double>(k - wh * wh * j, wh * c);
      x += std::real(H * q[h] * std::exp(std::complex<double>(0.0, wh * t)));
    }
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_NEAR(a2, 0.5 * (hi - lo), 1e-3 * a2);
}

TEST(PeriodicResponse, GeometricGridIsLogSpaced) {
  const auto g = geometric_grid(10.0, 1000.0, 3);
  EXPECT_DOUBLE_EQ(g[0], 10.0);
  EXPECT_NEAR(g[1], 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(g[2], 1000.0);
  EXPECT_THROW(geometric_grid(0.0, 1.0, 3), InputError);
}

}  // namespace
}  // namespace hhv::vibration
