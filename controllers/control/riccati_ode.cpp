#include "controllers/control/riccati_ode.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <type_traits>

#include "controllers/control/serial_vector_ops.hpp"

#include "controllers/control/lq_problem.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::control {
namespace {

// The upper triangle of an n×n symmetric matrix, column by column: (0,0), (0,1), (1,1), (0,2), …
void pack(const Eigen::MatrixXd& P, sunrealtype* y) {
  for (Eigen::Index j = 0, k = 0; j < P.cols(); ++j)
    for (Eigen::Index i = 0; i <= j; ++i) y[k++] = P(i, j);
}

void unpack(const sunrealtype* y, Eigen::MatrixXd& P) {
  for (Eigen::Index j = 0, k = 0; j < P.cols(); ++j)
    for (Eigen::Index i = 0; i <= j; ++i) P(i, j) = P(j, i) = y[k++];
}

struct Ode {
  const LqProblem* lq;
  double escape_bound;
  Eigen::MatrixXd P;  // scratch
  std::string error;  // CVODE's last error message
};

// dP/dτ = F(P)
int rhs(sunrealtype /*tau*/, N_Vector y, N_Vector ydot, void* data) {
  auto& ode = *static_cast<Ode*>(data);
  unpack(N_VGetArrayPointer(y), ode.P);
  pack(ode.lq->riccati(ode.P), N_VGetArrayPointer(ydot));
  return 0;
}

// escape_bound − ‖P‖_F, which crosses zero downward where P escapes
int escape(sunrealtype /*tau*/, N_Vector y, sunrealtype* g, void* data) {
  auto& ode = *static_cast<Ode*>(data);
  unpack(N_VGetArrayPointer(y), ode.P);
  g[0] = ode.escape_bound - ode.P.norm();
  return 0;
}

// Keeps CVODE's error messages (its default handler prints them) for the result's message.
void keep_error(int code, const char* /*module*/, const char* /*function*/, char* msg, void* data) {
  if (code < 0) static_cast<Ode*>(data)->error = msg;
}

struct ContextFree {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixFree {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SolverFree {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct CvodeFree {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("riccati: ") + call + " failed with flag " + std::to_string(flag));
}

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by CVODE
  std::string s = name ? name : std::to_string(flag);
  std::free(name);
  return s;
}

}  // namespace

void RiccatiOdeOptions::validate() const {
  auto positive = [](double v, const char* key) {
    HHV_THROW_UNLESS(std::isfinite(v) && v > 0.0,
                     std::string("riccati: ") + key + " = " + format_number(v) + " must be > 0 and finite");
  };
  positive(rtol, "rtol");
  positive(atol, "atol");
  positive(sample_interval, "sample_interval");
  HHV_THROW_UNLESS(escape_bound > 0.0, "riccati: escape_bound = " + format_number(escape_bound) + " must be > 0");
  HHV_THROW_UNLESS(max_steps >= 1, "riccati: max_steps = " + std::to_string(max_steps) + " must be ≥ 1");
}

Eigen::MatrixXd FiniteHorizonGains::gain(double time) const {
  HHV_ASSERT(!t.empty());
  if (time <= t.front()) return K.front();
  if (time >= t.back()) return K.back();
  const auto k =
      static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());  // t[k-1] ≤ time < t[k]
  const double h = t[k] - t[k - 1], s = (time - t[k - 1]) / h;
  const double h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s), h10 = s * (1.0 - s) * (1.0 - s);
  const double h01 = s * s * (3.0 - 2.0 * s), h11 = s * s * (s - 1.0);
  return h00 * K[k - 1] + (h10 * h) * K_rate[k - 1] + h01 * K[k] + (h11 * h) * K_rate[k];
}

FiniteHorizonGains solve_riccati_ode(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& N, const Eigen::MatrixXd& S_f,
                                     double t0, double tf, const RiccatiOdeOptions& options) {
  const LqProblem lq("riccati", A, B, Q, R, N);
  options.validate();
  const Eigen::Index n = lq.states();
  HHV_THROW_UNLESS(S_f.rows() == n && S_f.cols() == n, "riccati: S_f is " + std::to_string(S_f.rows()) + "×" +
                                                           std::to_string(S_f.cols()) + ", must be " +
                                                           std::to_string(n) + "×" + std::to_string(n) + " like A");
  HHV_THROW_UNLESS(S_f.allFinite(), "riccati: S_f has an entry that is not finite");
  HHV_THROW_UNLESS((S_f - S_f.transpose()).norm() <= 1e-10 * S_f.norm(), "riccati: S_f is not symmetric");
  HHV_THROW_UNLESS(S_f.norm() < options.escape_bound,
                   "riccati: ‖S_f‖_F = " + format_number(S_f.norm(), 6) +
                       " is not below escape_bound = " + format_number(options.escape_bound));
  HHV_THROW_UNLESS(std::isfinite(t0) && std::isfinite(tf) && tf > t0,
                   "riccati: t_f = " + format_number(tf) + " must be > t_0 = " + format_number(t0));

  const double span = tf - t0;
  const sunindextype len = static_cast<sunindextype>(n * (n + 1) / 2);
  Ode ode{&lq, options.escape_bound, Eigen::MatrixXd::Zero(n, n), {}};

  SUNContext raw_ctx = nullptr;
  check(SUNContext_Create(nullptr, &raw_ctx), "SUNContext_Create");
  const std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree> ctx(raw_ctx);
  const std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree> y(N_VNew_Serial(len, ctx.get()));
  const std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixFree> jac(SUNDenseMatrix(len, len, ctx.get()));
  const std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverFree> solver(
      SUNLinSol_Dense(y.get(), jac.get(), ctx.get()));
  const std::unique_ptr<void, CvodeFree> mem(CVodeCreate(CV_BDF, ctx.get()));
  if (!y || !jac || !solver || !mem) throw std::runtime_error("riccati: CVODE could not allocate its memory");

  use_optimized_operations(y.get());  // CVODE's vectors are clones of y
  const Eigen::MatrixXd S = 0.5 * (S_f + S_f.transpose());
  pack(S, N_VGetArrayPointer(y.get()));
  check(CVodeInit(mem.get(), rhs, 0.0, y.get()), "CVodeInit");
  check(CVodeSetErrHandlerFn(mem.get(), keep_error, &ode), "CVodeSetErrHandlerFn");
  check(CVodeSetUserData(mem.get(), &ode), "CVodeSetUserData");
  check(CVodeSStolerances(mem.get(), options.rtol, options.atol), "CVodeSStolerances");
  check(CVodeSetLinearSolver(mem.get(), solver.get(), jac.get()),
        "CVodeSetLinearSolver");  // difference-quotient Jacobian
  check(CVodeSetMaxNumSteps(mem.get(), options.max_steps), "CVodeSetMaxNumSteps");
  // never step past τ = t_f − t_0: an escape just outside the window is none of its business
  check(CVodeSetStopTime(mem.get(), span), "CVodeSetStopTime");
  check(CVodeRootInit(mem.get(), 1, escape), "CVodeRootInit");
  int downward = -1;
  check(CVodeSetRootDirection(mem.get(), &downward), "CVodeSetRootDirection");

  FiniteHorizonGains out;
  auto record = [&](double t, const Eigen::MatrixXd& P) {
    out.t.push_back(t);
    out.P.push_back(P);
    out.K.push_back(lq.gain(P));
    // dP/dt = −F(P); K is affine in P, so dK/dt = K(Ṗ) − K(0).
    const Eigen::MatrixXd P_rate = -lq.riccati(P);
    out.K_rate.push_back(lq.gain(P_rate) - lq.gain(Eigen::MatrixXd::Zero(P.rows(), P.cols())));
  };
  record(tf, S);
  const auto intervals = static_cast<long>(std::ceil(span / options.sample_interval * (1.0 - 1e-12)));
  for (long k = 1; k <= intervals; ++k) {
    const double tau_out = k == intervals ? span : static_cast<double>(k) * options.sample_interval;
    sunrealtype tau = 0.0;
    const int flag = CVode(mem.get(), tau_out, y.get(), &tau, CV_NORMAL);
    if (flag < 0) {
      CVodeGetCurrentTime(mem.get(), &tau);
      out.status = RiccatiStatus::SolverFailed;
      out.stop_time = tf - tau;
      out.message = "riccati: CVODE failed at t = " + format_number(out.stop_time, 6) + " s (" + flag_name(flag) +
                    "; its time is τ = t_f − t): " + ode.error;
      break;
    }
    unpack(N_VGetArrayPointer(y.get()), ode.P);
    const double t = k == intervals && flag != CV_ROOT_RETURN ? t0 : tf - tau;
    record(t, ode.P);
    if (flag == CV_ROOT_RETURN) {
      out.status = RiccatiStatus::Escaped;
      out.stop_time = t;
      out.message = "riccati: the solution escapes at t = " + format_number(t, 6) +
                    " s (‖P‖_F = " + format_number(ode.P.norm(), 3) + ")";
      break;
    }
  }
  if (out.ok()) out.stop_time = t0;
  std::reverse(out.t.begin(), out.t.end());
  std::reverse(out.P.begin(), out.P.end());
  std::reverse(out.K.begin(), out.K.end());
  std::reverse(out.K_rate.begin(), out.K_rate.end());
  return out;
}

}  // namespace hhv::control
