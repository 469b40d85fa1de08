// `hhv optimize STUDY.toml -o OUT.h5 [--threads N] [--json]`: design optimization with the DP
// inside (design/optimize.hpp): NLopt local/global, Ipopt on a quadratic surrogate, or an
// ε-constraint Pareto front of fuel against accumulator size. Exit 3 when no design meets the
// constraints.
#include <CLI/CLI.hpp>

#include <iostream>
#include <algorithm>
#include <memory>
#include <thread>

#include "core/result_file.hpp"
#include "design/optimize.hpp"
#include "design/study.hpp"
#include "design/sweep.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/report.hpp"

namespace hhv::cli {
namespace {

struct OptimizeCommand {
  std::string study, output;
  int threads = 0;
  bool json = false;
};

}  // namespace

void add_optimize_command(CLI::App& app) {
  auto* c = app.add_subcommand("optimize", "Design optimization with the DP inside: NLopt, Ipopt, Pareto front (thesis §2.3)");
  auto cmd = std::make_shared<OptimizeCommand>();
  c->add_option("study", cmd->study, "study TOML with [[variable]]s and [optimize] (data/studies/*.toml)")->required();
  c->add_option("-o,--output", cmd->output, "result file (HDF5): /history, /rounds (ipopt), /front (pareto)")->required();
  c->add_option("--threads", cmd->threads, "cores (0 = study.threads or all)")->capture_default_str();
  c->add_flag("--json", cmd->json, "print the summary as JSON");
  c->callback([cmd] {
    check_output_path(cmd->output);
    const design::Study study = design::load_study(cmd->study, "optimize");
    const int cores =
        design::resolve_cores(cmd->threads, study, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    const Summary sm = design::run_optimize(study, cmd->output, command_line(), cores);
    print_summary(std::cout, sm, cmd->json);
  });
}

}  // namespace hhv::cli
