// Order spectra of periodic signals by FFT (FFTW), thesis §4.2.3 / Fig. 4.5.
//
// A signal sampled uniformly over exactly one period, x_n = x(n T / N), n = 0..N−1, is written as
//     x(t) = a_0 + Σ_k a_k cos(2π k t / T + φ_k),
// with a_0 = X_0 / N, a_k = 2 |X_k| / N (and a_{N/2} = |X_{N/2}| / N) from the real DFT X_k
// (fftw_plan_dft_r2c_1d). Harmonic k of a period covering `revolutions_per_period` shaft
// revolutions has order k / revolutions_per_period (per revolution): a four-stroke engine's cycle is
// 2 revolutions, so its harmonics are orders 0.5, 1, 1.5, ...; the HPM's period is one revolution.
// At shaft speed n (rpm) order q is excited at q·n/60 Hz.
//
// The decomposition is exact for the sampled signal (Parseval: mean(x²) = a_0² + Σ a_k²/2, with
// the Nyquist term counted once, tested in tests/vibration/spectrum_test.cpp).
#pragma once

#include <complex>
#include <span>
#include <vector>

namespace hhv::vibration {

struct OrderSpectrum {
  double mean = 0.0;                               // a_0, in the signal's unit
  std::vector<double> orders;                      // k / revolutions_per_period, k = 1..N/2
  std::vector<double> amplitudes;                  // a_k ≥ 0, same unit as the signal
  std::vector<double> phases_rad;                  // φ_k
  std::vector<std::complex<double>> coefficients;  // a_k e^{iφ_k} (the complex amplitude)

  /// max_k a_k / |a_0| (k ≥ 1); +inf if the mean is 0.
  double max_harmonic_ratio() const;
  /// Index (into orders) of the largest harmonic.
  std::size_t largest() const;
};

/// FFT of one period of a real signal. @throws InputError if fewer than 2 samples or
/// revolutions_per_period ≤ 0.
OrderSpectrum order_spectrum(std::span<const double> one_period, double revolutions_per_period);

/// The lowest order whose amplitude is at least `relative_threshold` of the largest (orders below
/// cancel between cylinders or pistons), or 0 if there is none.
double lowest_order(const OrderSpectrum& spectrum, double relative_threshold = 1e-3);

/// Inverse of order_spectrum for a truncated or modified set of complex amplitudes: N samples of
/// a_0 + Σ_k Re(c_k e^{i 2π k n / N}), k = 1..c.size() (c_k beyond N/2 − 1 are ignored).
std::vector<double> synthesize(double mean, std::span<const std::complex<double>> coefficients, std::size_t samples);

}  // namespace hhv::vibration
