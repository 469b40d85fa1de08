// Modal analysis and frequency response of an assembled torsional system (thesis §4.3–4.4).
//
// Undamped modes: the generalized symmetric eigenproblem K φ = ω² J φ (eq 4.22 with C = 0), solved
// with Eigen's GeneralizedSelfAdjointEigenSolver; shapes come mass-normalized (Φᵀ J Φ = I). A mode
// is rigid-body when ω² ≤ rigid_tolerance · max ω² (a free-free part has exactly one); its
// frequency is reported as exactly 0. Shapes "for plotting" (Fig. 4.7–4.13) are each scaled so the
// largest |component| is 1 and that component is positive.
//
// Damped modes: the state-space form ẋ = A x with x = [θ; θ̇],
//     A = [ 0  I ; −J⁻¹K  −J⁻¹C ],
// whose eigenvalues λ = −ζ ω_n ± i ω_n √(1 − ζ²) give damped frequencies |Im λ|/2π and damping
// ratios ζ = −Re λ / |λ|.
//
// FRF: H(ω) = (K − ω² J + i ω C)⁻¹ (receptance, rad/(N·m)); column `input` is the response of every
// DOF to a unit harmonic torque at that DOF (Fig. 4.14–4.15). Frequencies are solved in parallel
// (OpenMP) and independently, so the result does not depend on the thread count.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "vibration/network.hpp"

namespace hhv::vibration {

struct ModalResult {
  Eigen::VectorXd omega_squared;   // rad²/s², ascending
  Eigen::VectorXd frequencies_Hz;  // √ω²/2π, rigid-body modes exactly 0
  std::vector<bool> rigid;         // per mode
  int rigid_modes = 0;
  Eigen::MatrixXd shapes;       // mass-normalized, one column per mode
  Eigen::MatrixXd plot_shapes;  // max |component| = 1 per column, that component > 0
};

struct ModalOptions {
  double rigid_tolerance = 1e-9;  // relative to the largest ω²
};

/// Undamped modal analysis. @throws InputError if J is not positive definite.
ModalResult modal_analysis(const System& system, const ModalOptions& options = {});

struct DampedMode {
  std::complex<double> eigenvalue;    // 1/s
  double frequency_Hz = 0.0;          // damped, |Im λ| / 2π
  double natural_frequency_Hz = 0.0;  // |λ| / 2π
  double damping_ratio = 0.0;         // −Re λ / |λ| (0 for rigid-body modes)
  Eigen::VectorXcd shape;             // displacement part of the eigenvector, max |·| = 1
  bool rigid = false;                 // rigid-body mode (λ = 0, listed once)
  bool overdamped = false;            // real λ ≠ 0 (each of the pair is listed)
};

/// Damped modes from the state-space eigenproblem, one per conjugate pair (Im λ ≥ 0), sorted by
/// |λ|. Rigid-body modes appear once with λ = 0; overdamped pairs as two real modes.
std::vector<DampedMode> damped_modes(const System& system);

/// Natural frequencies |λ|/2π of the damped system (rigid-body modes as 0, overdamped pairs left
/// out), ascending. These are the frequencies the thesis reports: with Table 4.4 they reproduce its
/// 14.2 and 193.6 Hz (hybrid) and 12.8 and 15 Hz (HPM driving), where the undamped ones are
/// 14.0, 195.7, 11.9 and 16.0 Hz (the HPM mode has ζ ≈ 0.4 from C_h = 10 N·m·s/rad).
std::vector<double> damped_natural_frequencies_Hz(const System& system);

/// Receptances at angular frequencies `omega` (rad/s) for a unit torque at DOF `input`:
/// result(dof, k) = H_dof,input(omega[k]). Parallel over frequencies; deterministic.
Eigen::MatrixXcd frf(const System& system, int input, const std::vector<double>& omega);

/// The same FRF as the modal sum of the undamped modes (rigid terms −φφᵀ/ω²); valid for C = 0 or
/// as an approximation for light damping. Used to cross-check frf().
Eigen::MatrixXcd frf_modal_sum(const System& system, int input, const std::vector<double>& omega);

/// Index of the resonance peak of a receptance magnitude |H| sampled over ascending frequencies: the
/// largest interior local maximum (the first on ties), because a free-free driveline's receptance
/// grows as 1/ω² towards 0 Hz (rigid-body term), which is not a resonance. Without an interior
/// maximum, the index of the largest value. `magnitude` must not be empty.
Eigen::Index resonance_peak(const Eigen::VectorXd& magnitude);

/// Evenly spaced frequencies f0..f1 (Hz, n points) as angular frequencies (rad/s).
std::vector<double> frequency_grid_rad(double f0_Hz, double f1_Hz, int n);

}  // namespace hhv::vibration
