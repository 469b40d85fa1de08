#include "design/sweep_table.hpp"

#include <cmath>
#include <string>

namespace hhv::design {
namespace {

PointTable table_of(const std::vector<std::string>& columns, const std::vector<std::string>& units,
                    const SweepResult& result, bool timing) {
  PointTable t;
  t.columns.push_back("point");
  t.units.push_back("1");
  t.columns.insert(t.columns.end(), columns.begin(), columns.end());
  t.units.insert(t.units.end(), units.begin(), units.end());
  t.values.assign(t.columns.size(), {});
  for (const auto& r : result.points) {
    const auto& values = timing ? r.timing : r.row;
    t.values[0].push_back(static_cast<double>(r.index));
    for (std::size_t c = 0; c < values.size(); ++c) t.values[c + 1].push_back(values[c]);
  }
  return t;
}

}  // namespace

PointTable points_table(const Evaluator& evaluator, const SweepResult& result) {
  PointTable t = table_of(evaluator.columns(), evaluator.column_units(), result, false);
  t.fingerprint = evaluator.study().fingerprint();
  return t;
}

PointTable timing_table(const Evaluator& evaluator, const SweepResult& result) {
  const std::vector<std::string> columns = evaluator.timing_columns();
  return table_of(columns, std::vector<std::string>(columns.size(), "s"), result, true);
}

Summary sweep_summary(const Evaluator& evaluator, const SweepResult& result) {
  const PointTable t = points_table(evaluator, result);
  const std::size_t rows = t.rows();
  const std::size_t objective = t.column("objective_L_per_100km"), meets = t.column("meets_constraints"),
                    feasible = t.column("feasible"), fuel = t.column("fuel_g");
  const auto is_feasible = [&](std::size_t i) { return t.values[feasible][i] == 1.0; };
  const auto meets_constraints = [&](std::size_t i) { return is_feasible(i) && t.values[meets][i] == 1.0; };
  // Lowest objective among the feasible rows (meeting the constraints too when `constrained`).
  const auto best = [&](bool constrained) {
    std::size_t b = rows;
    for (std::size_t i = 0; i < rows; ++i) {
      if (!(constrained ? meets_constraints(i) : is_feasible(i))) continue;
      if (b == rows || t.values[objective][i] < t.values[objective][b]) b = i;
    }
    return b;
  };

  Summary sm;
  sm.add("study", evaluator.study().name).add("points", static_cast<long long>(result.total));
  sm.add("points_resumed", static_cast<long long>(result.resumed));
  sm.add("points_computed", static_cast<long long>(result.computed));
  long long n_feasible = 0, n_meets = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    n_feasible += is_feasible(i);
    n_meets += meets_constraints(i);
  }
  sm.add("points_feasible", n_feasible).add("points_meeting_constraints", n_meets);
  const auto& keys = evaluator.keys();
  for (bool constrained : {false, true}) {
    const std::size_t b = best(constrained);
    if (b == rows) continue;
    const std::string prefix = constrained ? "best_constrained" : "best";
    NamedValues x;
    for (std::size_t d = 0; d < keys.size(); ++d) x.emplace_back(keys[d], t.values[d + 1][b]);
    sm.add(prefix + "_point", static_cast<long long>(t.values[0][b]));
    sm.add(prefix + "_design", x, "key units");
    sm.add(prefix + "_objective_L_per_100km", t.values[objective][b], "L/100km");
    sm.add(prefix + "_fuel_g", t.values[fuel][b], "g");
  }
  sm.add("wall_seconds", result.wall_seconds, "s");
  const PointTable timing = timing_table(evaluator, result);
  for (const char* part : {"setup", "dp", "rule"}) {  // timing columns <case>.setup_s, .dp_s, .rule_s
    const std::string suffix = std::string(".") + part + "_s";
    double total = 0;
    for (std::size_t c = 1; c < timing.columns.size(); ++c)
      if (timing.columns[c].ends_with(suffix))
        for (double v : timing.values[c]) total += std::isfinite(v) ? v : 0.0;
    sm.add(std::string(part) + "_seconds_total", total, "s");
  }
  sm.add("ranks", result.ranks).add("threads_outer", result.threads_outer).add("threads_inner", result.threads_inner);
  return sm;
}

}  // namespace hhv::design
