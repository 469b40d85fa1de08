// Steady periodic response of a torsional system to a periodic excitation torque (thesis §4.5.3,
// Fig. 4.16: response to the engine and HPM torques normalized to 1 N·m mean torque).
//
// A periodic torque at DOF `input`, T(t) = a_0 + Σ_k Re(c_k e^{i k Ω t}) (an OrderSpectrum's
// complex amplitudes, Ω = 2π / period), drives each DOF d at steady state as
//     θ_d(t) = Σ_k Re(H_d,input(k Ω) c_k e^{i k Ω t})            (H from frf(), eq 4.22 with C)
// around the mean motion (the mean torque only accelerates the free driveline as a rigid body, so
// a_0 is left out). The amplitude reported is half the peak-to-peak of θ_d over one period, from
// the synthesized signal (spectrum.hpp), not the sum of the harmonic amplitudes: phases matter.
#pragma once

#include <complex>
#include <span>
#include <vector>

#include "vibration/network.hpp"

namespace hhv::vibration {

/// Half peak-to-peak amplitude (rad, each DOF in its own coordinate) of the steady response to the
/// torque harmonics `coefficients` (N·m; k = 1..size at k·fundamental rad/s) applied at `input`.
/// `samples` points per period are used for the peak-to-peak (≥ 4 × harmonics). @throws InputError.
std::vector<double> periodic_response_amplitude(const System& system, int input, double fundamental_rad_s,
                                                std::span<const std::complex<double>> coefficients,
                                                std::size_t samples = 0);

/// Evenly spaced on a log scale from lo to hi (n ≥ 2 points, 0 < lo < hi). @throws InputError.
std::vector<double> geometric_grid(double lo, double hi, int n);

}  // namespace hhv::vibration
