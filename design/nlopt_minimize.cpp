#include "design/nlopt_minimize.hpp"

#include <exception>
#include <nlopt.hpp>
#include <stdexcept>

namespace hhv::design {
namespace {

nlopt::algorithm nlopt_algorithm(const std::string& name) {
  if (name == "LN_COBYLA") return nlopt::LN_COBYLA;
  if (name == "LN_BOBYQA") return nlopt::LN_BOBYQA;
  if (name == "LN_SBPLX") return nlopt::LN_SBPLX;
  if (name == "GN_DIRECT_L") return nlopt::GN_DIRECT_L;
  if (name == "GN_CRS2_LM") return nlopt::GN_CRS2_LM;
  if (name == "GN_ISRES") return nlopt::GN_ISRES;
  throw std::invalid_argument("nlopt_minimize: unknown algorithm " + name);
}

bool local(const std::string& name) { return name.rfind("LN_", 0) == 0; }

struct Callback {
  const ScaledFunction* f;
  std::exception_ptr* error;
};

double call(const std::vector<double>& u, std::vector<double>& /*grad*/, void* data) {
  const auto* c = static_cast<Callback*>(data);
  try {
    return (*c->f)(u);
  } catch (...) {
    if (!*c->error) *c->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

}  // namespace

const std::vector<std::string>& nlopt_algorithm_names() {
  static const std::vector<std::string> names{"LN_COBYLA",   "LN_BOBYQA",  "LN_SBPLX",
                                              "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES"};
  return names;
}

bool native_constraints(const std::string& name) { return name == "LN_COBYLA" || name == "GN_ISRES"; }

std::string nlopt_minimize(const NloptRunOptions& o, std::vector<double> u0, const ScaledFunction& objective,
                           const std::vector<ScaledFunction>& constraints) {
  const std::size_t n = u0.size();
  nlopt::opt opt(nlopt_algorithm(o.algorithm), static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  std::exception_ptr error;
  Callback fctx{&objective, &error};
  opt.set_min_objective(call, &fctx);
  std::vector<Callback> gctx;
  for (const auto& g : constraints) gctx.push_back({&g, &error});
  if (native_constraints(o.algorithm))
    for (auto& c : gctx) opt.add_inequality_constraint(call, &c, 1e-9);
  opt.set_maxeval(o.max_evaluations);
  opt.set_xtol_rel(o.xtol_rel);
  if (local(o.algorithm)) opt.set_initial_step(o.initial_step);
  nlopt::srand(o.seed);
  std::string status;
  double f = 0;
  try {
    switch (opt.optimize(u0, f)) {
      case nlopt::SUCCESS: status = "success"; break;
      case nlopt::STOPVAL_REACHED: status = "stopval_reached"; break;
      case nlopt::FTOL_REACHED: status = "ftol_reached"; break;
      case nlopt::XTOL_REACHED: status = "xtol_reached"; break;
      case nlopt::MAXEVAL_REACHED: status = "maxeval_reached"; break;
      case nlopt::MAXTIME_REACHED: status = "maxtime_reached"; break;
      default: status = "failure"; break;
    }
  } catch (const nlopt::roundoff_limited&) {
    status = "roundoff_limited";
  } catch (const nlopt::forced_stop&) {
    status = "forced_stop";
  } catch (const std::runtime_error& e) {
    status = std::string("nlopt failure: ") + e.what();
  }
  if (error) std::rethrow_exception(error);
  return status;
}

}  // namespace hhv::design
