#include "controllers/control/lqr.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "controllers/control/lq_problem.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

// SLICOT has no C header: the Fortran routine SB02OD (SLICOT 5.0 and later), by reference, with
// gfortran's hidden lengths of the six CHARACTER*1 arguments appended as size_t. INTEGER and
// LOGICAL are 4-byte (Debian's libslicot is built without -fdefault-integer-8).
extern "C" void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo, const char* jobl,
                        const char* sort, const int* n, const int* m, const int* p, const double* a, const int* lda,
                        const double* b, const int* ldb, double* q, const int* ldq, double* r, const int* ldr,
                        double* l, const int* ldl, double* rcond, double* x, const int* ldx, double* alfar,
                        double* alfai, double* beta, double* s, const int* lds, double* t, const int* ldt, double* u,
                        const int* ldu, const double* tol, int* iwork, double* dwork, const int* ldwork, int* bwork,
                        int* info, std::size_t dico_len, std::size_t jobb_len, std::size_t fact_len,
                        std::size_t uplo_len, std::size_t jobl_len, std::size_t sort_len);

namespace hhv::control {
namespace {

using Complex = std::complex<double>;

// σ > tol·σ_max
template <typename Matrix>
int numerical_rank(const Matrix& M, double tol) {
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Matrix>(M).singularValues();
  if (sigma.size() == 0 || sigma(0) == 0.0) return 0;
  return static_cast<int>((sigma.array() > tol * sigma(0)).count());
}

double eigenvalue_scale(const Eigen::MatrixXd& A) {
  return std::max(1.0, Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0));
}

// Distinct eigenvalues of A passing `keep`, in Eigen's order (repeats within 1e-8·scale dropped).
template <typename Keep>
std::vector<Complex> eigenvalues_where(const Eigen::MatrixXd& A, double scale, Keep keep) {
  const Eigen::VectorXcd all = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  std::vector<Complex> kept;
  for (const Complex& lambda : all) {
    if (!keep(lambda)) continue;
    const bool seen =
        std::any_of(kept.begin(), kept.end(), [&](Complex mu) { return std::abs(lambda - mu) <= 1e-8 * scale; });
    if (!seen) kept.push_back(lambda);
  }
  return kept;
}

// "0", "-0.5", "0.3+2i": parts below 1e-12 of the magnitude (or of 1) shown as 0.
std::string format_eigenvalue(Complex lambda) {
  const double small = 1e-12 * std::max(1.0, std::abs(lambda));
  const double re = std::abs(lambda.real()) <= small ? 0.0 : lambda.real();
  const double im = std::abs(lambda.imag()) <= small ? 0.0 : lambda.imag();
  if (im == 0.0) return format_number(re, 6);
  return format_number(re, 6) + (im > 0 ? "+" : "-") + format_number(std::abs(im), 6) + "i";
}

const char* sb02od_failure(int info) {
  switch (info) {
    case 1: return "the extended matrix pencil is singular, possibly due to rounding errors";
    case 2: return "the QZ algorithm failed";
    case 3: return "reordering the generalized eigenvalues failed";
    case 4: return "after reordering, rounding moved complex eigenvalues out of the stable set";
    case 5: return "the stable deflating subspace does not have dimension n";
    default: return "the matrix U11 from which P is computed is singular";  // 6
  }
}

void require_pair(const char* who, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  HHV_THROW_UNLESS(A.rows() >= 1 && A.cols() == A.rows() && B.rows() == A.rows() && B.cols() >= 1,
                   std::string(who) + ": A (" + std::to_string(A.rows()) + "×" + std::to_string(A.cols()) +
                       ") must be square and B (" + std::to_string(B.rows()) + "×" + std::to_string(B.cols()) +
                       ") have as many rows");
}

void check_existence(const LqProblem& lq) {
  const std::string& who = lq.who();
  const int n = lq.states();
  const double tol = kLqrTolerance;

  const std::vector<Complex> uncontrollable = uncontrollable_unstable_modes(lq.A(), lq.B(), tol);
  HHV_THROW_UNLESS(uncontrollable.empty(), who + ": (A, B) is not stabilizable: controllability rank " +
                                               std::to_string(controllability_rank(lq.A(), lq.B(), tol)) + " < " +
                                               std::to_string(n) + ", eigenvalue " +
                                               format_eigenvalue(uncontrollable.front()) + " uncontrollable");

  const Eigen::MatrixXd& Q_bar = lq.Q_bar();
  const double q_scale = lq.Q().norm() + (lq.Q() - Q_bar).norm();
  const double q_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q_bar, Eigen::EigenvaluesOnly).eigenvalues()(0);
  HHV_THROW_UNLESS(q_min >= -tol * q_scale, who + ": " + (lq.has_cross_term() ? "Q − N R⁻¹ Nᵀ" : "Q") +
                                                " is indefinite (eigenvalue " + format_number(q_min, 6) +
                                                " < 0): the CARE need not have a stabilizing solution");

  // An eigenvector v of Ā with Q̄ v = 0 at λ = iω makes [v; 0] an eigenvector of the Hamiltonian.
  const double scale = eigenvalue_scale(lq.A_bar());
  const std::vector<Complex> on_axis =
      eigenvalues_where(lq.A_bar(), scale, [&](Complex lambda) { return std::abs(lambda.real()) <= tol * scale; });
  for (const Complex& lambda : on_axis) {
    Eigen::MatrixXcd pbh(2 * n, n);
    pbh << lq.A_bar().cast<Complex>() - lambda * Eigen::MatrixXcd::Identity(n, n), Q_bar.cast<Complex>();
    HHV_THROW_UNLESS(numerical_rank(pbh, tol) == n,
                     who + ": the mode at eigenvalue " + format_eigenvalue(lambda) +
                         " is on the imaginary axis and unobservable through Q: the CARE has no stabilizing solution");
  }
}

}  // namespace

int controllability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol) {
  require_pair("controllability_rank", A, B);
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd C(n, n * m);
  Eigen::MatrixXd block = B;
  for (Eigen::Index k = 0; k < n; ++k) {
    C.middleCols(k * m, m) = block;
    block = A * block;
  }
  return numerical_rank(C, tol);
}

std::vector<std::complex<double>> uncontrollable_unstable_modes(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                                double tol) {
  require_pair("uncontrollable_unstable_modes", A, B);
  const Eigen::Index n = A.rows(), m = B.cols();
  const double scale = eigenvalue_scale(A);
  std::vector<Complex> modes;
  for (const Complex& lambda : eigenvalues_where(A, scale, [&](Complex l) { return l.real() >= -tol * scale; })) {
    Eigen::MatrixXcd pbh(n, n + m);
    pbh << A.cast<Complex>() - lambda * Eigen::MatrixXcd::Identity(n, n), B.cast<Complex>();
    if (numerical_rank(pbh, tol) < n) modes.push_back(lambda);
  }
  return modes;
}

bool is_stabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol) {
  return uncontrollable_unstable_modes(A, B, tol).empty();
}

CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R, const Eigen::MatrixXd& N) {
  const LqProblem lq("lqr", A, B, Q, R, N);
  check_existence(lq);

  const int n = lq.states(), m = lq.inputs(), p = n;  // p: outputs, unused with FACT = 'N'
  const int n2 = 2 * n, nm = 2 * n + m;
  Eigen::MatrixXd q = lq.Q(), r = lq.R(), l = lq.N();  // SB02OD modifies (and restores) these
  Eigen::MatrixXd x(n, n), s(nm, nm), t(nm, n2), u(n2, n2);
  Eigen::VectorXd alfar(n2), alfai(n2), beta(n2);
  const int ldwork = std::max({7 * (n2 + 1) + 16, 16 * n, nm, 3 * m, 64 * nm});
  Eigen::VectorXd dwork(ldwork);
  std::vector<int> iwork(static_cast<std::size_t>(std::max({1, m, n2})));
  std::vector<int> bwork(static_cast<std::size_t>(n2));
  const char jobl = lq.has_cross_term() ? 'N' : 'Z';
  const double tol = 0.0;  // SB02OD's default, machine precision
  double rcond = 0.0;
  int info = 0;
  sb02od_("C", "B", "N", "U", &jobl, "S", &n, &m, &p, lq.A().data(), &n, lq.B().data(), &n, q.data(), &n, r.data(), &m,
          l.data(), &n, &rcond, x.data(), &n, alfar.data(), alfai.data(), beta.data(), s.data(), &nm, t.data(), &nm,
          u.data(), &n2, &tol, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);
  if (info < 0) throw std::logic_error("lqr: SB02OD rejected its argument " + std::to_string(-info));
  HHV_THROW_UNLESS(info == 0, "lqr: SB02OD failed (INFO = " + std::to_string(info) + "): " + sb02od_failure(info));

  CareSolution sol;
  sol.P = 0.5 * (x + x.transpose());
  sol.K = lq.gain(sol.P);
  sol.closed_loop_eigenvalues.resize(n);
  for (int k = 0; k < n; ++k) sol.closed_loop_eigenvalues(k) = Complex(alfar(k), alfai(k)) / beta(k);
  sol.rcond = rcond;
  sol.relative_residual = lq.relative_residual(sol.P);

  for (const Complex& lambda : sol.closed_loop_eigenvalues) {
    HHV_THROW_UNLESS(lambda.real() < 0.0,
                     "lqr: closed-loop eigenvalue " + format_eigenvalue(lambda) +
                         " is not stable: the CARE is too ill-conditioned (rcond = " + format_number(rcond, 3) + ")");
  }
  HHV_THROW_UNLESS(sol.relative_residual <= 1e-8,
                   "lqr: the solution's relative residual " + format_number(sol.relative_residual, 3) +
                       " > 1e-8: the CARE is too ill-conditioned (rcond = " + format_number(rcond, 3) + ")");
  return sol;
}

CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R) {
  return solve_care(A, B, Q, R, Eigen::MatrixXd::Zero(A.rows(), B.cols()));
}

}  // namespace hhv::control
