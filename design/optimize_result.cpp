#include "design/optimize_result.hpp"

#include <cmath>

namespace hhv::design {
namespace {

void add_column(PointTable& t, std::string name, std::string units) {
  t.columns.push_back(std::move(name));
  t.units.push_back(std::move(units));
}

void add_row(PointTable& t, const std::vector<double>& row) {
  if (t.values.empty()) t.values.assign(t.columns.size(), {});
  for (std::size_t c = 0; c < row.size(); ++c) t.values[c].push_back(row[c]);
}

void add_best(Summary& sm, const OptimizeResult& r, const OptimizeEvaluation& b, const std::string& prefix) {
  NamedValues x;
  for (std::size_t i = 0; i < r.keys.size(); ++i) x.emplace_back(r.keys[i], b.x[i]);
  sm.add(prefix + "_design", x, "key units");
  sm.add(prefix + "_objective_L_per_100km", b.metrics.objective, "L/100km");
  sm.add(prefix + "_fuel_g", b.metrics.fuel_g, "g");
  sm.add(prefix + "_gas_volume_L", b.metrics.design.gas_volume_L, "L");
  sm.add(prefix + "_accumulator_mass_kg", b.metrics.design.mass_proxy_kg, "kg");
  sm.add(prefix + "_brake_margin", b.metrics.design.brake_margin, "1");
}

}  // namespace

PointTable history_table(const OptimizeResult& r) {
  PointTable t;
  add_column(t, "eval", "1");
  add_column(t, "run", "1");
  for (std::size_t i = 0; i < r.keys.size(); ++i) add_column(t, r.keys[i], r.key_units[i]);
  const std::pair<const char*, const char*> metrics[] = {{"objective_L_per_100km", "L/100km"},
                                                         {"fuel_g", "g"},
                                                         {"feasible", "1"},
                                                         {"penalized_objective", "L/100km"},
                                                         {"gas_volume_L", "L"},
                                                         {"accumulator_mass_kg", "kg"},
                                                         {"brake_margin", "1"},
                                                         {"meets_constraints", "1"}};
  for (const auto& [name, units] : metrics) add_column(t, name, units);
  for (const auto& c : constraint_names()) add_column(t, "g_" + c, "1");
  t.values.assign(t.columns.size(), {});
  std::size_t k = 0;
  for (const auto& e : r.history) {
    const PointMetrics& m = e.metrics;
    std::vector<double> row{static_cast<double>(k++), static_cast<double>(e.run)};
    row.insert(row.end(), e.x.begin(), e.x.end());
    for (double v :
         {m.objective, m.fuel_g, m.feasible ? 1.0 : 0.0, e.penalized, m.design.gas_volume_L, m.design.mass_proxy_kg,
          m.design.brake_margin, m.design.meets_constraints(kConstraintTolerance) ? 1.0 : 0.0})
      row.push_back(v);
    row.insert(row.end(), m.design.constraints.begin(), m.design.constraints.end());
    add_row(t, row);
  }
  return t;
}

PointTable rounds_table(const OptimizeResult& r) {
  PointTable t;
  const std::pair<const char*, const char*> fields[] = {{"round", "1"},
                                                        {"radius", "1"},
                                                        {"objective_center", "L/100km"},
                                                        {"objective_new", "L/100km"},
                                                        {"surrogate_predicted", "L/100km"},
                                                        {"rho", "1"},
                                                        {"surrogate_rms", "L/100km"},
                                                        {"step", "1"},
                                                        {"ipopt_status", "1"},
                                                        {"accepted", "1"}};
  for (const auto& [name, units] : fields) add_column(t, name, units);
  for (std::size_t i = 0; i < r.keys.size(); ++i) {
    add_column(t, "center." + r.keys[i], r.key_units[i]);
    add_column(t, "new." + r.keys[i], r.key_units[i]);
  }
  t.values.assign(t.columns.size(), {});
  for (std::size_t k = 0; k < r.rounds.size(); ++k) {
    const SurrogateRound& rd = r.rounds[k];
    std::vector<double> row{static_cast<double>(k),
                            rd.radius,
                            rd.objective_center,
                            rd.objective_new,
                            rd.predicted,
                            rd.rho,
                            rd.surrogate_rms,
                            rd.step,
                            static_cast<double>(rd.ipopt_status),
                            static_cast<double>(rd.accepted)};
    for (std::size_t i = 0; i < r.keys.size(); ++i) {
      row.push_back(rd.center_x[i]);
      row.push_back(rd.new_x[i]);
    }
    add_row(t, row);
  }
  return t;
}

PointTable front_table(const OptimizeResult& r) {
  PointTable t;
  add_column(t, "eps_gas_volume_max_L", "L");
  for (std::size_t i = 0; i < r.keys.size(); ++i) add_column(t, r.keys[i], r.key_units[i]);
  const std::pair<const char*, const char*> metrics[] = {{"objective_L_per_100km", "L/100km"},
                                                         {"fuel_g", "g"},
                                                         {"gas_volume_L", "L"},
                                                         {"accumulator_mass_kg", "kg"},
                                                         {"found", "1"}};
  for (const auto& [name, units] : metrics) add_column(t, name, units);
  t.values.assign(t.columns.size(), {});
  for (const auto& f : r.front) {
    const OptimizeEvaluation* b = f.best ? &r.history[*f.best] : nullptr;
    std::vector<double> row{f.gas_volume_max_L};
    for (std::size_t i = 0; i < r.keys.size(); ++i) row.push_back(b ? b->x[i] : NAN);
    for (double v :
         {b ? b->metrics.objective : NAN, b ? b->metrics.fuel_g : NAN, b ? b->metrics.design.gas_volume_L : NAN,
          b ? b->metrics.design.mass_proxy_kg : NAN, b ? 1.0 : 0.0})
      row.push_back(v);
    add_row(t, row);
  }
  return t;
}

Summary optimize_summary(const OptimizeResult& r) {
  Summary sm;
  sm.add("study", r.study_name).add("method", r.method);
  sm.add("algorithm", r.algorithm);
  if (r.method == "nlopt") {
    sm.add("constraint_handling", r.constraint_handling);
    sm.add("status", r.optimizer_status);
  } else if (r.method == "ipopt") {
    sm.add("rounds", static_cast<long long>(r.rounds.size()));
    if (!r.rounds.empty()) {
      sm.add("final_radius", r.rounds.back().radius, "1").add("final_step", r.rounds.back().step, "1");
      sm.add("final_ipopt_status", static_cast<long long>(r.rounds.back().ipopt_status));
    }
  } else {
    long long found = 0;
    for (const auto& f : r.front) found += f.best.has_value();
    sm.add("front_points", found);
  }
  if (r.best) add_best(sm, r, r.history[*r.best], "best");
  sm.add("dp_evaluations", static_cast<long long>(r.dp_evaluations));
  sm.add("history_entries", static_cast<long long>(r.history.size()));
  sm.add("wall_seconds", r.wall_seconds, "s");
  return sm;
}

}  // namespace hhv::design
