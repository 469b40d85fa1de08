#include "controllers/transient/hybrid_system.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sundials/sundials_linearsolver.h>

#include <Eigen/Dense>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "core/error.hpp"
#include "core/format.hpp"
#include "controllers/control/serial_vector_ops.hpp"

namespace hhv::transient {

void IntegratorOptions::validate() const {
  HHV_THROW_UNLESS(relative_tolerance > 0.0 && relative_tolerance < 1.0,
                   format_printf("relative_tolerance = %g must be in (0, 1)", relative_tolerance));
  HHV_THROW_UNLESS(absolute_tolerance > 0.0, format_printf("absolute_tolerance = %g must be > 0", absolute_tolerance));
  for (double a : absolute_tolerances) HHV_THROW_UNLESS(a > 0.0, format_printf("absolute_tolerances: %g must be > 0", a));
  HHV_THROW_UNLESS(output_rate > 0.0, format_printf("output_rate = %g Hz must be > 0", output_rate));
  HHV_THROW_UNLESS(max_step >= 0.0, format_printf("max_step = %g s must be >= 0", max_step));
  HHV_THROW_UNLESS(max_order >= 1 && max_order <= 5, format_printf("max_order = %d must be in 1..5", max_order));
  HHV_THROW_UNLESS(max_events > 0, format_printf("max_events = %d must be > 0", max_events));
}

int Trajectory::signal_index(const std::string& name) const {
  for (std::size_t i = 0; i < signals.size(); ++i)
    if (signals[i].name == name) return static_cast<int>(i);
  throw std::out_of_range("trajectory has no signal '" + name + "'");
}

std::vector<double> Trajectory::column(const std::string& name) const {
  const int j = signal_index(name);
  std::vector<double> out(time.size());
  for (std::size_t i = 0; i < time.size(); ++i) out[i] = at(i, j);
  return out;
}

namespace {

struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

// The Newton systems' dense LU by Eigen (partial pivoting, as SUNLinSol_Dense, but blocked and
// vectorized): SUNDIALS' own dense back-substitution was a fifth of a run's time on 30-40 states.
struct EigenLu {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  long last_flag = 0;
};

EigenLu& eigen_lu(SUNLinearSolver s) { return *static_cast<EigenLu*>(s->content); }

Eigen::Map<const Eigen::MatrixXd> dense_map(SUNMatrix a) {
  return {SUNDenseMatrix_Data(a), SUNDenseMatrix_Rows(a), SUNDenseMatrix_Columns(a)};  // column-major
}

SUNLinearSolver make_eigen_lu(SUNContext ctx) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (!s) return nullptr;
  s->content = new EigenLu;
  s->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  s->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  s->ops->initialize = [](SUNLinearSolver) { return 0; };
  s->ops->setup = [](SUNLinearSolver ls, SUNMatrix a) {
    auto& e = eigen_lu(ls);
    e.lu.compute(dense_map(a));
    // A singular pivot: a recoverable failure (CVODE retries with a smaller step), as SUNLinSol_Dense.
    const bool singular = (e.lu.matrixLU().diagonal().array() == 0.0).any();
    e.last_flag = singular ? 1 : 0;
    return singular ? SUNLS_LUFACT_FAIL : 0;
  };
  s->ops->solve = [](SUNLinearSolver ls, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
    auto& e = eigen_lu(ls);
    const Eigen::Index n = e.lu.rows();
    Eigen::Map<Eigen::VectorXd> xs(N_VGetArrayPointer(x), n);
    const Eigen::Map<const Eigen::VectorXd> bs(N_VGetArrayPointer(b), n);
    if (xs.data() == bs.data()) {
      const Eigen::VectorXd copy = bs;
      xs = e.lu.solve(copy);
    } else {
      xs = e.lu.solve(bs);
    }
    return 0;
  };
  s->ops->lastflag = [](SUNLinearSolver ls) -> sunindextype { return eigen_lu(ls).last_flag; };
  s->ops->free = [](SUNLinearSolver ls) {
    if (!ls) return 0;
    delete static_cast<EigenLu*>(ls->content);
    ls->content = nullptr;
    SUNLinSolFreeEmpty(ls);
    return 0;
  };
  return s;
}

std::span<const double> view(N_Vector v, int n) { return {N_VGetArrayPointer(v), static_cast<std::size_t>(n)}; }
std::span<double> view_mut(N_Vector v, int n) { return {N_VGetArrayPointer(v), static_cast<std::size_t>(n)}; }

bool finite(std::span<const double> v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// A Newton iterate of CVODE can leave the states' domain (a gas volume below zero): the models are
// not asked to evaluate a non-finite state, and a non-finite result is a recoverable failure (return
// 1), on which CVODE retries with a smaller step.
// The difference-quotient Jacobian's column groups (Curtis, Powell and Reid): columns whose nonzeros
// share no row are perturbed together, one right-hand side for the group. The nonzeros are those of
// the full difference quotients (CVODE's own) seen since the last restart that changed the equations'
// structure, so a group never mixes two columns that were both seen to act on a row.
struct JacobianPattern {
  int n = 0;
  std::vector<unsigned char> nonzero;  // column-major n × n
  std::vector<std::vector<int>> groups;
  bool valid = false;

  void reset(int size) {
    n = size;
    nonzero.assign(static_cast<std::size_t>(n) * n, 0);
    groups.clear();
    valid = false;
  }
  // Adds the nonzeros of a full Jacobian (column-major) and regroups the columns (greedy, in order).
  void add(const double* jac) {
    for (std::size_t k = 0; k < nonzero.size(); ++k) nonzero[k] |= jac[k] != 0.0;
    groups.clear();
    std::vector<unsigned char> rows;  // per group: the rows its columns act on
    for (int j = 0; j < n; ++j) {
      const unsigned char* col = &nonzero[static_cast<std::size_t>(j) * n];
      std::size_t g = 0;
      for (; g < groups.size(); ++g) {
        const unsigned char* used = &rows[g * n];
        bool clash = false;
        for (int i = 0; i < n && !clash; ++i) clash = col[i] && used[i];
        if (!clash) break;
      }
      if (g == groups.size()) {
        groups.emplace_back();
        rows.resize(rows.size() + n, 0);
      }
      groups[g].push_back(j);
      for (int i = 0; i < n; ++i) rows[g * n + i] |= col[i];
    }
    valid = true;
  }
};

// What CVODE's callbacks are handed: the model, and the Newton matrix's Jacobian kept across restarts.
struct Callbacks {
  HybridSystem* system = nullptr;
  void* cvode = nullptr;
  SUNMatrix saved_jacobian = nullptr;  // the last Jacobian
  bool saved = false;                  // saved_jacobian holds one
  bool reuse_after_restart = false;    // the restart changed no more than the right-hand side's value
  JacobianPattern pattern;
  bool grouping = true;
  int grouped_since_full = 0;          // grouped Jacobians since the last full one
  long grouped_at_step = -1;           // CVODE's step count at the last grouped Jacobian
  long grouped_rhs = 0;                // right-hand sides spent on grouped Jacobians (since add_stats)
};

int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto& sys = *static_cast<Callbacks*>(user)->system;
  if (!finite(view(y, sys.size()))) return 1;
  sys.derivatives(t, view(y, sys.size()), view_mut(ydot, sys.size()));
  return finite(view(ydot, sys.size())) ? 0 : 1;
}

int quadrature_rhs(sunrealtype t, N_Vector y, N_Vector qdot, void* user) {
  auto& sys = *static_cast<Callbacks*>(user)->system;
  if (!finite(view(y, sys.size()))) return 1;
  sys.quadratures(t, view(y, sys.size()), view_mut(qdot, sys.quadrature_count()));
  return finite(view(qdot, sys.quadrature_count())) ? 0 : 1;
}

int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto& sys = *static_cast<Callbacks*>(user)->system;
  sys.event_functions(t, view(y, sys.size()), {g, static_cast<std::size_t>(sys.event_count())});
  return 0;
}

}  // namespace
}  // namespace hhv::transient

// CVODE's own difference-quotient Jacobian (cvodes_ls.c; exported by the library, declared in its
// private cvodes_ls_impl.h): the linear-system function below calls it where CVODE's default would,
// so a run that keeps no Jacobian is the same bits as with CVODE's default linear-system function.
extern "C" int cvLsDQJac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jac, void* cvode_mem, N_Vector tmp1,
                         N_Vector tmp2, N_Vector tmp3);

namespace hhv::transient {
namespace {

int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user);

// A full difference-quotient Jacobian every this many grouped ones: nonzeros that appear only at some
// states (a clamp, a valve's null) join the pattern.
constexpr int kGroupedPerFull = 10;

// The grouped difference quotients, with CVODE's increments (cvLsDenseDQJac: σ_j = max(√u |y_j|,
// 1000 |h| u N ‖f‖_wrms / w_j)); entries outside the pattern are zero.
int grouped_jacobian(Callbacks& cb, sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix A, N_Vector ytemp,
                     N_Vector ftemp, N_Vector ewt) {
  const int n = cb.pattern.n;
  if (CVodeGetErrWeights(cb.cvode, ewt) != CV_SUCCESS) return -1;
  double h = 0.0;
  if (CVodeGetCurrentStep(cb.cvode, &h) != CV_SUCCESS) return -1;
  const double uround = SUN_UNIT_ROUNDOFF;
  const double srur = std::sqrt(uround);
  const double fnorm = N_VWrmsNorm(fy, ewt);
  const double min_inc = fnorm != 0.0 ? 1000.0 * std::abs(h) * uround * n * fnorm : 1.0;
  const double* yd = N_VGetArrayPointer(y);
  const double* fd = N_VGetArrayPointer(fy);
  const double* wd = N_VGetArrayPointer(ewt);
  double* yt = N_VGetArrayPointer(ytemp);
  const double* ft = N_VGetArrayPointer(ftemp);
  double* jac = SUNDenseMatrix_Data(A);
  std::copy(yd, yd + n, yt);
  std::fill(jac, jac + static_cast<std::size_t>(n) * n, 0.0);
  for (const auto& group : cb.pattern.groups) {
    for (int j : group) yt[j] = yd[j] + std::max(srur * std::abs(yd[j]), min_inc / wd[j]);
    const int flag = rhs(t, ytemp, ftemp, &cb);
    ++cb.grouped_rhs;
    if (flag != 0) return flag;
    for (int j : group) {
      const double inc_inv = 1.0 / (yt[j] - yd[j]);
      const unsigned char* col = &cb.pattern.nonzero[static_cast<std::size_t>(j) * n];
      double* out = jac + static_cast<std::size_t>(j) * n;
      for (int i = 0; i < n; ++i)
        if (col[i]) out[i] = inc_inv * (ft[i] - fd[i]);
      yt[j] = yd[j];
    }
  }
  return 0;
}

// The Newton matrix A = I − γ J. CVODE's default (cvLsLinSys) re-evaluates J at every restart (its
// step counter starts again at 0) by n + 1 right-hand sides. Here:
// - after a restart that changed only the value of the right-hand side (a sampled controller input),
//   the Jacobian from before it is used (jcur = false: if the Newton iteration then fails to
//   converge, CVODE asks again with jok = false and gets a fresh one);
// - a fresh Jacobian is a full difference quotient (CVODE's own) after a restart, then grouped
//   (JacobianPattern: 6–9 right-hand sides instead of 29 on the shift's and mode switch's models),
//   and full again if a grouped one failed to converge in the same step, or after kGroupedPerFull.
int linear_system(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix A, sunbooleantype jok, sunbooleantype* jcur,
                  sunrealtype gamma, void* user, N_Vector tmp1, N_Vector tmp2, N_Vector tmp3) {
  auto& cb = *static_cast<Callbacks*>(user);
  const bool reuse = cb.saved && (jok || cb.reuse_after_restart);
  cb.reuse_after_restart = false;
  const std::size_t entries = static_cast<std::size_t>(SUNDenseMatrix_Rows(A)) * SUNDenseMatrix_Columns(A);
  double* a = SUNDenseMatrix_Data(A);
  double* saved = SUNDenseMatrix_Data(cb.saved_jacobian);
  if (reuse) {
    *jcur = SUNFALSE;
    std::copy(saved, saved + entries, a);
  } else {
    *jcur = SUNTRUE;
    long nst = 0;
    CVodeGetNumSteps(cb.cvode, &nst);
    const bool retry = cb.grouped_at_step == nst;
    if (!cb.grouping || !cb.pattern.valid || retry || cb.grouped_since_full >= kGroupedPerFull) {
      std::fill(a, a + entries, 0.0);
      const int flag = cvLsDQJac(t, y, fy, A, cb.cvode, tmp1, tmp2, tmp3);
      if (flag != 0) return flag;
      cb.pattern.add(SUNDenseMatrix_Data(A));
      cb.grouped_since_full = 0;
      cb.grouped_at_step = -1;
    } else {
      const int flag = grouped_jacobian(cb, t, y, fy, A, tmp1, tmp2, tmp3);
      if (flag != 0) return flag;
      ++cb.grouped_since_full;
      cb.grouped_at_step = nst;
    }
    std::copy(a, a + entries, saved);
    cb.saved = true;
  }
  // A = I − γ J as SUNMatScaleAddI_Dense (the library's, unoptimized: see serial_vector_ops.hpp).
  const sunindextype n = SUNDenseMatrix_Rows(A);
  for (sunindextype j = 0; j < n; ++j)
    for (sunindextype i = 0; i < n; ++i) {
      a[j * n + i] *= -gamma;
      if (i == j) a[j * n + i] += 1.0;
    }
  return 0;
}

void check(int flag, const char* call) {
  if (flag >= 0) return;
  char* name = CVodeGetReturnFlagName(flag);  // allocated by CVODE, the caller frees it
  const std::string message = std::string("CVODE: ") + call + " failed: " + name;
  std::free(name);
  throw std::runtime_error(message);
}

}  // namespace

Trajectory integrate(HybridSystem& system, std::vector<double> y0, double t0, double t_end,
                     const IntegratorOptions& options) {
  options.validate();
  const int n = system.size();
  HHV_THROW_UNLESS(static_cast<int>(y0.size()) == n, format_printf("initial state has %zu entries, the model %d", y0.size(), n));
  HHV_THROW_UNLESS(options.absolute_tolerances.empty() || static_cast<int>(options.absolute_tolerances.size()) == n,
                   format_printf("absolute_tolerances has %zu entries, the model %d states", options.absolute_tolerances.size(), n));
  HHV_THROW_UNLESS(t_end > t0, format_printf("end time %g s must be after the start %g s", t_end, t0));

  SUNContext raw_ctx = nullptr;
  check(SUNContext_Create(nullptr, &raw_ctx), "SUNContext_Create");
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> ctx(raw_ctx);
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y(N_VNew_Serial(n, ctx.get()));
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> atol(N_VNew_Serial(n, ctx.get()));
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> jac(SUNDenseMatrix(n, n, ctx.get()));
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter> ls(make_eigen_lu(ctx.get()));
  std::unique_ptr<void, CvodeDeleter> mem(CVodeCreate(CV_BDF, ctx.get()));
  if (!y || !atol || !jac || !ls || !mem) throw std::runtime_error("CVODE: out of memory");

  // CVODE's vectors are clones of y, atol and q: they inherit the optimized operations.
  control::use_optimized_operations(y.get());
  control::use_optimized_operations(atol.get());
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y.get()));
  for (int i = 0; i < n; ++i)
    NV_Ith_S(atol.get(), i) = options.absolute_tolerances.empty() ? options.absolute_tolerance : options.absolute_tolerances[i];

  system.settle(t0, view_mut(y.get(), n));
  check(CVodeInit(mem.get(), rhs, t0, y.get()), "CVodeInit");
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> saved_jacobian(SUNDenseMatrix(n, n, ctx.get()));
  if (!saved_jacobian) throw std::runtime_error("CVODE: out of memory");
  Callbacks callbacks;
  callbacks.system = &system;
  callbacks.cvode = mem.get();
  callbacks.saved_jacobian = saved_jacobian.get();
  callbacks.pattern.reset(n);
  callbacks.grouping = options.grouped_jacobian;
  check(CVodeSetUserData(mem.get(), &callbacks), "CVodeSetUserData");
  check(CVodeSVtolerances(mem.get(), options.relative_tolerance, atol.get()), "CVodeSVtolerances");
  check(CVodeSetLinearSolver(mem.get(), ls.get(), jac.get()), "CVodeSetLinearSolver");
  check(CVodeSetLinSysFn(mem.get(), linear_system), "CVodeSetLinSysFn");
  check(CVodeSetMaxNumSteps(mem.get(), options.max_steps_between_outputs), "CVodeSetMaxNumSteps");
  if (options.max_step > 0.0) check(CVodeSetMaxStep(mem.get(), options.max_step), "CVodeSetMaxStep");
  check(CVodeSetMaxOrd(mem.get(), options.max_order), "CVodeSetMaxOrd");
  check(CVodeSetStopTime(mem.get(), t_end), "CVodeSetStopTime");
  const int nq = system.quadrature_count();
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> q(N_VNew_Serial(std::max(nq, 1), ctx.get()));
  control::use_optimized_operations(q.get());
  N_VConst(0.0, q.get());
  if (nq > 0) {
    check(CVodeQuadInit(mem.get(), quadrature_rhs, q.get()), "CVodeQuadInit");
    check(CVodeQuadSStolerances(mem.get(), options.relative_tolerance, options.quadrature_absolute_tolerance),
          "CVodeQuadSStolerances");
    check(CVodeSetQuadErrCon(mem.get(), SUNTRUE), "CVodeSetQuadErrCon");
  }
  auto read_quadratures = [&] {
    if (nq == 0) return;
    double tq = 0.0;
    check(CVodeGetQuad(mem.get(), &tq, q.get()), "CVodeGetQuad");
  };
  const int ng = system.event_count();
  std::vector<int> directions(ng), found(ng);
  auto set_directions = [&] {
    for (int i = 0; i < ng; ++i) directions[i] = system.event_direction(i);
    if (ng > 0) check(CVodeSetRootDirection(mem.get(), directions.data()), "CVodeSetRootDirection");
  };
  if (ng > 0) check(CVodeRootInit(mem.get(), ng, roots), "CVodeRootInit");
  set_directions();

  Trajectory out;
  out.signals = system.signals();
  const std::size_t ns = out.signals.size();
  std::vector<double> row(ns);
  auto record = [&](double t, N_Vector state) {
    system.sample(t, view(state, n), view(q.get(), nq), row);
    out.time.push_back(t);
    out.values.insert(out.values.end(), row.begin(), row.end());
  };
  record(t0, y.get());

  const double dt = 1.0 / options.output_rate;
  const long samples = static_cast<long>(std::floor((t_end - t0) / dt + 1e-9));
  long next = 1;
  double t = t0;
  // CVodeReInit resets CVODE's counters: add them up before every restart.
  auto add_stats = [&] {
    long nst = 0, nfe = 0, nje = 0, netf = 0, nni = 0, nsetups = 0, nfels = 0, nge = 0;
    CVodeGetNumSteps(mem.get(), &nst);
    CVodeGetNumRhsEvals(mem.get(), &nfe);
    CVodeGetNumJacEvals(mem.get(), &nje);
    CVodeGetNumErrTestFails(mem.get(), &netf);
    CVodeGetNumNonlinSolvIters(mem.get(), &nni);
    CVodeGetNumLinSolvSetups(mem.get(), &nsetups);
    CVodeGetNumLinRhsEvals(mem.get(), &nfels);
    CVodeGetNumGEvals(mem.get(), &nge);
    out.stats.steps += nst;
    out.stats.rhs_evaluations += nfe;
    out.stats.jacobian_evaluations += nje;
    out.stats.error_test_failures += netf;
    out.stats.nonlinear_iterations += nni;
    out.stats.linear_setups += nsetups;
    out.stats.jacobian_rhs_evaluations += nfels + callbacks.grouped_rhs;
    callbacks.grouped_rhs = 0;
    out.stats.root_evaluations += nge;
  };
  // CVODE steps one at a time (CV_ONE_STEP) and the samples within each step come from its
  // interpolant (CVodeGetDky, CVodeGetQuadDky): the same values CV_NORMAL returns at an output time,
  // but the root finding checks each step once instead of splitting it at every output time (which
  // cost an event-function evaluation per sample).
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> ys(N_VNew_Serial(n, ctx.get()));
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> qs(N_VNew_Serial(std::max(nq, 1), ctx.get()));
  if (!ys || !qs) throw std::runtime_error("CVODE: out of memory");
  control::use_optimized_operations(ys.get());
  control::use_optimized_operations(qs.get());
  N_VConst(0.0, qs.get());
  auto record_interpolated = [&](double ts) {
    check(CVodeGetDky(mem.get(), ts, 0, ys.get()), "CVodeGetDky");
    if (nq > 0) check(CVodeGetQuadDky(mem.get(), ts, 0, qs.get()), "CVodeGetQuadDky");
    system.sample(ts, view(ys.get(), n), view(qs.get(), nq), row);
    out.time.push_back(ts);
    out.values.insert(out.values.end(), row.begin(), row.end());
  };
  bool running = true;
  while (running && next <= samples) {
    const int flag = CVode(mem.get(), t_end, y.get(), &t, CV_ONE_STEP);
    check(flag, "CVode");
    const bool root = flag == CV_ROOT_RETURN;
    // The samples the step passed (before a root: those strictly before it, with the old equations).
    while (next <= samples && (root ? t0 + next * dt < t : t0 + next * dt <= t)) record_interpolated(t0 + next++ * dt);
    read_quadratures();
    if (root) {
      check(CVodeGetRootInfo(mem.get(), found.data()), "CVodeGetRootInfo");
      if (++out.stats.events > options.max_events)
        throw std::runtime_error(format_printf("more than %d events by t = %.6f s: the hybrid system chatters", options.max_events, t));
      running = system.handle_events(t, view_mut(y.get(), n), found);
      if (running) {
        system.settle(t, view_mut(y.get(), n));
        callbacks.reuse_after_restart = system.last_event_kept_jacobian();
        callbacks.grouped_at_step = -1;
        if (!callbacks.reuse_after_restart) callbacks.pattern.reset(n);
        add_stats();
        ++out.stats.restarts;
        check(CVodeReInit(mem.get(), t, y.get()), "CVodeReInit");
        if (nq > 0) check(CVodeQuadReInit(mem.get(), q.get()), "CVodeQuadReInit");
        set_directions();
        // An event on a sample time: the sample shows the state after the event.
        if (next <= samples && t >= t0 + next * dt - 1e-12 * std::max(1.0, std::abs(t))) {
          record(t0 + next * dt, y.get());
          ++next;
        }
      }
      continue;
    }
    if (t >= t_end) break;
  }
  // A last sample time that rounding puts beyond t_end shows the state at t_end.
  while (running && next <= samples) record(t0 + next++ * dt, y.get());
  out.end_time = running ? t_end : t;
  if (!running && (out.time.empty() || out.time.back() < t)) record(t, y.get());
  out.final_state.assign(N_VGetArrayPointer(y.get()), N_VGetArrayPointer(y.get()) + n);
  out.final_quadratures.assign(N_VGetArrayPointer(q.get()), N_VGetArrayPointer(q.get()) + nq);

  add_stats();
  return out;
}

}  // namespace hhv::transient
