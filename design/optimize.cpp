#include "design/optimize.hpp"

#include <IpStdCInterface.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <nlopt.hpp>
#include <random>

#include "core/error.hpp"
#include "core/result_file.hpp"
#include "core/vehicle_config.hpp"
#include "design/evaluate.hpp"
#include "design/point_table.hpp"
#include "design/sweep.hpp"

namespace hhv::design {
namespace {

constexpr double kInfeasibleObjective = 1e3;  // L/100 km given to optimizers where the DP is infeasible
// Constraint values are relative (g = available/required − 1, …): 1e-6 is 1 ppm, Ipopt's and
// COBYLA's feasibility tolerance; a design within it meets the constraint.
constexpr double kConstraintTol = 1e-6;

struct Eval {
  std::vector<double> x;  // design units
  PointMetrics m;
  double penalized = 0;
  int run = 0;
};

// The problem seen by every method: scaled variables, a memo of DP evaluations, the history.
class Problem {
 public:
  Problem(const Study& s, int cores) : st_(s), ev_(s), cores_(std::max(cores, 1)) {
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
    std::vector<std::vector<double>> todo;
    std::vector<std::size_t> where(us.size());
    std::map<std::vector<double>, std::size_t> fresh;
    for (std::size_t i = 0; i < us.size(); ++i) {
      const auto x = to_x(us[i]);
      if (memo_.count(x)) continue;
      auto [it, ins] = fresh.emplace(x, todo.size());
      if (ins) todo.push_back(x);
    }
    const auto res = evaluate_parallel(ev_, todo, cores_);
    for (std::size_t j = 0; j < todo.size(); ++j) {
      memo_[todo[j]] = res[j];
      std::string xs;
      for (std::size_t i = 0; i < todo[j].size(); ++i) xs += (i ? ", " : "") + format_number(todo[j][i]);
      std::fprintf(stderr, "hhv optimize: evaluation %zu (%s fuel) at (%s): %s L/100km\n", memo_.size(),
                   ev_.study().objective == ObjectiveKind::Rule ? "rule-based" : "DP", xs.c_str(),
                   res[j].feasible ? format_number(res[j].objective).c_str() : "infeasible");
    }
    std::vector<double> out;
    for (const auto& u : us) {
      const auto x = to_x(u);
      Eval e;
      e.x = x;
      e.m = memo_.at(x);
      if (eps_volume_ > 0) e.m.design.constraints[1] = e.m.design.gas_volume_L / eps_volume_ - 1.0;
      const double f = e.m.feasible ? e.m.objective : kInfeasibleObjective;
      e.penalized = f + st_.optimize.penalty * violation(e.m.design.constraints);
      e.run = run_;
      history_.push_back(e);
      out.push_back(penalize ? e.penalized : f);
    }
    return out;
  }
  void set_run(int r) { run_ = r; }
  void set_volume_limit(double eps_L) { eps_volume_ = eps_L; }
  const std::vector<Eval>& history() const { return history_; }
  /// Best evaluated point meeting the constraints within run `run` (−1: any); nullptr when none.
  const Eval* best(int run = -1) const {
    const Eval* b = nullptr;
    for (const auto& e : history_) {
      if (run >= 0 && e.run != run) continue;
      if (!e.m.feasible || !e.m.design.meets_constraints(kConstraintTol)) continue;
      if (!b || e.m.objective < b->m.objective) b = &e;
    }
    return b;
  }
  std::size_t dp_evaluations() const { return memo_.size(); }
  int cores() const { return cores_; }

 private:
  const Study& st_;
  Evaluator ev_;
  int cores_;
  std::vector<double> lo_, hi_;
  std::map<std::vector<double>, PointMetrics> memo_;
  std::vector<Eval> history_;
  int run_ = 0;
  double eps_volume_ = 0;
};

// Before any DP: the design nearest to u0 (scaled) meeting the cheap constraints — u0 itself when it
// does, else the nearest of a sample of the box. @throws InfeasibleError when no sample meets them.
std::vector<double> nearest_feasible(const Problem& p, const std::vector<double>& u0) {
  if (Problem::violation(p.constraints(u0)) == 0) return u0;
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
  if (!start.empty()) return start;
  const auto x = p.to_x(bu);
  const auto g = p.constraints(bu);
  std::string where;
  const auto& keys = p.evaluator().keys();
  for (std::size_t i = 0; i < x.size(); ++i) where += (i ? ", " : "") + keys[i] + " = " + format_number(x[i]);
  std::string viol;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i] > 0) viol += (viol.empty() ? "" : ", ") + constraint_names()[i] + " exceeded by " + format_number(100 * g[i]) + " %";
  throw InfeasibleError(p.study().source + ": no design within the variables' bounds meets the constraints (closest: " +
                        where + ": " + viol + ")");
}

nlopt::algorithm nlopt_algorithm(const std::string& name) {
  if (name == "LN_COBYLA") return nlopt::LN_COBYLA;
  if (name == "LN_BOBYQA") return nlopt::LN_BOBYQA;
  if (name == "LN_SBPLX") return nlopt::LN_SBPLX;
  if (name == "GN_DIRECT_L") return nlopt::GN_DIRECT_L;
  if (name == "GN_CRS2_LM") return nlopt::GN_CRS2_LM;
  return nlopt::GN_ISRES;
}
bool native_constraints(const std::string& name) { return name == "LN_COBYLA" || name == "GN_ISRES"; }

struct NloptCtx {
  Problem* p;
  bool penalize;
  std::size_t ci;
};
double nlopt_f(const std::vector<double>& u, std::vector<double>& /*grad*/, void* data) {
  auto* c = static_cast<NloptCtx*>(data);
  return c->p->objective(u, c->penalize);
}
double nlopt_g(const std::vector<double>& u, std::vector<double>& /*grad*/, void* data) {
  auto* c = static_cast<NloptCtx*>(data);
  return c->p->constraints(u)[c->ci];
}

struct NloptRun {
  std::string status;
  std::vector<double> u;
};

NloptRun run_nlopt(Problem& p, const std::string& alg, std::vector<double> u0, int max_eval) {
  const std::size_t n = p.n();
  nlopt::opt opt(nlopt_algorithm(alg), static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  const bool native = native_constraints(alg);
  NloptCtx fctx{&p, !native, 0};
  opt.set_min_objective(nlopt_f, &fctx);
  std::vector<NloptCtx> gctx;
  const auto g0 = p.constraints(u0);
  for (std::size_t i = 0; i < g0.size(); ++i) gctx.push_back({&p, false, i});
  if (native)
    for (auto& c : gctx) opt.add_inequality_constraint(nlopt_g, &c, 1e-9);
  opt.set_maxeval(max_eval);
  opt.set_xtol_rel(p.study().optimize.xtol_rel);
  if (alg == "LN_COBYLA" || alg == "LN_BOBYQA" || alg == "LN_SBPLX") opt.set_initial_step(0.1);
  NloptRun r;
  double f = 0;
  try {
    const nlopt::result res = opt.optimize(u0, f);
    switch (res) {
      case nlopt::SUCCESS: r.status = "success"; break;
      case nlopt::STOPVAL_REACHED: r.status = "stopval_reached"; break;
      case nlopt::FTOL_REACHED: r.status = "ftol_reached"; break;
      case nlopt::XTOL_REACHED: r.status = "xtol_reached"; break;
      case nlopt::MAXEVAL_REACHED: r.status = "maxeval_reached"; break;
      case nlopt::MAXTIME_REACHED: r.status = "maxtime_reached"; break;
      default: r.status = "failure"; break;
    }
  } catch (const nlopt::roundoff_limited&) {
    r.status = "roundoff_limited";
  } catch (const nlopt::forced_stop&) {
    throw;
  } catch (const std::runtime_error& e) {
    r.status = std::string("nlopt failure: ") + e.what();
  }
  r.u = u0;
  return r;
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
Bool ip_g(Index, Number* x, Bool, Index m, Number* g, UserDataPtr d) {
  const auto* c = static_cast<IpoptCtx*>(d);
  const auto all = c->p->constraints(c->u(x));
  for (Index i = 0; i < m; ++i) g[i] = all[c->active[static_cast<std::size_t>(i)]];
  return TRUE;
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
  const auto* c = static_cast<IpoptCtx*>(d);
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
  return TRUE;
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
  IpoptCtx ctx{&p, &q, c, r, {}};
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
  IpoptProblem ip = CreateIpoptProblem(n, zl.data(), zu.data(), m, gl.data(), gu.data(), n * m, n * (n + 1) / 2, 0, ip_f,
                                       ip_g, ip_grad_f, ip_jac_g, ip_h);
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
  s.u = ctx.u(z.data());
  for (auto& v : s.u) v = std::clamp(v, 0.0, 1.0);
  s.predicted = obj;
  return s;
}

struct Round {
  std::vector<double> center_u, step_u;
  double radius = 0, f_center = 0, f_new = 0, predicted = 0, rho = 0, rms = 0, step = 0;
  int status = 0, accepted = 0;
};

std::vector<Round> run_ipopt_surrogate(Problem& p) {
  const Study& s = p.study();
  const std::size_t n = p.n();
  std::vector<double> x0;
  for (const auto& v : s.variables) x0.push_back(v.start);
  std::vector<double> c = p.to_u(x0);
  double r = s.optimize.trust_radius;
  const double r_min = std::max(s.optimize.xtol_rel, 1e-4);
  const auto dz = design_points(n);
  std::vector<Round> rounds;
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
    for (std::size_t j = 0; j < us.size(); ++j) ok[j] = Problem::violation(p.constraints(us[j])) <= kConstraintTol;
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
    const double fnew = Problem::violation(p.constraints(st.u)) <= kConstraintTol ? fnew_raw : INFINITY;
    Round rd;
    rd.center_u = c;
    rd.step_u = st.u;
    rd.radius = r;
    rd.f_center = f.back();
    rd.f_new = fnew_raw;
    rd.predicted = st.predicted;
    rd.rms = q.rms;
    rd.status = st.status;
    double step = 0;
    for (std::size_t i = 0; i < n; ++i) step = std::max(step, std::abs(st.u[i] - c[i]));
    rd.step = step;
    const double pred = q(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n))) - st.predicted;
    rd.rho = pred > 0 ? (rd.f_center - fnew) / pred : (fnew < rd.f_center ? 1.0 : -1.0);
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
    if (fnext < rd.f_center) {
      rd.accepted = fnext == fnew ? 1 : 2;
      c = next;
      if (rd.rho > 0.75 && step > 0.9 * r) r = std::min(2 * r, 0.5);
      else if (rd.rho < 0.25) r *= 0.5;
    } else {
      r *= 0.5;
    }
    rounds.push_back(rd);
    std::fprintf(stderr, "hhv optimize: ipopt round %d: radius %.4g, centre %.6g, Ipopt's point %.6g L/100km, step %.4g, rho %.3g%s\n",
                 k, rd.radius, rd.f_center, fnew_raw, step, rd.rho,
                 rd.accepted == 1 ? "" : (rd.accepted == 2 ? " (best sample becomes the centre)" : " (rejected)"));
    if (rd.accepted == 1 && step < r_min) break;
  }
  return rounds;
}

PointTable history_table(const Problem& p) {
  PointTable t;
  const auto& keys = p.evaluator().keys();
  const auto& ev = p.evaluator();
  const auto ucols = ev.column_units();
  t.columns = {"eval", "run"};
  t.units = {"1", "1"};
  for (std::size_t i = 0; i < keys.size(); ++i) {
    t.columns.push_back(keys[i]);
    t.units.push_back(ucols[i]);
  }
  for (const char* c : {"objective_L_per_100km", "fuel_g", "feasible", "penalized_objective", "gas_volume_L",
                        "accumulator_mass_kg", "brake_margin", "meets_constraints"}) {
    t.columns.emplace_back(c);
    t.units.emplace_back(c == std::string("objective_L_per_100km") || c == std::string("penalized_objective")
                             ? "L/100km"
                             : (c == std::string("fuel_g") ? "g" : (c == std::string("gas_volume_L") ? "L" : (c == std::string("accumulator_mass_kg") ? "kg" : "1"))));
  }
  for (const auto& c : constraint_names()) {
    t.columns.push_back("g_" + c);
    t.units.emplace_back("1");
  }
  t.values.assign(t.columns.size(), {});
  std::size_t k = 0;
  for (const auto& e : p.history()) {
    std::vector<double> row{static_cast<double>(k++), static_cast<double>(e.run)};
    row.insert(row.end(), e.x.begin(), e.x.end());
    for (double v : {e.m.objective, e.m.fuel_g, e.m.feasible ? 1.0 : 0.0, e.penalized, e.m.design.gas_volume_L,
                     e.m.design.mass_proxy_kg, e.m.design.brake_margin, e.m.design.meets_constraints(kConstraintTol) ? 1.0 : 0.0})
      row.push_back(v);
    for (double g : e.m.design.constraints) row.push_back(g);
    for (std::size_t c = 0; c < row.size(); ++c) t.values[c].push_back(row[c]);
  }
  return t;
}

void add_best(Summary& sm, const Problem& p, const Eval* b, const std::string& pre) {
  if (!b) return;
  NamedValues x;
  const auto& keys = p.evaluator().keys();
  for (std::size_t i = 0; i < keys.size(); ++i) x.emplace_back(keys[i], b->x[i]);
  sm.add(pre + "_design", x, "key units");
  sm.add(pre + "_objective_L_per_100km", b->m.objective, "L/100km");
  sm.add(pre + "_fuel_g", b->m.fuel_g, "g");
  sm.add(pre + "_gas_volume_L", b->m.design.gas_volume_L, "L");
  sm.add(pre + "_accumulator_mass_kg", b->m.design.mass_proxy_kg, "kg");
  sm.add(pre + "_brake_margin", b->m.design.brake_margin, "1");
}

}  // namespace

Summary run_optimize(const Study& study, const std::filesystem::path& output, const std::string& command_line,
                     int cores) {
  const auto t0 = std::chrono::steady_clock::now();
  Problem p(study, cores);
  const auto& o = study.optimize;
  Summary sm;
  sm.add("study", study.name).add("method", o.method);
  std::vector<double> x0;
  for (const auto& v : study.variables) x0.push_back(v.start);
  PointTable rounds_table, front_table;

  if (o.method == "nlopt") {
    (void)nearest_feasible(p, p.to_u(x0));  // throws when no design meets the constraints
    sm.add("algorithm", o.algorithm);
    sm.add("constraint_handling", native_constraints(o.algorithm) ? "native" : "exact penalty");
    const NloptRun r = run_nlopt(p, o.algorithm, p.to_u(x0), o.max_evaluations);
    sm.add("status", r.status);
  } else if (o.method == "ipopt") {
    (void)nearest_feasible(p, p.to_u(x0));
    sm.add("algorithm", "ipopt on a quadratic surrogate, trust region");
    const auto rounds = run_ipopt_surrogate(p);
    const std::size_t n = p.n();
    const auto& keys = p.evaluator().keys();
    rounds_table.columns = {"round", "radius", "objective_center", "objective_new", "surrogate_predicted", "rho",
                            "surrogate_rms", "step", "ipopt_status", "accepted"};
    rounds_table.units = {"1", "1", "L/100km", "L/100km", "L/100km", "1", "L/100km", "1", "1", "1"};
    for (std::size_t i = 0; i < n; ++i) {
      rounds_table.columns.push_back("center." + keys[i]);
      rounds_table.columns.push_back("new." + keys[i]);
      rounds_table.units.push_back(p.evaluator().column_units()[i]);
      rounds_table.units.push_back(p.evaluator().column_units()[i]);
    }
    rounds_table.values.assign(rounds_table.columns.size(), {});
    for (std::size_t k = 0; k < rounds.size(); ++k) {
      const Round& rd = rounds[k];
      std::vector<double> row{static_cast<double>(k), rd.radius, rd.f_center, rd.f_new, rd.predicted, rd.rho, rd.rms,
                              rd.step, static_cast<double>(rd.status), static_cast<double>(rd.accepted)};
      const auto xc = p.to_x(rd.center_u), xn = p.to_x(rd.step_u);
      for (std::size_t i = 0; i < n; ++i) {
        row.push_back(xc[i]);
        row.push_back(xn[i]);
      }
      for (std::size_t c = 0; c < row.size(); ++c) rounds_table.values[c].push_back(row[c]);
    }
    sm.add("rounds", static_cast<long long>(rounds.size()));
    if (!rounds.empty()) {
      sm.add("final_radius", rounds.back().radius, "1").add("final_step", rounds.back().step, "1");
      sm.add("final_ipopt_status", static_cast<long long>(rounds.back().status));
    }
  } else {  // pareto
    sm.add("algorithm", o.algorithm);
    front_table.columns = {"eps_gas_volume_max_L"};
    front_table.units = {"L"};
    const auto& keys = p.evaluator().keys();
    for (std::size_t i = 0; i < keys.size(); ++i) {
      front_table.columns.push_back(keys[i]);
      front_table.units.push_back(p.evaluator().column_units()[i]);
    }
    for (const char* c : {"objective_L_per_100km", "fuel_g", "gas_volume_L", "accumulator_mass_kg", "found"}) front_table.columns.emplace_back(c);
    for (const char* u : {"L/100km", "g", "L", "kg", "1"}) front_table.units.emplace_back(u);
    front_table.values.assign(front_table.columns.size(), {});
    std::vector<double> u = p.to_u(x0);
    int found = 0;
    for (std::size_t e = 0; e < o.front_gas_volume_max_L.size(); ++e) {
      const double eps = o.front_gas_volume_max_L[e];
      p.set_run(static_cast<int>(e));
      p.set_volume_limit(eps);
      std::vector<double> row{eps};
      bool ok = true;
      try {
        // Warm start from the previous optimum, or the design nearest to it within the new limit.
        u = nearest_feasible(p, u);
      } catch (const InfeasibleError&) {
        ok = false;
      }
      const Eval* b = nullptr;
      if (ok) {
        const NloptRun r = run_nlopt(p, o.algorithm, u, o.max_evaluations);
        b = p.best(static_cast<int>(e));
        if (b) u = p.to_u(b->x);
        std::fprintf(stderr, "hhv optimize: front eps %.4g L: %s, %s\n", eps, r.status.c_str(),
                     b ? (format_number(b->m.objective) + " L/100km").c_str() : "no feasible point");
      }
      for (std::size_t i = 0; i < keys.size(); ++i) row.push_back(b ? b->x[i] : NAN);
      for (double v : {b ? b->m.objective : NAN, b ? b->m.fuel_g : NAN, b ? b->m.design.gas_volume_L : NAN,
                       b ? b->m.design.mass_proxy_kg : NAN, b ? 1.0 : 0.0})
        row.push_back(v);
      for (std::size_t c = 0; c < row.size(); ++c) front_table.values[c].push_back(row[c]);
      found += b != nullptr;
    }
    p.set_volume_limit(0);
    if (found == 0) throw InfeasibleError(study.source + ": no point of the front meets the constraints");
    sm.add("front_points", static_cast<long long>(found));
  }

  const Eval* best = p.best();
  if (!best)
    throw InfeasibleError(study.source + ": no evaluated design meets the constraints with a feasible " +
                          (study.objective == ObjectiveKind::Rule ? "rule-based run (" : "DP (") +
                          std::to_string(p.dp_evaluations()) + " evaluations)");
  add_best(sm, p, best, "best");
  sm.add("dp_evaluations", static_cast<long long>(p.dp_evaluations()));
  sm.add("history_entries", static_cast<long long>(p.history().size()));
  sm.add("wall_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), "s");

  ResultFile f(output, command_line, to_toml(load_vehicle(study.vehicle, study.set, study.data_dir)));
  write_point_table(f, "/history", history_table(p));
  if (!rounds_table.columns.empty()) write_point_table(f, "/rounds", rounds_table);
  if (!front_table.columns.empty()) write_point_table(f, "/front", front_table);
  f.write_attribute("/study", "study_toml", study.text);
  f.write_summary(sm);
  f.commit();
  return sm;
}

}  // namespace hhv::design
