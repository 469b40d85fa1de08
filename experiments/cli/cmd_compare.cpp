// `hhv compare --cycle X [--mass KG | --mass-sweep LO:HI:N] [-o FILE.h5] [--json]`: the Table 3.1
// analogue — the original truck and the PHHV, each by DP and by the rule-based EMS on the same
// plant (controllers/ems_case.hpp), their fuel, the PHHV's reduction and the rule-vs-DP gaps;
// with --mass-sweep the same per mass (Fig. 3.19). Fuel of PHHV runs is corrected to the initial
// pressure by eq (3.17). Fractions, not percent, in JSON and HDF5. energy_audit.<run> is each run's
// energy audit (controllers/energy_audit.hpp).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>

#include "controllers/gap_decomposition.hpp"
#include "core/error.hpp"
#include "core/table.hpp"
#include "core/units.hpp"
#include "design/sweep.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/progress_bar.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/ems_reports.hpp"

namespace hhv::cli {
namespace {

struct CompareCommand {
  VehicleOptions vehicle;
  CycleOptions cycle;
  OutputOptions output;
  EmsCliOptions ems_cli;
  ctl::EmsOptions ems;  // ems_cli resolved
  std::string original = "original";
  std::string mass_sweep;
  std::vector<std::string> strategies = {"rule"};  // the PHHV's practical strategies besides the DP
  bool decompose = false;                          // --decompose: each strategy's gap in parts
};

using Point = experiments::CompareReport;

Point compare_at(const CompareCommand& cmd, const DriveCycle& cycle, std::optional<double> mass, bool keep_runs) {
  VehicleOptions hv = cmd.vehicle, ov;
  if (mass) hv.mass_kg = mass;
  const VehicleConfig hybrid = hv.load();
  ov.vehicle = cmd.original;
  ov.mass_kg = hybrid.vehicle.mass;
  ov.data_dir = cmd.vehicle.data_dir;
  return experiments::compare_report(hybrid, ov.load(), cycle, cmd.ems, cmd.strategies, keep_runs, cmd.decompose);
}

// The sweep's masses as the design sweeps run their points: as many at once as there are
// threads (design::split_threads), each DP on the threads left; the results in mass order and
// the DP's bits the same for any thread count, so the sweep's are too. Each point reports when
// done; the DP's progress bar is per solve and stays off.
std::vector<Point> compare_masses(const CompareCommand& cmd, const DriveCycle& cycle, const std::vector<double>& masses) {
  int outer = 1, inner = 1;
  design::split_threads(cmd.ems.threads > 0 ? cmd.ems.threads : omp_get_max_threads(), masses.size(), outer, inner);
  CompareCommand per_point = cmd;
  per_point.ems.threads = inner;
  per_point.ems.dp_progress = nullptr;
  std::vector<std::optional<Point>> points(masses.size());
  std::vector<std::exception_ptr> errors(masses.size());
  std::size_t done = 0;
#pragma omp parallel for schedule(dynamic) num_threads(outer)
  for (std::size_t i = 0; i < masses.size(); ++i) {
    try {
      points[i] = compare_at(per_point, cycle, masses[i], false);
    } catch (...) {
      errors[i] = std::current_exception();
    }
#pragma omp critical(compare_progress)
    if (!quiet())
      std::fprintf(stderr, "hhv compare: %s at %.0f kg done (%zu/%zu)\n", cycle.name().c_str(), masses[i], ++done,
                   masses.size());
  }
  std::vector<Point> out;
  for (std::size_t i = 0; i < masses.size(); ++i) {
    if (errors[i]) std::rethrow_exception(errors[i]);  // the lightest mass's error first
    out.push_back(std::move(*points[i]));
  }
  return out;
}

void print_table(const Point& p) {
  std::cout.flush();
  std::printf("\n%-16s %10s %10s %12s\n", "fuel [g]", "original", "PHHV", "reduction_%");
  std::printf("%-16s %10.1f %10.1f %12.2f\n", "DP", p.original_dp, p.phhv_dp, 100.0 * p.reduction_dp);
  std::printf("%-16s %10.1f %10.1f %12.2f\n", "rule-based", p.original_rule, p.phhv_rule, 100.0 * p.reduction_rule);
  std::printf("%-16s %10.2f %10.2f\n", "rule vs DP [%]", 100.0 * p.gap_original, 100.0 * p.gap_phhv);
  auto l100 = [&](double g) { return units::fuel_L_per_100km(g * 1e-3, p.distance_m); };
  std::printf("%-16s %10.2f %10.2f\n", "DP [L/100km]", l100(p.original_dp), l100(p.phhv_dp));
  std::printf("%-16s %10.2f %10.2f\n", "rule [L/100km]", l100(p.original_rule), l100(p.phhv_rule));
  std::printf(
      "PHHV rule-based: %.1f g before the eq (3.17) correction, HPA end pressure %.2f MPa; DP to the same end "
      "pressure %.1f g (lower bound %s); braking recovery %.1f %%\n",
      p.phhv_rule_raw, p.phhv_rule_p_final, p.phhv_dp_same_end, p.lower_bound ? "holds" : "VIOLATED",
      100.0 * p.recovery_rate);
  if (!p.decompositions.empty()) {
    std::printf("\n%-12s %8s %8s %8s %8s %8s %8s %8s  (%% of the DP with braking ideal; b: the strategy's)\n",
                "gap", "braking", "p_end", "gears", "alloc", "rest", "total", "b");
    for (const auto& [name, d] : p.decompositions) {
      const double b = 100.0 / d.dp_ideal;
      std::printf("%-12s %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %8s%s%s\n", name.c_str(), b * d.braking_constraint,
                  b * d.end_pressure_valuation, b * d.gear_choice, b * d.traction_allocation, b * d.remainder,
                  b * d.total, to_string(d.braking), d.note.empty() ? "" : "  ", d.note.c_str());
    }
  }
  std::fflush(stdout);
}

std::vector<double> parse_sweep(const std::string& s) {
  double lo = 0, hi = 0;
  int n = 0;
  char tail = 0;
  HHV_THROW_UNLESS(std::sscanf(s.c_str(), "%lf:%lf:%d%c", &lo, &hi, &n, &tail) == 3 && std::isfinite(lo) &&
                       std::isfinite(hi) && lo > 0 && hi >= lo && n >= 1 && n <= 1000,
                   "--mass-sweep = " + s + " must be LO:HI:N with 0 < LO <= HI and 1 <= N <= 1000 (e.g. 3300:10700:9)");
  return n == 1 ? std::vector<double>{lo} : linspace(lo, hi, static_cast<std::size_t>(n));
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto* cc =
      app.add_subcommand("compare", "Original vs PHHV, DP vs rule-based EMS on the same plant (Table 3.1, Fig. 3.19)");
  auto cmd = std::make_shared<CompareCommand>();
  cmd->vehicle.add_to(*cc);
  cmd->cycle.add_to(*cc);
  cmd->output.add_to(*cc);
  cc->add_option("--original", cmd->original, "the vehicle without hydraulics (preset or file, same mass)")
      ->capture_default_str();
  cc->add_option("--mass-sweep", cmd->mass_sweep, "LO:HI:N masses [kg] (Fig. 3.19), e.g. 3300:10700:9");
  cc->add_option("--strategies", cmd->strategies,
                 "the PHHV's practical strategies, comma-separated: rule (always run), rule-opt, ecms, aecms, mpc; each adds "
                 "phhv_<s>_g and gap_<s> (against the DP)")
      ->delimiter(',')
      ->check(CLI::IsMember(ctl::strategy_names()))
      ->capture_default_str();
  cc->add_flag("--decompose", cmd->decompose,
               "split each strategy's gap into braking constraint, end-pressure valuation, gear choice, traction "
               "allocation and remainder (gap_decomposition.<s>; three to four more DP runs per strategy)");
  cmd->ems_cli.add_to(*cc);
  cc->callback([cmd] {
    if (!cmd->output.output.empty()) check_output_path(cmd->output.output);
    cmd->ems = cmd->ems_cli.resolved();
    HHV_THROW_UNLESS(cmd->mass_sweep.empty() || !cmd->vehicle.mass_kg, "give --mass or --mass-sweep, not both");
    const DriveCycle cycle = cmd->cycle.load(cmd->vehicle.data_dir);
    if (cmd->mass_sweep.empty()) {
      const Point p = compare_at(*cmd, cycle, std::nullopt, !cmd->output.output.empty());
      if (!cmd->output.output.empty()) {
        ResultFile f(cmd->output.output, command_line(), to_toml(p.phhv_case->vehicle));
        experiments::write_compare_report(f, p, cycle);
        f.write_summary(p.summary);
        f.commit();
      }
      print_summary(std::cout, p.summary, cmd->output.json);
      if (!cmd->output.json) print_table(p);
      return;
    }
    const std::vector<double> masses = parse_sweep(cmd->mass_sweep);
    const std::vector<Point> pts = compare_masses(*cmd, cycle, masses);
    const char* keys[] = {"mass_kg",      "original_dp_g",  "original_rule_g", "phhv_dp_g",    "phhv_rule_g",
                          "reduction_dp", "reduction_rule", "gap_phhv",        "gap_original", "recovery_rate"};
    const auto values = [](const Point& p) {
      return std::vector<double>{p.mass,         p.original_dp,    p.original_rule, p.phhv_dp,      p.phhv_rule,
                                 p.reduction_dp, p.reduction_rule, p.gap_phhv,      p.gap_original, p.recovery_rate};
    };
    Summary s("compare");
    s.add("cycle", cycle.name()).add("points", static_cast<long long>(pts.size()));
    bool all = true;
    for (const auto& p : pts) all = all && p.lower_bound;
    s.add("lower_bound_holds", all);
    if (!cmd->output.output.empty()) {
      ResultFile f(cmd->output.output, command_line(), to_toml(cmd->vehicle.load()));
      for (std::size_t c = 0; c < std::size(keys); ++c) {
        std::vector<double> col;
        for (const auto& p : pts) col.push_back(values(p)[c]);
        const std::string k = keys[c];
        const std::string u = k == "mass_kg" ? "kg" : (k.size() > 2 && k.substr(k.size() - 2) == "_g" ? "g" : "1");
        f.write_dataset("/points/" + k, col, {col.size()}, u);
      }
      f.write_summary(s);
      f.commit();
    }
    if (cmd->output.json) {
      nlohmann::ordered_json j = to_json(s);
      j["points"] = nlohmann::ordered_json::array();
      for (const auto& p : pts) j["points"].push_back(to_json(p.summary));
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::printf("%-9s %12s %12s %10s %10s %8s %8s %8s %8s\n", "mass_kg", "orig_dp_g", "orig_rule_g", "phhv_dp_g",
                "phhv_rule_g", "red_dp%", "red_rul%", "gap_h%", "gap_o%");
    for (const auto& p : pts)
      std::printf("%-9.0f %12.1f %12.1f %10.1f %10.1f %8.2f %8.2f %8.2f %8.2f\n", p.mass, p.original_dp,
                  p.original_rule, p.phhv_dp, p.phhv_rule, 100 * p.reduction_dp, 100 * p.reduction_rule,
                  100 * p.gap_phhv, 100 * p.gap_original);
    std::printf("lower bound (DP <= rule on the same plant) %s at every mass\n", all ? "holds" : "VIOLATED");
  });
}

}  // namespace hhv::cli
