#include "vibration/modal.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace hhv::vibration {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

void normalize_plot(Eigen::MatrixXd& shapes) {
  for (int m = 0; m < shapes.cols(); ++m) {
    Eigen::Index at = 0;
    shapes.col(m).cwiseAbs().maxCoeff(&at);
    const double v = shapes(at, m);
    if (v != 0.0) shapes.col(m) /= v;
  }
}

}  // namespace

ModalResult modal_analysis(const System& sys, const ModalOptions& options) {
  const int n = sys.size();
  if (n == 0) throw InputError("modal analysis: the system has no degree of freedom");
  Eigen::LLT<Eigen::MatrixXd> llt(sys.J);
  if (llt.info() != Eigen::Success) throw InputError("modal analysis: the inertia matrix is not positive definite");
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(sys.K, sys.J,
                                                                   Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (solver.info() != Eigen::Success) throw InputError("modal analysis: the eigensolver did not converge");
  ModalResult r;
  r.omega_squared = solver.eigenvalues();
  r.shapes = solver.eigenvectors();
  const double max_w2 = std::max(r.omega_squared.cwiseAbs().maxCoeff(), 1e-300);
  r.frequencies_Hz.resize(n);
  r.rigid.assign(n, false);
  for (int m = 0; m < n; ++m) {
    const double w2 = r.omega_squared(m);
    if (std::abs(w2) <= options.rigid_tolerance * max_w2 || n == 1) {
      r.rigid[m] = true;
      ++r.rigid_modes;
      r.omega_squared(m) = 0.0;
      r.frequencies_Hz(m) = 0.0;
    } else {
      r.frequencies_Hz(m) = std::sqrt(std::max(w2, 0.0)) / kTwoPi;
    }
  }
  // A single DOF with a grounded spring is not rigid.
  if (n == 1 && sys.K(0, 0) > 0.0) {
    r.rigid[0] = false;
    r.rigid_modes = 0;
    r.omega_squared(0) = sys.K(0, 0) / sys.J(0, 0);
    r.frequencies_Hz(0) = std::sqrt(r.omega_squared(0)) / kTwoPi;
  }
  // Deterministic sign: largest component positive (Eigen's sign is arbitrary).
  for (int m = 0; m < n; ++m) {
    Eigen::Index at = 0;
    r.shapes.col(m).cwiseAbs().maxCoeff(&at);
    if (r.shapes(at, m) < 0.0) r.shapes.col(m) *= -1.0;
  }
  r.plot_shapes = r.shapes;
  normalize_plot(r.plot_shapes);
  return r;
}

std::vector<DampedMode> damped_modes(const System& sys) {
  const int n = sys.size();
  const Eigen::MatrixXd Jinv = sys.J.inverse();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -Jinv * sys.K;
  A.bottomRightCorner(n, n) = -Jinv * sys.C;
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, true);
  if (es.info() != Eigen::Success) throw InputError("damped modes: the eigensolver did not converge");
  const Eigen::VectorXcd lambda = es.eigenvalues();
  const double scale = std::max(lambda.cwiseAbs().maxCoeff(), 1.0);
  std::vector<DampedMode> modes;
  int rigid_seen = 0;
  for (int k = 0; k < 2 * n; ++k) {
    const std::complex<double> l = lambda(k);
    const double mag = std::abs(l);
    const bool rigid = mag <= 1e-6 * scale;
    // A rigid-body mode is a double zero eigenvalue (θ and θ̇ of the free rotation): keep one.
    if (rigid && (rigid_seen++ % 2) == 1) continue;
    if (!rigid && l.imag() < -1e-9 * scale) continue;  // keep one of each conjugate pair
    DampedMode m;
    m.eigenvalue = rigid ? std::complex<double>(0.0, 0.0) : l;
    m.rigid = rigid;
    m.overdamped = !rigid && std::abs(l.imag()) <= 1e-9 * scale;
    m.frequency_Hz = rigid ? 0.0 : std::abs(l.imag()) / kTwoPi;
    m.natural_frequency_Hz = rigid ? 0.0 : mag / kTwoPi;
    m.damping_ratio = rigid ? 0.0 : -l.real() / mag;
    m.shape = es.eigenvectors().col(k).head(n);
    Eigen::Index at = 0;
    m.shape.cwiseAbs().maxCoeff(&at);
    if (std::abs(m.shape(at)) > 0.0) m.shape /= m.shape(at);
    modes.push_back(std::move(m));
  }
  // Real eigenvalues of an overdamped pair are two distinct first-order modes: both are kept.
  std::stable_sort(modes.begin(), modes.end(), [](const DampedMode& a, const DampedMode& b) {
    return std::abs(a.eigenvalue) < std::abs(b.eigenvalue);
  });
  return modes;
}

Eigen::MatrixXcd frf(const System& sys, int input, const std::vector<double>& omega) {
  const int n = sys.size();
  if (input < 0 || input >= n) throw InputError("frf: excitation DOF out of range");
  const int nf = static_cast<int>(omega.size());
  Eigen::MatrixXcd H(n, nf);
  const Eigen::MatrixXcd Kc = sys.K.cast<std::complex<double>>();
  const Eigen::MatrixXcd Jc = sys.J.cast<std::complex<double>>();
  const Eigen::MatrixXcd Cc = sys.C.cast<std::complex<double>>();
  Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(n);
  rhs(input) = 1.0;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nf; ++k) {
    const double w = omega[static_cast<std::size_t>(k)];
    const Eigen::MatrixXcd D = Kc - (w * w) * Jc + std::complex<double>(0.0, w) * Cc;
    H.col(k) = D.fullPivLu().solve(rhs);
  }
  return H;
}

Eigen::MatrixXcd frf_modal_sum(const System& sys, int input, const std::vector<double>& omega) {
  const ModalResult m = modal_analysis(sys);
  const int n = sys.size();
  Eigen::MatrixXcd H = Eigen::MatrixXcd::Zero(n, static_cast<Eigen::Index>(omega.size()));
  for (std::size_t k = 0; k < omega.size(); ++k) {
    const double w2 = omega[k] * omega[k];
    for (int r = 0; r < n; ++r) {
      const double denom = m.omega_squared(r) - w2;
      H.col(static_cast<Eigen::Index>(k)) +=
          (m.shapes(input, r) / denom) * m.shapes.col(r).cast<std::complex<double>>();
    }
  }
  return H;
}

Eigen::Index resonance_peak(const Eigen::VectorXd& mag) {
  HHV_ASSERT(mag.size() > 0);
  Eigen::Index at = 0;
  double a = -1.0;
  for (Eigen::Index k = 1; k + 1 < mag.size(); ++k) {
    if (mag(k) > mag(k - 1) && mag(k) >= mag(k + 1) && mag(k) > a) {
      a = mag(k);
      at = k;
    }
  }
  if (a < 0.0) mag.maxCoeff(&at);
  return at;
}

std::vector<double> frequency_grid_rad(double f0, double f1, int n) {
  if (!(n >= 2) || !(f1 > f0) || f0 < 0.0) throw InputError("frequency grid: need n >= 2 and 0 <= f0 < f1");
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) w[static_cast<std::size_t>(k)] = kTwoPi * (f0 + (f1 - f0) * k / (n - 1));
  return w;
}

}  // namespace hhv::vibration

namespace hhv::vibration {

std::vector<double> damped_natural_frequencies_Hz(const System& system) {
  std::vector<double> f;
  for (const auto& m : damped_modes(system)) {
    if (m.rigid || !m.overdamped) f.push_back(m.natural_frequency_Hz);
  }
  return f;
}

}  // namespace hhv::vibration
