// `hhv compare --cycle X [--mass KG | --mass-sweep LO:HI:N] [-o FILE.h5] [--json]`: the Table 3.1
// analogue — the original truck and the PHHV, each by DP and by the rule-based EMS on the same
// plant (controllers/ems_case.hpp), their fuel, the PHHV's reduction and the rule-vs-DP gaps;
// with --mass-sweep the same per mass (Fig. 3.19). Fuel of PHHV runs is corrected to the initial
// pressure by eq (3.17). Fractions, not percent, in JSON and HDF5. energy_audit.<run> is each run's
// energy audit (controllers/energy_audit.hpp).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "controllers/gap_decomposition.hpp"
#include "core/error.hpp"
#include "core/table.hpp"
#include "core/units.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/run_output.hpp"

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

struct Point {
  Summary summary{"compare"};
  double mass = 0;
  double original_dp = 0, original_rule = 0, phhv_dp = 0, phhv_rule = 0;  // g
  double reduction_dp = 0, reduction_rule = 0, gap_phhv = 0, gap_original = 0;
  double phhv_rule_raw = 0, phhv_rule_p_final = 0, phhv_dp_same_end = 0, recovery_rate = 0;
  bool lower_bound = true;
  double distance_m = 0;
  std::vector<std::pair<std::string, ctl::GapDecomposition>> decompositions;  // --decompose
};

struct Outputs {  // kept for -o of a single comparison
  std::unique_ptr<ctl::EmsCase> orig, phhv;
  ctl::EvaluatedRun orig_dp, orig_rule, phhv_dp, phhv_rule;
  std::unique_ptr<ctl::ShiftSchedule> orig_schedule, phhv_schedule;
};

Point compare_at(const CompareCommand& cmd, const DriveCycle& cycle, std::optional<double> mass, Outputs* keep) {
  VehicleOptions hv = cmd.vehicle, ov;
  if (mass) hv.mass_kg = mass;
  const VehicleConfig hybrid = hv.load();
  ov.vehicle = cmd.original;
  ov.mass_kg = hybrid.vehicle.mass;
  ov.data_dir = cmd.vehicle.data_dir;
  const VehicleConfig original = ov.load();
  auto co = std::make_unique<ctl::EmsCase>(original, cycle, cmd.ems);
  auto ch = std::make_unique<ctl::EmsCase>(hybrid, cycle, cmd.ems);
  HHV_THROW_UNLESS(ch->plant.has_hydraulics(), "--vehicle " + cmd.vehicle.vehicle + " has no hydraulic drive");
  HHV_THROW_UNLESS(!co->plant.has_hydraulics(), "--original " + cmd.original + " must be a vehicle of kind 'original'");
  ctl::EvaluatedRun odp = require_completed(ctl::solve_dp(*co, cmd.ems));
  const ctl::ShiftSchedule os = ctl::make_schedule(*co, cmd.ems, &odp);
  ctl::EvaluatedRun orule = require_completed(ctl::simulate_rule(*co, cmd.ems, os));
  ctl::EvaluatedRun hdp = require_completed(ctl::solve_dp(*ch, cmd.ems));
  const ctl::ShiftSchedule hs = ctl::make_schedule(*ch, cmd.ems, &hdp);
  ctl::EvaluatedRun hrule = require_completed(ctl::simulate_rule(*ch, cmd.ems, hs));
  const double pend = hrule.metrics.p_final;
  const ctl::EvaluatedRun same = require_completed(ctl::solve_dp(*ch, cmd.ems, pend));

  Point p;
  p.mass = hybrid.vehicle.mass;
  p.distance_m = cycle.statistics().distance_m;
  p.original_dp = odp.metrics.fuel * 1e3;
  p.original_rule = orule.metrics.fuel * 1e3;
  p.phhv_dp = hdp.metrics.fuel_corrected * 1e3;
  p.phhv_rule = hrule.metrics.fuel_corrected * 1e3;
  p.reduction_dp = 1.0 - p.phhv_dp / p.original_dp;
  p.reduction_rule = 1.0 - p.phhv_rule / p.original_rule;
  p.gap_phhv = p.phhv_rule / p.phhv_dp - 1.0;
  p.gap_original = p.original_rule / p.original_dp - 1.0;
  p.phhv_rule_raw = hrule.metrics.fuel * 1e3;
  p.phhv_rule_p_final = pend / 1e6;
  p.phhv_dp_same_end = same.metrics.fuel * 1e3;
  p.recovery_rate = hrule.metrics.recovery_rate;
  p.lower_bound = p.phhv_dp_same_end <= p.phhv_rule_raw && p.original_dp <= p.original_rule;
  Summary& s = p.summary;
  s.add("cycle", cycle.name()).add("mass_kg", p.mass, "kg");
  s.add("original_dp_g", p.original_dp, "g").add("original_rule_g", p.original_rule, "g");
  s.add("phhv_dp_g", p.phhv_dp, "g").add("phhv_rule_g", p.phhv_rule, "g");
  s.add("reduction_dp", p.reduction_dp, "1").add("reduction_rule", p.reduction_rule, "1");
  s.add("gap_phhv", p.gap_phhv, "1").add("gap_original", p.gap_original, "1");
  s.add("phhv_dp_raw_g", hdp.metrics.fuel * 1e3, "g").add("phhv_dp_p_final_MPa", hdp.metrics.p_final / 1e6, "MPa");
  s.add("phhv_rule_raw_g", p.phhv_rule_raw, "g").add("phhv_rule_p_final_MPa", p.phhv_rule_p_final, "MPa");
  s.add("phhv_rule_equivalent_fuel_g", hrule.metrics.equivalent_fuel * 1e3, "g");
  s.add("phhv_rule_hpm_mean_efficiency", hrule.metrics.hpm_mean_efficiency, "1");
  s.add("phhv_rule_engine_mean_bsfc_g_per_kWh", hrule.metrics.engine_mean_bsfc / units::kGramPerKWhToKgPerJ, "g/kWh");
  s.add("phhv_dp_same_end_g", p.phhv_dp_same_end, "g");
  s.add("phhv_dp_same_end_p_final_MPa", same.metrics.p_final / 1e6, "MPa");
  s.add("lower_bound_holds", p.lower_bound);
  s.add("braking_energy_kWh", units::J_to_kWh(hrule.metrics.braking_energy), "kWh");
  s.add("recovered_energy_kWh", units::J_to_kWh(hrule.metrics.recovered_energy), "kWh");
  s.add("recovery_rate", p.recovery_rate, "1");
  s.add("braking_energy_hpm_range_kWh", units::J_to_kWh(hrule.metrics.braking_energy_hpm_range), "kWh");
  s.add("recovery_rate_hpm_range", hrule.metrics.recovery_rate_hpm_range, "1");
  s.add("hpm_eff_above_075_share", hrule.metrics.hpm_eff_above_075_share, "1");
  s.add("shift_count_phhv_rule", static_cast<long long>(hrule.metrics.shift_count));
  s.add("shift_count_original_rule", static_cast<long long>(orule.metrics.shift_count));
  s.add("capped_steps", static_cast<long long>(hrule.metrics.capped_steps));
  s.add("schedule", hs.name());
  s.add("dp_seconds", odp.solve_seconds + hdp.solve_seconds + same.solve_seconds, "s");
  // one energy audit per run, named as the fuel keys name the runs
  s.add("energy_audit.original_dp", ctl::energy_audit_values(odp.metrics.audit), "");
  s.add("energy_audit.original_rule", ctl::energy_audit_values(orule.metrics.audit), "");
  s.add("energy_audit.phhv_dp", ctl::energy_audit_values(hdp.metrics.audit), "");
  s.add("energy_audit.phhv_rule", ctl::energy_audit_values(hrule.metrics.audit), "");
  s.add("energy_audit.phhv_dp_same_end", ctl::energy_audit_values(same.metrics.audit), "");
  s.add("braking", to_string(cmd.ems.plant.braking));
  // further strategies on the PHHV: corrected fuel, gap to the DP, audit, per strategy
  std::optional<ctl::EvaluatedRun> dp_ideal;  // the decomposition's reference, solved once
  if (cmd.decompose && cmd.ems.plant.braking == BrakingConstraint::kIdeal) dp_ideal = hdp;
  for (const std::string& name : cmd.strategies) {
    const ctl::EvaluatedRun r =
        name == "rule" ? hrule : require_completed(ctl::simulate_strategy(*ch, cmd.ems, name, nullptr));
    if (name != "rule") {
      s.add("phhv_" + name + "_g", r.metrics.fuel_corrected * 1e3, "g");
      s.add("phhv_" + name + "_p_final_MPa", r.metrics.p_final / 1e6, "MPa");
      s.add("gap_" + name, r.metrics.fuel_corrected * 1e3 / p.phhv_dp - 1.0, "1");
      s.add("energy_audit.phhv_" + name, ctl::energy_audit_values(r.metrics.audit), "");
      s.add("phhv_" + name + "_real_time_factor", cycle.statistics().duration_s / r.solve_seconds, "1");
      s.add("phhv_" + name + "_step_seconds_max", r.step_seconds_max, "s");
    }
    if (!cmd.decompose) continue;
    std::fprintf(stderr, "hhv compare: decomposing the %s gap (%s)\n", name.c_str(), cycle.name().c_str());
    ctl::EmsOptions quiet = cmd.ems;
    quiet.dp_progress = nullptr;
    if (!dp_ideal) {
      quiet.plant.braking = BrakingConstraint::kIdeal;
      ctl::EmsCase ideal(hybrid, cycle, quiet);
      dp_ideal = require_completed(ctl::solve_dp(ideal, quiet));
      quiet.plant.braking = cmd.ems.plant.braking;
    }
    const ctl::GapDecomposition d =
        ctl::decompose_gap(hybrid, cycle, quiet, r, ctl::strategy_braking(name, cmd.ems), &*dp_ideal);
    ctl::add_gap_summary(s, name, d);
    p.decompositions.emplace_back(name, d);
  }
  if (keep) {
    keep->orig = std::move(co);
    keep->phhv = std::move(ch);
    keep->orig_dp = std::move(odp);
    keep->orig_rule = std::move(orule);
    keep->phhv_dp = std::move(hdp);
    keep->phhv_rule = std::move(hrule);
    keep->orig_schedule = std::make_unique<ctl::ShiftSchedule>(os);
    keep->phhv_schedule = std::make_unique<ctl::ShiftSchedule>(hs);
  }
  return p;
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
                 "the PHHV's practical strategies, comma-separated: rule (always run), ecms, aecms, mpc; each adds "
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
      Outputs keep;
      const Point p = compare_at(*cmd, cycle, std::nullopt, cmd->output.output.empty() ? nullptr : &keep);
      if (!cmd->output.output.empty()) {
        ResultFile f(cmd->output.output, command_line(), to_toml(keep.phhv->vehicle));
        experiments::write_run(f, keep.orig->plant, keep.orig_dp.run, cycle, "/original/dp");
        experiments::write_run(f, keep.orig->plant, keep.orig_rule.run, cycle, "/original/rule");
        experiments::write_run(f, keep.phhv->plant, keep.phhv_dp.run, cycle, "/phhv/dp");
        experiments::write_run(f, keep.phhv->plant, keep.phhv_rule.run, cycle, "/phhv/rule");
        experiments::write_schedule(f, *keep.orig_schedule, "/original/schedule");
        experiments::write_schedule(f, *keep.phhv_schedule, "/phhv/schedule");
        experiments::write_braking_curves(f, keep.phhv->plant, "/phhv/braking_rule");
        experiments::write_gear_distribution(f, keep.orig->plant, keep.orig_dp.run, "/original/dp/gear_distribution");
        experiments::write_gear_distribution(f, keep.phhv->plant, keep.phhv_dp.run, "/phhv/dp/gear_distribution");
        f.write_attribute("/original", "config_toml", to_toml(keep.orig->vehicle));
        f.write_summary(p.summary);
        f.commit();
      }
      print_summary(std::cout, p.summary, cmd->output.json);
      if (!cmd->output.json) print_table(p);
      return;
    }
    const std::vector<double> masses = parse_sweep(cmd->mass_sweep);
    std::vector<Point> pts;
    for (std::size_t i = 0; i < masses.size(); ++i) {
      std::fprintf(stderr, "hhv compare: %s at %.0f kg (%zu/%zu)\n", cycle.name().c_str(), masses[i], i + 1,
                   masses.size());
      pts.push_back(compare_at(*cmd, cycle, masses[i], nullptr));
    }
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
