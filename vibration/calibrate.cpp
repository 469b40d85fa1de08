#include "vibration/calibrate.hpp"

#include <cmath>
#include <cstdint>
#include <map>
#include <nlopt.hpp>

#include "core/error.hpp"
#include "vibration/modal.hpp"

namespace hhv::vibration {
namespace {

struct Problem {
  const Network* prior;
  const CalibrationSpec* spec;
  std::vector<Inertia*> unused;
  // Parameter j → either an inertia (group g, member index) or a shaft.
  struct Param {
    bool is_inertia;
    std::size_t index;  // into network.inertias or network.shafts
    int group;
    double p0;
  };
  std::vector<Param> params;
  std::vector<std::vector<std::size_t>> group_members;  // inertia indices
  std::vector<std::vector<double>> group_scale;         // s_m relative to first member
  std::vector<double> group_total;                      // Σ J_m s_m² of the prior
  int evaluations = 0;

  Network build(const std::vector<double>& x) const {
    Network n = *prior;
    for (std::size_t j = 0; j < params.size(); ++j) {
      const double v = params[j].p0 * std::exp(x[j]);
      if (params[j].is_inertia) {
        n.inertias[params[j].index].inertia = v;
      } else {
        n.shafts[params[j].index].stiffness = v;
      }
    }
    for (std::size_t g = 0; g < group_members.size(); ++g) {
      double sum = 0.0;
      for (std::size_t m = 0; m < group_members[g].size(); ++m)
        sum += n.inertias[group_members[g][m]].inertia * group_scale[g][m] * group_scale[g][m];
      const double c = group_total[g] / sum;
      for (std::size_t idx : group_members[g]) n.inertias[idx].inertia *= c;
    }
    return n;
  }

  double fit_cost(const std::vector<double>& f) const {
    double cost = 0.0;
    const auto& t = spec->targets_Hz;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (std::isnan(t[k])) continue;
      if (k >= f.size()) return 1e6;
      const double d = std::log(f[k] / t[k]);
      cost += d * d;
    }
    return cost;
  }

  double cost(const std::vector<double>& x) {
    ++evaluations;
    const std::vector<double> f = flexible_frequencies_Hz(build(x), spec->keep_part_with);
    double c = fit_cost(f);
    for (double xi : x) c += spec->prior_weight * xi * xi;
    return c;
  }
};

double nlopt_cost(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  return static_cast<Problem*>(data)->cost(x);
}

// Deterministic uniform numbers in [−1, 1] (SplitMix64).
double unit(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return 2.0 * (static_cast<double>(z >> 11) / 9007199254740992.0) - 1.0;
}

}  // namespace

std::vector<double> table_4_3_targets_Hz() {
  return {std::nan(""), 14.2, 84.2, 138.8, 212.0, 325.9, 378.5, 437.7, 649.2, 904.7, 1145.3, 1710.2, 2084.7};
}

CalibrationSpec phhv14_spec(const Network& prior) {
  CalibrationSpec s;
  s.inertia_groups = {{"accessories", "crank1", "crank2", "crank3", "crank4", "flywheel"},
                      {"output", "driveshaft"},
                      {"hpm_takeoff", "pinion", "differential"}};
  s.free_shafts = prior.reduction_rigid_shafts;
  s.targets_Hz = table_4_3_targets_Hz();
  // The 1st frequency is lost from Table 4.3, but the thesis says the 6-DOF model retains the first
  // five: target the reduced model's own 1st (4.95 Hz in 1st gear), which keeps the couplings that
  // the reduction makes rigid actually stiff.
  s.targets_Hz[0] = flexible_frequencies_Hz(reduce(prior), s.keep_part_with).at(0);
  return s;
}

std::vector<double> flexible_frequencies_Hz(const Network& network, const std::string& keep_part_with) {
  AssembleOptions o;
  o.keep_part_with = keep_part_with;
  std::vector<double> f = damped_natural_frequencies_Hz(assemble(network, o));
  std::vector<double> flex;
  for (double v : f) {
    if (v > 0.0) flex.push_back(v);
  }
  return flex;
}

CalibrationResult calibrate(const Network& prior, const CalibrationSpec& spec) {
  Problem pb;
  pb.prior = &prior;
  pb.spec = &spec;
  std::map<std::string, std::size_t> inertia_index, shaft_index;
  for (std::size_t i = 0; i < prior.inertias.size(); ++i) inertia_index[prior.inertias[i].name] = i;
  for (std::size_t i = 0; i < prior.shafts.size(); ++i) shaft_index[prior.shafts[i].name] = i;

  // Member scales from the reduced model (all group members merge there).
  const System reduced = assemble(reduce(prior));
  for (std::size_t g = 0; g < spec.inertia_groups.size(); ++g) {
    std::vector<std::size_t> members;
    std::vector<double> scales;
    double total = 0.0;
    for (const auto& name : spec.inertia_groups[g]) {
      auto it = inertia_index.find(name);
      if (it == inertia_index.end()) throw InputError("calibrate: unknown inertia '" + name + "'");
      const int d = reduced.dof_of(name);
      double s = 0.0;
      for (std::size_t m = 0; m < reduced.members[static_cast<std::size_t>(d)].size(); ++m)
        if (reduced.members[static_cast<std::size_t>(d)][m] == name)
          s = reduced.member_scale[static_cast<std::size_t>(d)][m];
      members.push_back(it->second);
      scales.push_back(s);
      total += prior.inertias[it->second].inertia * s * s;
      pb.params.push_back({true, it->second, static_cast<int>(g), prior.inertias[it->second].inertia});
    }
    // Scales relative to the first member.
    const double s0 = scales.front();
    for (auto& s : scales) s /= s0;
    total /= s0 * s0;
    pb.group_members.push_back(members);
    pb.group_scale.push_back(scales);
    pb.group_total.push_back(total);
  }
  for (const auto& name : spec.free_shafts) {
    auto it = shaft_index.find(name);
    if (it == shaft_index.end()) throw InputError("calibrate: unknown shaft '" + name + "'");
    pb.params.push_back({false, it->second, -1, prior.shafts[it->second].stiffness});
  }

  const std::size_t n = pb.params.size();
  const double b = std::log(spec.bound_factor);
  std::vector<double> best_x(n, 0.0);
  CalibrationResult result;
  result.prior_frequencies_Hz = flexible_frequencies_Hz(prior, spec.keep_part_with);
  result.prior_cost = pb.fit_cost(result.prior_frequencies_Hz);
  double best = pb.cost(best_x);
  std::uint64_t rng = 20240607ULL;
  for (int start = 0; start <= spec.restarts; ++start) {
    std::vector<double> x(n, 0.0);
    if (start > 0) {
      for (auto& xi : x) xi = 0.5 * b * unit(rng);
    }
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(n));
    opt.set_lower_bounds(std::vector<double>(n, -b));
    opt.set_upper_bounds(std::vector<double>(n, b));
    opt.set_min_objective(nlopt_cost, &pb);
    opt.set_xtol_rel(1e-8);
    opt.set_ftol_abs(1e-12);
    opt.set_maxeval(spec.max_evaluations);
    opt.set_initial_step(std::vector<double>(n, 0.2));
    double value = 0.0;
    try {
      opt.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
      value = pb.cost(x);
    }
    if (value < best) {
      best = value;
      best_x = x;
    }
  }
  result.network = pb.build(best_x);
  result.network.name = "phhv14";
  result.frequencies_Hz = flexible_frequencies_Hz(result.network, spec.keep_part_with);
  result.cost = best;
  result.evaluations = pb.evaluations;
  return result;
}

}  // namespace hhv::vibration
