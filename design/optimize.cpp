#include "design/optimize.hpp"

#include <IpStdCInterface.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"
#include "design/nlopt_minimize.hpp"
#include "design/sweep.hpp"

namespace hhv::design {
namespace {

constexpr double kInfeasibleObjective = 1e3;  // L/100 km given to optimizers where the DP is infeasible

// Thrown by Problem when OptimizeOptions::cancel is set; caught by optimize() alone (not a
// std::exception, so that no other handler takes it for an error).
struct Cancelled {};

// The problem seen by every method: scaled variables, a memo of DP evaluations, the history.
class Problem {
 public:
  Problem(const Study& s, const OptimizeOptions& options)
      : st_(s),
        ev_(s),
        cores_(resolve_cores(options.cores, s, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())))),
        options_(options) {
    for (const auto& v : s.variables) {
      lo_.push_back(v.lower);
      hi_.push_back(v.upper);
    }
  }
  std::size_t n() const { return lo_.size(); }
  const Study& study() const { return st_; }
  const Evaluator& evaluator() const { return ev_; }
  std::vector<double> to_x(const std::vector<double>& u) const {
    std::vector<double> x(n());
    for (std::size_t i = 0; i < n(); ++i) x[i] = lo_[i] + std::clamp(u[i], 0.0, 1.0) * (hi_[i] - lo_[i]);
    return x;
  }
  std::vector<double> to_u(const std::vector<double>& x) const {
    std::vector<double> u(n());
    for (std::size_t i = 0; i < n(); ++i) u[i] = (x[i] - lo_[i]) / (hi_[i] - lo_[i]);
    return u;
  }
  /// Constraint values at u (cheap), with an optional volume limit override (pareto's ε).
  std::vector<double> constraints(const std::vector<double>& u) const {
    DesignMetrics d = ev_.design_metrics(to_x(u));
    if (eps_volume_ > 0) d.constraints[1] = d.gas_volume_L / eps_volume_ - 1.0;
    return d.constraints;
  }
  static double violation(const std::vector<double>& g) {
    double v = 0;
    for (double gi : g) v += std::max(0.0, gi);
    return v;
  }
  /// Objective for the optimizers (with the penalty when asked); memoized DP.
  double objective(const std::vector<double>& u, bool penalize) { return eval_many({u}, penalize)[0]; }
  std::vector<double> eval_many(const std::vector<std::vector<double>>& us, bool penalize) {
    if (options_.cancel != nullptr && options_.cancel->load()) throw Cancelled{};
    std::vector<std::vector<double>> todo;
    std::map<std::vector<double>, std::size_t> fresh;
    for (const auto& u : us) {
      const auto x = to_x(u);
      if (memo_.count(x)) continue;
      auto [it, inserted] = fresh.emplace(x, todo.size());
      if (inserted) todo.push_back(x);
    }
    const auto res = evaluate_parallel(ev_, todo, cores_);
    for (std::size_t j = 0; j < todo.size(); ++j) {
      memo_[todo[j]] = res[j];
      OptimizeProgress progress;
      progress.event = OptimizeEvent::kEvaluation;
      progress.dp_evaluations = memo_.size();
      progress.x = todo[j];
      progress.metrics = &res[j];
      report(progress);
    }
    std::vector<double> out;
    for (const auto& u : us) {
      const auto x = to_x(u);
      OptimizeEvaluation e;
      e.x = x;
      e.metrics = memo_.at(x);
      if (eps_volume_ > 0) e.metrics.design.constraints[1] = e.metrics.design.gas_volume_L / eps_volume_ - 1.0;
      const double f = e.metrics.feasible ? e.metrics.objective : kInfeasibleObjective;
      e.penalized = f + st_.optimize.penalty * violation(e.metrics.design.constraints);
      e.run = run_;
      history_.push_back(e);
      out.push_back(penalize ? e.penalized : f);
    }
    return out;
  }
  void report(const OptimizeProgress& progress) const {
    if (options_.progress) options_.progress(progress);
  }
  void set_run(int r) { run_ = r; }
  void set_volume_limit(double eps_L) { eps_volume_ = eps_L; }
  const std::vector<OptimizeEvaluation>& history() const { return history_; }
  std::vector<OptimizeEvaluation> take_history() { return std::move(history_); }
  /// Best evaluated point meeting the constraints within run `run` (−1: any); none when none does.
  std::optional<std::size_t> best(int run = -1) const {
    std::optional<std::size_t> b;
    for (std::size_t i = 0; i < history_.size(); ++i) {
      const auto& e = history_[i];
      if (run >= 0 && e.run != run) continue;
      if (!e.metrics.feasible || !e.metrics.design.meets_constraints(kConstraintTolerance)) continue;
      if (!b || e.metrics.objective < history_[*b].metrics.objective) b = i;
    }
    return b;
  }
  std::size_t dp_evaluations() const { return memo_.size(); }

 private:
  const Study& st_;
  Evaluator ev_;
  int cores_;
  const OptimizeOptions& options_;
  std::vector<double> lo_, hi_;
  std::map<std::vector<double>, PointMetrics> memo_;
  std::vector<OptimizeEvaluation> history_;
  int run_ = 0;
  double eps_volume_ = 0;
};

// Before any DP: the design nearest to u0 (scaled) meeting the cheap constraints — u0 itself when it
// does, else the nearest of a sample of the box. `start` is empty when no sample meets them, and
// `closest` then says which comes closest and what it breaks.
struct StartSearch {
  std::vector<double> start;
  std::string closest;
};

StartSearch nearest_feasible(const Problem& p, const std::vector<double>& u0) {
  if (Problem::violation(p.constraints(u0)) == 0) return {u0, {}};
  const std::size_t n = p.n();
  std::vector<std::vector<double>> samples;
  if (n <= 3) {
    const int k = n == 1 ? 201 : (n == 2 ? 41 : 15);
    std::size_t total = 1;
    for (std::size_t i = 0; i < n; ++i) total *= static_cast<std::size_t>(k);
    for (std::size_t s = 0; s < total; ++s) {
      std::vector<double> u(n);
      std::size_t r = s;
      for (std::size_t i = 0; i < n; ++i, r /= static_cast<std::size_t>(k))
        u[i] = static_cast<double>(r % static_cast<std::size_t>(k)) / (k - 1);
      samples.push_back(u);
    }
  } else {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> U(0, 1);
    for (int s = 0; s < 4000; ++s) {
      std::vector<double> u(n);
      for (auto& v : u) v = U(rng);
      samples.push_back(u);
    }
  }
  double best = INFINITY, nearest = INFINITY;
  std::vector<double> bu, start;
  for (const auto& u : samples) {
    const double v = Problem::violation(p.constraints(u));
    if (v < best) {
      best = v;
      bu = u;
    }
    if (v == 0) {
      double d2 = 0;
      for (std::size_t i = 0; i < n; ++i) d2 += (u[i] - u0[i]) * (u[i] - u0[i]);
      if (d2 < nearest) {
        nearest = d2;
        start = u;
      }
    }
  }
  if (!start.empty()) return {start, {}};
  const auto x = p.to_x(bu);
  const auto g = p.constraints(bu);
  std::string where;
  const auto& keys = p.evaluator().keys();
  for (std::size_t i = 0; i < x.size(); ++i) where += (i ? ", " : "") + keys[i] + " = " + format_number(x[i]);
  std::string viol;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i] > 0)
      viol += (viol.empty() ? "" : ", ") + constraint_names()[i] + " exceeded by " + format_number(100 * g[i]) + " %";
  return {{}, where + ": " + viol};
}

/// NLopt's termination as a word ("xtol_reached", …). @throws what a callback threw.
std::string run_nlopt(Problem& p, const std::string& alg, std::vector<double> u0, int max_eval) {
  NloptRunOptions o;
  o.algorithm = alg;
  o.max_evaluations = max_eval;
  o.xtol_rel = p.study().optimize.xtol_rel;
  const bool native = native_constraints(alg);
  std::vector<ScaledFunction> g;
  for (std::size_t i = 0; i < p.constraints(u0).size(); ++i)
    g.push_back([&p, i](const std::vector<double>& u) { return p.constraints(u)[i]; });
  return nlopt_minimize(o, std::move(u0), [&](const std::vector<double>& u) { return p.objective(u, !native); }, g);
}

// ---- quadratic surrogate + Ipopt -------------------------------------------------------------

struct Quadratic {  // q(z) = a + bᵀz + ½ zᵀHz, z = (u − c)/r
  std::size_t n = 0;
  double a = 0;
  Eigen::VectorXd b;
  Eigen::MatrixXd H;
  double rms = 0;
  double operator()(const Eigen::VectorXd& z) const { return a + b.dot(z) + 0.5 * z.dot(H * z); }
};

std::vector<std::vector<double>> design_points(std::size_t n) {  // in z ∈ [−1, 1]^n
  std::vector<std::vector<double>> pts;
  if (n <= 3) {
    std::size_t total = 1;
    for (std::size_t i = 0; i < n; ++i) total *= 3;
    for (std::size_t s = 0; s < total; ++s) {
      std::vector<double> z(n);
      std::size_t r = s;
      for (std::size_t i = 0; i < n; ++i, r /= 3) z[i] = static_cast<double>(r % 3) - 1.0;
      pts.push_back(z);
    }
    return pts;
  }
  pts.emplace_back(n, 0.0);  // composite: centre, axes, every pair's four corners
  for (std::size_t i = 0; i < n; ++i)
    for (double s : {-1.0, 1.0}) {
      std::vector<double> z(n, 0.0);
      z[i] = s;
      pts.push_back(z);
    }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (double si : {-1.0, 1.0})
        for (double sj : {-1.0, 1.0}) {
          std::vector<double> z(n, 0.0);
          z[i] = si;
          z[j] = sj;
          pts.push_back(z);
        }
  return pts;
}

Quadratic fit_quadratic(const std::vector<Eigen::VectorXd>& z, const std::vector<double>& f) {
  const std::size_t n = z.front().size();
  const std::size_t m = 1 + n + n * (n + 1) / 2;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(z.size()), static_cast<Eigen::Index>(m));
  Eigen::VectorXd y(static_cast<Eigen::Index>(z.size()));
  for (std::size_t k = 0; k < z.size(); ++k) {
    Eigen::Index c = 0;
    const auto r = static_cast<Eigen::Index>(k);
    A(r, c++) = 1.0;
    for (std::size_t i = 0; i < n; ++i) A(r, c++) = z[k][static_cast<Eigen::Index>(i)];
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i; j < n; ++j) {
        const double zi = z[k][static_cast<Eigen::Index>(i)], zj = z[k][static_cast<Eigen::Index>(j)];
        A(r, c++) = i == j ? 0.5 * zi * zi : zi * zj;
      }
    y(r) = f[k];
  }
  const Eigen::VectorXd coef = A.colPivHouseholderQr().solve(y);
  Quadratic q;
  q.n = n;
  q.a = coef(0);
  q.b = coef.segment(1, static_cast<Eigen::Index>(n));
  q.H = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  Eigen::Index c = 1 + static_cast<Eigen::Index>(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j) {
      const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
      q.H(ii, jj) = coef(c);
      q.H(jj, ii) = coef(c);
      ++c;
    }
  q.rms = std::sqrt((A * coef - y).squaredNorm() / static_cast<double>(z.size()));
  return q;
}

struct IpoptCtx {
  const Problem* p;
  const Quadratic* q;
  std::vector<double> c;
  double r;
  std::vector<std::size_t> active;  // constraint indices passed to Ipopt
  std::exception_ptr error;         // the first exception of a callback, rethrown after IpoptSolve
  std::vector<double> u(const Number* z) const {
    std::vector<double> u(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) u[i] = c[i] + r * z[i];
    return u;
  }
};

Bool ip_f(Index n, Number* x, Bool, Number* obj, UserDataPtr d) {
  const auto* c = static_cast<IpoptCtx*>(d);
  *obj = (*c->q)(Eigen::Map<const Eigen::VectorXd>(x, n));
  return TRUE;
}
Bool ip_grad_f(Index n, Number* x, Bool, Number* g, UserDataPtr d) {
  const auto* c = static_cast<IpoptCtx*>(d);
  const Eigen::Map<const Eigen::VectorXd> z(x, n);
  Eigen::Map<Eigen::VectorXd>(g, n) = c->q->b + c->q->H * z;
  return TRUE;
}
// Ipopt's C interface cannot carry an exception: a callback keeps the first one and reports a
// failed evaluation (FALSE), and ipopt_step rethrows it.
template <class F>
Bool capturing(IpoptCtx* c, F f) {
  try {
    f();
    return TRUE;
  } catch (...) {
    if (!c->error) c->error = std::current_exception();
    return FALSE;
  }
}

Bool ip_g(Index, Number* x, Bool, Index m, Number* g, UserDataPtr d) {
  auto* c = static_cast<IpoptCtx*>(d);
  return capturing(c, [&] {
    const auto all = c->p->constraints(c->u(x));
    for (Index i = 0; i < m; ++i) g[i] = all[c->active[static_cast<std::size_t>(i)]];
  });
}
Bool ip_jac_g(Index n, Number* x, Bool, Index m, Index, Index* iRow, Index* jCol, Number* values, UserDataPtr d) {
  if (values == nullptr) {
    Index k = 0;
    for (Index i = 0; i < m; ++i)
      for (Index j = 0; j < n; ++j, ++k) {
        iRow[k] = i;
        jCol[k] = j;
      }
    return TRUE;
  }
  auto* c = static_cast<IpoptCtx*>(d);
  return capturing(c, [&] {
    const double h = 1e-6;
    std::vector<double> zp(x, x + n), zm(x, x + n);
    for (Index j = 0; j < n; ++j) {
      zp[static_cast<std::size_t>(j)] = x[j] + h;
      zm[static_cast<std::size_t>(j)] = x[j] - h;
      const auto gp = c->p->constraints(c->u(zp.data())), gm = c->p->constraints(c->u(zm.data()));
      for (Index i = 0; i < m; ++i) {
        const std::size_t a = c->active[static_cast<std::size_t>(i)];
        values[i * n + j] = (gp[a] - gm[a]) / (2 * h);
      }
      zp[static_cast<std::size_t>(j)] = x[j];
      zm[static_cast<std::size_t>(j)] = x[j];
    }
  });
}

// Hessian of the Lagrangian: the surrogate's exact one; the constraints' curvature is neglected
// (the volume and mass constraints are linear in V0, the braking torque nearly linear in P0).
Bool ip_h(Index n, Number*, Bool, Number obj_factor, Index, Number*, Bool, Index, Index* iRow, Index* jCol,
          Number* values, UserDataPtr d) {
  Index k = 0;
  const auto* c = static_cast<IpoptCtx*>(d);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j <= i; ++j, ++k) {
      if (values == nullptr) {
        iRow[k] = i;
        jCol[k] = j;
      } else {
        values[k] = obj_factor * c->q->H(i, j);
      }
    }
  return TRUE;
}

struct IpoptStep {
  int status = 0;
  std::vector<double> u;
  double predicted = 0;
};

IpoptStep ipopt_step(const Problem& p, const Quadratic& q, const std::vector<double>& c, double r) {
  const auto n = static_cast<Index>(p.n());
  IpoptCtx ctx{&p, &q, c, r, {}, {}};
  const auto g0 = p.constraints(c);
  for (std::size_t i = 0; i < g0.size(); ++i) {
    const auto& k = p.study().constraints;
    const bool on = (i == 0 && k.braking_intensity > 0) || (i == 1 && std::isfinite(k.gas_volume_max_L)) ||
                    (i == 2 && std::isfinite(k.accumulator_mass_max_kg));
    if (on) ctx.active.push_back(i);
  }
  const auto m = static_cast<Index>(ctx.active.size());
  std::vector<Number> zl(static_cast<std::size_t>(n)), zu(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) {  // trust region ∩ [0, 1]
    const auto ii = static_cast<std::size_t>(i);
    zl[ii] = std::max(-1.0, (0.0 - c[ii]) / r);
    zu[ii] = std::min(1.0, (1.0 - c[ii]) / r);
  }
  std::vector<Number> gl(static_cast<std::size_t>(m), -1e19), gu(static_cast<std::size_t>(m), 0.0);
  IpoptProblem ip = CreateIpoptProblem(n, zl.data(), zu.data(), m, gl.data(), gu.data(), n * m, n * (n + 1) / 2, 0,
                                       ip_f, ip_g, ip_grad_f, ip_jac_g, ip_h);
  char pl[] = "print_level", sb[] = "sb", yes[] = "yes", tol[] = "tol", mi[] = "max_iter";
  AddIpoptIntOption(ip, pl, std::getenv("HHV_IPOPT_PRINT") ? std::atoi(std::getenv("HHV_IPOPT_PRINT")) : 0);
  AddIpoptStrOption(ip, sb, yes);
  AddIpoptNumOption(ip, tol, 1e-9);
  AddIpoptIntOption(ip, mi, 500);
  std::vector<Number> z(static_cast<std::size_t>(n), 0.0);
  for (Index i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    z[ii] = std::clamp(0.0, zl[ii], zu[ii]);
  }
  Number obj = 0;
  IpoptStep s;
  s.status = static_cast<int>(IpoptSolve(ip, z.data(), nullptr, &obj, nullptr, nullptr, nullptr, &ctx));
  FreeIpoptProblem(ip);
  if (ctx.error) std::rethrow_exception(ctx.error);
  s.u = ctx.u(z.data());
  for (auto& v : s.u) v = std::clamp(v, 0.0, 1.0);
  s.predicted = obj;
  return s;
}

std::vector<SurrogateRound> run_ipopt_surrogate(Problem& p) {
  const Study& s = p.study();
  const std::size_t n = p.n();
  std::vector<double> x0;
  for (const auto& v : s.variables) x0.push_back(v.start);
  std::vector<double> c = p.to_u(x0);
  double r = s.optimize.trust_radius;
  const double r_min = std::max(s.optimize.xtol_rel, 1e-4);
  const auto dz = design_points(n);
  std::vector<SurrogateRound> rounds;
  for (int k = 0; k < s.optimize.surrogate_rounds && r >= r_min; ++k) {
    p.set_run(k);
    // Sample the region (shifted inside [0, 1] where it sticks out), fit, step.
    std::vector<double> cc = c;
    for (std::size_t i = 0; i < n; ++i) cc[i] = std::clamp(c[i], std::min(r, 0.5), std::max(1 - r, 0.5));
    std::vector<std::vector<double>> us;
    for (const auto& zz : dz) {
      std::vector<double> u(n);
      for (std::size_t i = 0; i < n; ++i) u[i] = std::clamp(cc[i] + r * zz[i], 0.0, 1.0);
      us.push_back(u);
    }
    us.push_back(c);
    // The surrogate models the fuel alone (no penalty kink): Ipopt handles the constraints exactly.
    const auto f = p.eval_many(us, false);
    std::vector<char> ok(us.size());
    for (std::size_t j = 0; j < us.size(); ++j)
      ok[j] = Problem::violation(p.constraints(us[j])) <= kConstraintTolerance;
    std::vector<Eigen::VectorXd> z;
    std::vector<double> fz;
    for (std::size_t j = 0; j < us.size(); ++j) {
      Eigen::VectorXd v(static_cast<Eigen::Index>(n));
      for (std::size_t i = 0; i < n; ++i) v(static_cast<Eigen::Index>(i)) = (us[j][i] - c[i]) / r;
      z.push_back(v);
      fz.push_back(f[j]);
    }
    const Quadratic q = fit_quadratic(z, fz);
    const IpoptStep st = ipopt_step(p, q, c, r);
    const double fnew_raw = p.objective(st.u, false);
    const double fnew = Problem::violation(p.constraints(st.u)) <= kConstraintTolerance ? fnew_raw : INFINITY;
    SurrogateRound rd;
    rd.center_x = p.to_x(c);
    rd.new_x = p.to_x(st.u);
    rd.radius = r;
    rd.objective_center = f.back();
    rd.objective_new = fnew_raw;
    rd.predicted = st.predicted;
    rd.surrogate_rms = q.rms;
    rd.ipopt_status = st.status;
    double step = 0;
    for (std::size_t i = 0; i < n; ++i) step = std::max(step, std::abs(st.u[i] - c[i]));
    rd.step = step;
    const double pred = q(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n))) - st.predicted;
    rd.rho = pred > 0 ? (rd.objective_center - fnew) / pred : (fnew < rd.objective_center ? 1.0 : -1.0);
    // Safeguard against the DP's grid noise: a sample of the region better than both the centre
    // and Ipopt's point becomes the centre instead.
    std::size_t jb = f.size() - 1;  // the centre
    for (std::size_t j = 0; j < f.size(); ++j)
      if (ok[j] && f[j] < f[jb]) jb = j;
    std::vector<double> next = st.u;
    double fnext = fnew;
    if (f[jb] < fnew) {
      next = us[jb];
      fnext = f[jb];
    }
    if (fnext < rd.objective_center) {
      rd.accepted = fnext == fnew ? 1 : 2;
      c = next;
      if (rd.rho > 0.75 && step > 0.9 * r)
        r = std::min(2 * r, 0.5);
      else if (rd.rho < 0.25)
        r *= 0.5;
    } else {
      r *= 0.5;
    }
    rounds.push_back(rd);
    OptimizeProgress progress;
    progress.event = OptimizeEvent::kRound;
    progress.run = static_cast<std::size_t>(k);
    progress.dp_evaluations = p.dp_evaluations();
    progress.round = &rounds.back();
    p.report(progress);
    if (rd.accepted == 1 && step < r_min) break;
  }
  return rounds;
}

}  // namespace

void OptimizeOptions::validate() const {
  HHV_THROW_UNLESS(cores >= 0, "OptimizeOptions::cores = " + std::to_string(cores) +
                                   " must be >= 0 (0: the study's threads, else every core)");
}

OptimizeResult optimize(const Study& study, const OptimizeOptions& options) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  Problem p(study, options);
  const auto& o = study.optimize;
  OptimizeResult result;
  result.study_name = study.name;
  result.method = o.method;
  result.keys = p.evaluator().keys();
  const auto units = p.evaluator().column_units();  // the design keys' come first
  result.key_units.assign(units.begin(), units.begin() + static_cast<std::ptrdiff_t>(result.keys.size()));
  std::vector<double> x0;
  for (const auto& v : study.variables) x0.push_back(v.start);

  try {
    if (o.method == "nlopt" || o.method == "ipopt") {
      result.algorithm = o.method == "nlopt" ? o.algorithm : "ipopt on a quadratic surrogate, trust region";
      const StartSearch s = nearest_feasible(p, p.to_u(x0));
      if (s.start.empty()) {
        result.status = OptimizeStatus::kInfeasible;
        result.message = study.source +
                         ": no design within the variables' bounds meets the constraints (closest: " + s.closest + ")";
      } else if (o.method == "nlopt") {
        result.constraint_handling = native_constraints(o.algorithm) ? "native" : "exact penalty";
        result.optimizer_status = run_nlopt(p, o.algorithm, p.to_u(x0), o.max_evaluations);
      } else {
        result.rounds = run_ipopt_surrogate(p);
      }
    } else {  // pareto
      result.algorithm = o.algorithm;
      std::vector<double> u = p.to_u(x0);
      for (std::size_t e = 0; e < o.front_gas_volume_max_L.size(); ++e) {
        FrontPoint fp;
        fp.gas_volume_max_L = o.front_gas_volume_max_L[e];
        p.set_run(static_cast<int>(e));
        p.set_volume_limit(fp.gas_volume_max_L);
        // Warm start from the previous optimum, or the design nearest to it within the new limit.
        const StartSearch s = nearest_feasible(p, u);
        if (!s.start.empty()) {
          fp.optimizer_status = run_nlopt(p, o.algorithm, s.start, o.max_evaluations);
          fp.best = p.best(static_cast<int>(e));
          u = fp.best ? p.to_u(p.history()[*fp.best].x) : s.start;
        }
        result.front.push_back(fp);
        OptimizeProgress progress;
        progress.event = OptimizeEvent::kFrontPoint;
        progress.run = e;
        progress.dp_evaluations = p.dp_evaluations();
        progress.front_point = &result.front.back();
        progress.front_best = fp.best ? &p.history()[*fp.best] : nullptr;
        p.report(progress);
      }
      p.set_volume_limit(0);
      if (std::none_of(result.front.begin(), result.front.end(), [](const FrontPoint& f) { return f.best; })) {
        result.status = OptimizeStatus::kInfeasible;
        result.message = study.source + ": no point of the front meets the constraints";
      }
    }
  } catch (const Cancelled&) {
    result.status = OptimizeStatus::kCancelled;
  }

  result.best = p.best();
  if (result.status == OptimizeStatus::kSolved && !result.best) {
    result.status = OptimizeStatus::kInfeasible;
    result.message = study.source + ": no evaluated design meets the constraints with a feasible " +
                     (study.objective == ObjectiveKind::Rule ? "rule-based run (" : "DP (") +
                     std::to_string(p.dp_evaluations()) + " evaluations)";
  }
  result.dp_evaluations = p.dp_evaluations();
  result.history = p.take_history();
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace hhv::design
