// Order spectra (vibration/spectrum.hpp): known signals, Parseval, round trip.
#include "vibration/spectrum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace hhv::vibration {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(OrderSpectrum, PureCosineGivesExactlyItsAmplitudeAndPhaseAtItsOrder) {
  const std::size_t n = 720;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 5.0 + 3.0 * std::cos(2.0 * kPi * 4.0 * i / n + 0.7);
  // The period covers 2 revolutions (a four-stroke cycle): harmonic 4 is order 2.
  const OrderSpectrum s = order_spectrum(x, 2.0);
  EXPECT_NEAR(s.mean, 5.0, 1e-12);
  ASSERT_EQ(s.orders.size(), n / 2);
  EXPECT_DOUBLE_EQ(s.orders[3], 2.0);
  EXPECT_NEAR(s.amplitudes[3], 3.0, 1e-12);
  EXPECT_NEAR(s.phases_rad[3], 0.7, 1e-12);
  for (std::size_t k = 0; k < s.amplitudes.size(); ++k) {
    if (k != 3) {
      EXPECT_LT(s.amplitudes[k], 1e-12) << k;
    }
  }
  EXPECT_EQ(s.largest(), 3u);
  EXPECT_NEAR(s.max_harmonic_ratio(), 0.6, 1e-12);
}

TEST(OrderSpectrum, ParsevalHoldsForAnArbitrarySignalIncludingTheNyquistTerm) {
  for (std::size_t n : {256u, 255u}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i)
      x[i] = std::sin(0.37 * i * i) + 0.2 * ((i * 7919) % 13) - 1.0 + (i % 2 ? 0.5 : -0.5);
    double power = 0.0;
    for (double v : x) power += v * v;
    power /= static_cast<double>(n);
    const OrderSpectrum s = order_spectrum(x, 1.0);
    double sum = s.mean * s.mean;
    for (std::size_t k = 0; k < s.amplitudes.size(); ++k) {
      const bool nyquist = n % 2 == 0 && k + 1 == n / 2;
      sum += nyquist ? s.amplitudes[k] * s.amplitudes[k] : 0.5 * s.amplitudes[k] * s.amplitudes[k];
    }
    EXPECT_NEAR(sum, power, 1e-12 * power) << n;
  }
}

// The kinematic torque of z pistons at constant pressure, Σ max(0, sin(θ + 2πi/z)): for odd z only
// orders 2z·j survive, mean z/π, and the 2z-th harmonic is 2/(4z² − 1) of the mean (0.619 % for
// z = 9), from the Fourier series of a half-wave rectified sine.
TEST(OrderSpectrum, RectifiedSineOfNinePistonsHasItsClosedFormRipple) {
  const int z = 9;
  const std::size_t n = 9 * 4000;
  std::vector<double> x(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    for (int i = 0; i < z; ++i) x[k] += std::max(0.0, std::sin(2.0 * kPi * k / n + 2.0 * kPi * i / z));
  const OrderSpectrum s = order_spectrum(x, 1.0);
  // Sampling aliases the 1/k² tail of the rectified sine back onto the low orders: 1e-5 relative.
  EXPECT_NEAR(s.mean, z / kPi, 1e-5 * z / kPi);
  EXPECT_DOUBLE_EQ(s.orders[s.largest()], 18.0);
  EXPECT_NEAR(s.max_harmonic_ratio(), 2.0 / (4.0 * z * z - 1.0), 1e-5 * 2.0 / (4.0 * z * z - 1.0));
  for (std::size_t k = 0; k < 60; ++k) {
    if ((k + 1) % 18 != 0) {
      EXPECT_LT(s.amplitudes[k], 1e-9 * s.mean) << "order " << k + 1;
    }
  }
}

TEST(OrderSpectrum, SynthesizeInvertsTheSpectrum) {
  const std::size_t n = 100;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 1.0 + std::cos(2.0 * kPi * i / n) - 0.25 * std::sin(2.0 * kPi * 7 * i / n);
  const OrderSpectrum s = order_spectrum(x, 1.0);
  const std::vector<double> y = synthesize(s.mean, s.coefficients, n);
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(y[i], x[i], 1e-12);
}

TEST(OrderSpectrum, RejectsTooFewSamples) {
  const std::vector<double> one{1.0};
  EXPECT_THROW(order_spectrum(one, 1.0), InputError);
  const std::vector<double> two{1.0, 2.0};
  EXPECT_THROW(order_spectrum(two, 0.0), InputError);
}

}  // namespace
}  // namespace hhv::vibration
