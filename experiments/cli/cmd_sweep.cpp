// `hhv sweep STUDY.toml -o OUT.h5 [--threads N] [--json] [--quiet]`: a design sweep (thesis §2.3,
// Fig. 2.8) of design/sweep.hpp. Resumes automatically: finished points of an earlier, killed run
// (OUT.h5.checkpoint) or of an earlier result file of the same study are not computed again.
// Under `mpirun -np K hhv sweep …` the points are spread over the ranks and rank 0 writes OUT.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "core/result_file.hpp"
#include "design/mpi_context.hpp"
#include "design/study.hpp"
#include "design/sweep.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/report.hpp"

namespace hhv::cli {
namespace {

struct SweepCommand {
  std::string study, output;
  int threads = 0;
  bool json = false, quiet = false;
  long long abort_after = -1;
};

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto* c = app.add_subcommand("sweep", "Design sweep with the DP inside (thesis §2.3, Fig. 2.8); resumes when killed");
  auto cmd = std::make_shared<SweepCommand>();
  c->add_option("study", cmd->study, "study TOML (data/studies/*.toml)")->required();
  c->add_option("-o,--output", cmd->output, "result file (HDF5); its checkpoint is OUT.checkpoint")->required();
  c->add_option("--threads", cmd->threads, "cores of this process/rank (0 = study.threads or all)")->capture_default_str();
  c->add_flag("--json", cmd->json, "print the summary as JSON");
  c->add_flag("--quiet", cmd->quiet, "no progress on stderr");
  c->add_option("--abort-after", cmd->abort_after, "testing: SIGKILL the process after N checkpointed points")
      ->group("");  // hidden
  c->callback([cmd] {
    check_output_path(cmd->output);
    const design::Study study = design::load_study(cmd->study, "sweep");
    design::MpiContext mpi;
    design::SweepOptions opt;
    opt.cores = cmd->threads;
    opt.abort_after = cmd->abort_after;
    opt.progress = !cmd->quiet;
    const design::SweepOutcome r = design::run_sweep(study, cmd->output, command_line(), opt, mpi);
    if (r.root) print_summary(std::cout, r.summary, cmd->json);
  });
}

}  // namespace hhv::cli
