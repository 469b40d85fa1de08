// `hhv optimize STUDY.toml -o OUT.h5 [--threads N] [--json]`: design optimization with the DP
// inside (design/optimize.hpp): NLopt local/global, Ipopt on a quadratic surrogate, or an
// ε-constraint Pareto front of fuel against accumulator size. One line on stderr per DP
// evaluation, Ipopt round and front point. Exit 3 (and no result file) when no design meets the
// constraints.
//
// Result file (core/result_file.hpp, written atomically; design/optimize_result.hpp's tables):
//   /history  every design the optimizers asked for
//   /rounds   ipopt: every trust-region round
//   /front    pareto: one row per ε
//   /study    attribute study_toml (the study file)
//   /summary  optimize_summary
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/result_file.hpp"
#include "core/vehicle_config.hpp"
#include "design/optimize.hpp"
#include "design/optimize_result.hpp"
#include "design/study.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/progress_bar.hpp"
#include "experiments/cli/report.hpp"

namespace hhv::cli {
namespace {

struct OptimizeCommand {
  std::string study, output;
  int threads = 0;
  bool json = false;
};

void print_progress(const design::Study& study, const design::OptimizeProgress& p) {
  if (quiet()) return;
  switch (p.event) {
    case design::OptimizeEvent::kEvaluation: {
      std::string x;
      for (std::size_t i = 0; i < p.x.size(); ++i) x += (i ? ", " : "") + format_number(p.x[i]);
      std::fprintf(stderr, "hhv optimize: evaluation %zu (%s fuel) at (%s): %s L/100km\n", p.dp_evaluations,
                   study.objective == design::ObjectiveKind::Rule ? "rule-based" : "DP", x.c_str(),
                   p.metrics->feasible ? format_number(p.metrics->objective).c_str() : "infeasible");
      break;
    }
    case design::OptimizeEvent::kRound: {
      const design::SurrogateRound& r = *p.round;
      std::fprintf(stderr,
                   "hhv optimize: ipopt round %zu: radius %.4g, centre %.6g, Ipopt's point %.6g L/100km, step %.4g, "
                   "rho %.3g%s\n",
                   p.run, r.radius, r.objective_center, r.objective_new, r.step, r.rho,
                   r.accepted == 1 ? "" : (r.accepted == 2 ? " (best sample becomes the centre)" : " (rejected)"));
      break;
    }
    case design::OptimizeEvent::kFrontPoint:
      if (p.front_point->optimizer_status.empty()) break;  // no design met this ε: nothing ran
      std::fprintf(
          stderr, "hhv optimize: front eps %.4g L: %s, %s\n", p.front_point->gas_volume_max_L,
          p.front_point->optimizer_status.c_str(),
          p.front_best ? (format_number(p.front_best->metrics.objective) + " L/100km").c_str() : "no feasible point");
      break;
  }
  std::fflush(stderr);
}

void write_result(const std::string& output, const design::Study& study, const design::OptimizeResult& result,
                  const Summary& summary) {
  ResultFile f(output, command_line(), to_toml(load_vehicle(study.vehicle, study.set, study.data_dir)));
  write_point_table(f, "/history", design::history_table(result));
  if (result.method == "ipopt") write_point_table(f, "/rounds", design::rounds_table(result));
  if (result.method == "pareto") write_point_table(f, "/front", design::front_table(result));
  f.write_attribute("/study", "study_toml", study.text);
  f.write_summary(summary);
  f.commit();
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  auto* c = app.add_subcommand("optimize",
                               "Design optimization with the DP inside: NLopt, Ipopt, Pareto front (thesis §2.3)");
  auto cmd = std::make_shared<OptimizeCommand>();
  c->add_option("study", cmd->study, "study TOML with [[variable]]s and [optimize] (data/studies/*.toml)")->required();
  add_output_option(*c, cmd->output, "result file (HDF5): /history, /rounds (ipopt), /front (pareto)")
      ->required();
  thread_count(c->add_option("--threads", cmd->threads, "cores (0 = study.threads or all)"))->capture_default_str();
  c->add_flag("--json", cmd->json, "print the summary as JSON");
  c->callback([cmd] {
    check_output_path(cmd->output);
    const design::Study study = design::load_study(cmd->study, "optimize");
    design::OptimizeOptions options;
    options.cores = cmd->threads;
    options.progress = [&study](const design::OptimizeProgress& p) { print_progress(study, p); };
    const design::OptimizeResult result = design::optimize(study, options);
    if (result.status == design::OptimizeStatus::kInfeasible) throw InfeasibleError(result.message);
    HHV_ASSERT(result.status == design::OptimizeStatus::kSolved);  // nothing cancels it
    const Summary summary = design::optimize_summary(result);
    write_result(cmd->output, study, result, summary);
    print_summary(std::cout, summary, cmd->json);
  });
}

}  // namespace hhv::cli
