#include "controllers/transient/hybrid_system.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "core/error.hpp"
#include "core/format.hpp"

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

std::span<const double> view(N_Vector v, int n) { return {N_VGetArrayPointer(v), static_cast<std::size_t>(n)}; }
std::span<double> view_mut(N_Vector v, int n) { return {N_VGetArrayPointer(v), static_cast<std::size_t>(n)}; }

bool finite(std::span<const double> v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// A Newton iterate of CVODE can leave the states' domain (a gas volume below zero): the models are
// not asked to evaluate a non-finite state, and a non-finite result is a recoverable failure (return
// 1), on which CVODE retries with a smaller step.
int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto& sys = *static_cast<HybridSystem*>(user);
  if (!finite(view(y, sys.size()))) return 1;
  sys.derivatives(t, view(y, sys.size()), view_mut(ydot, sys.size()));
  return finite(view(ydot, sys.size())) ? 0 : 1;
}

int quadrature_rhs(sunrealtype t, N_Vector y, N_Vector qdot, void* user) {
  auto& sys = *static_cast<HybridSystem*>(user);
  if (!finite(view(y, sys.size()))) return 1;
  sys.quadratures(t, view(y, sys.size()), view_mut(qdot, sys.quadrature_count()));
  return finite(view(qdot, sys.quadrature_count())) ? 0 : 1;
}

int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto& sys = *static_cast<HybridSystem*>(user);
  sys.event_functions(t, view(y, sys.size()), {g, static_cast<std::size_t>(sys.event_count())});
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
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter> ls(SUNLinSol_Dense(y.get(), jac.get(), ctx.get()));
  std::unique_ptr<void, CvodeDeleter> mem(CVodeCreate(CV_BDF, ctx.get()));
  if (!y || !atol || !jac || !ls || !mem) throw std::runtime_error("CVODE: out of memory");

  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y.get()));
  for (int i = 0; i < n; ++i)
    NV_Ith_S(atol.get(), i) = options.absolute_tolerances.empty() ? options.absolute_tolerance : options.absolute_tolerances[i];

  system.settle(t0, view_mut(y.get(), n));
  check(CVodeInit(mem.get(), rhs, t0, y.get()), "CVodeInit");
  check(CVodeSetUserData(mem.get(), &system), "CVodeSetUserData");
  check(CVodeSVtolerances(mem.get(), options.relative_tolerance, atol.get()), "CVodeSVtolerances");
  check(CVodeSetLinearSolver(mem.get(), ls.get(), jac.get()), "CVodeSetLinearSolver");
  check(CVodeSetMaxNumSteps(mem.get(), options.max_steps_between_outputs), "CVodeSetMaxNumSteps");
  if (options.max_step > 0.0) check(CVodeSetMaxStep(mem.get(), options.max_step), "CVodeSetMaxStep");
  check(CVodeSetMaxOrd(mem.get(), options.max_order), "CVodeSetMaxOrd");
  check(CVodeSetStopTime(mem.get(), t_end), "CVodeSetStopTime");
  const int nq = system.quadrature_count();
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> q(N_VNew_Serial(std::max(nq, 1), ctx.get()));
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
    long nst = 0, nfe = 0, nje = 0, netf = 0;
    CVodeGetNumSteps(mem.get(), &nst);
    CVodeGetNumRhsEvals(mem.get(), &nfe);
    CVodeGetNumJacEvals(mem.get(), &nje);
    CVodeGetNumErrTestFails(mem.get(), &netf);
    out.stats.steps += nst;
    out.stats.rhs_evaluations += nfe;
    out.stats.jacobian_evaluations += nje;
    out.stats.error_test_failures += netf;
  };
  bool running = true;
  while (running && next <= samples) {
    const double t_sample = t0 + next * dt;
    const int flag = CVode(mem.get(), t_sample, y.get(), &t, CV_NORMAL);
    check(flag, "CVode");
    read_quadratures();
    if (flag == CV_ROOT_RETURN) {
      check(CVodeGetRootInfo(mem.get(), found.data()), "CVodeGetRootInfo");
      if (++out.stats.events > options.max_events)
        throw std::runtime_error(format_printf("more than %d events by t = %.6f s: the hybrid system chatters", options.max_events, t));
      running = system.handle_events(t, view_mut(y.get(), n), found);
      if (running) {
        system.settle(t, view_mut(y.get(), n));
        add_stats();
        check(CVodeReInit(mem.get(), t, y.get()), "CVodeReInit");
        if (nq > 0) check(CVodeQuadReInit(mem.get(), q.get()), "CVodeQuadReInit");
        set_directions();
        // An event on a sample time: CVODE cannot be asked for a time it has reached.
        if (t >= t_sample - 1e-12 * std::max(1.0, std::abs(t))) {
          record(t_sample, y.get());
          ++next;
        }
      }
      continue;
    }
    record(t_sample, y.get());
    ++next;
  }
  out.end_time = running ? t_end : t;
  if (!running && (out.time.empty() || out.time.back() < t)) record(t, y.get());
  out.final_state.assign(N_VGetArrayPointer(y.get()), N_VGetArrayPointer(y.get()) + n);
  out.final_quadratures.assign(N_VGetArrayPointer(q.get()), N_VGetArrayPointer(q.get()) + nq);

  add_stats();
  return out;
}

}  // namespace hhv::transient
