// `hhv sweep STUDY.toml -o OUT.h5 [--threads N] [--json] [--quiet]`: a design sweep (thesis §2.3,
// Fig. 2.8) of design/sweep.hpp. Resumes automatically: finished points of an earlier, killed run
// (OUT.h5.checkpoint) or of an earlier result file of the same study are not computed again
// (experiments/cli/sweep_files.hpp). Under `mpirun -np K hhv sweep …` the points are spread over
// the ranks and rank 0 writes OUT; an error on any rank ends the whole job with its exit code.
// Progress (points done, rate, ETA) goes to stderr unless --quiet.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

#include "core/error.hpp"
#include "core/result_file.hpp"
#include "design/checkpoint.hpp"
#include "design/evaluate.hpp"
#include "design/mpi_context.hpp"
#include "design/study.hpp"
#include "design/sweep.hpp"
#include "design/sweep_table.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/progress_bar.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/cli/sweep_files.hpp"

namespace hhv::cli {
namespace {

struct SweepCommand {
  std::string study, output;
  int threads = 0;
  bool json = false;
  long long abort_after = -1;  // tests: SIGKILL this process once this many points were checkpointed
};

int exit_code_of(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e)) return kExitInput;
  if (dynamic_cast<const InfeasibleError*>(&e)) return kExitInfeasible;
  if (dynamic_cast<const OutputError*>(&e)) return kExitOutput;
  return kExitInternal;
}

void run(const SweepCommand& cmd, const design::MpiContext& mpi) {
  const design::Study study = design::load_study(cmd.study, "sweep");
  const design::Evaluator evaluator(study);
  const bool root = mpi.rank() == 0;
  std::vector<design::PointRecord> finished;
  std::unique_ptr<design::Checkpoint> checkpoint;
  if (root) {  // the checkpoint first: its lock keeps a second sweep of the same output away
    checkpoint = std::make_unique<design::Checkpoint>(design::Checkpoint::path_for(cmd.output), study.fingerprint(),
                                                      evaluator.columns().size(), evaluator.timing_columns().size());
    finished = finished_points(evaluator, cmd.output, checkpoint->finished());
  }
  design::SweepOptions options;
  options.cores = cmd.threads;
  SweepProgressLines progress_lines("hhv sweep");
  options.progress = [&](const design::SweepProgress& p) {
    if (p.point != nullptr) {
      checkpoint->append(*p.point);
      if (cmd.abort_after >= 0 && static_cast<long long>(p.computed) >= cmd.abort_after) {
        std::fprintf(stderr, "hhv sweep: --abort-after %lld: killing this process\n", cmd.abort_after);
        std::fflush(stderr);
        std::raise(SIGKILL);
      }
    }
    progress_lines(p);
  };
  const design::SweepResult result = design::evaluate_sweep(evaluator, std::move(finished), options, mpi);
  if (!root) return;
  HHV_ASSERT(result.status == design::SweepStatus::kCompleted);  // nothing cancels it
  const Summary summary = design::sweep_summary(evaluator, result);
  write_sweep_result(cmd.output, command_line(), evaluator, result, summary);
  checkpoint->remove();
  print_summary(std::cout, summary, cmd.json);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto* c = app.add_subcommand("sweep", "Design sweep with the DP inside (thesis §2.3, Fig. 2.8); resumes when killed");
  auto cmd = std::make_shared<SweepCommand>();
  c->add_option("study", cmd->study, "study TOML (data/studies/*.toml)")->required();
  add_output_option(*c, cmd->output, "result file (HDF5); its checkpoint is OUT.checkpoint")->required();
  thread_count(c->add_option("--threads", cmd->threads, "cores of this process/rank (0 = study.threads or all)"))
      ->capture_default_str();
  c->add_flag("--json", cmd->json, "print the summary as JSON");
  c->add_option("--abort-after", cmd->abort_after, "testing: SIGKILL the process after N checkpointed points")
      ->group("");  // hidden
  c->callback([cmd] {
    check_output_path(cmd->output);
    const design::MpiContext mpi;
    try {
      run(*cmd, mpi);
    } catch (const std::exception& e) {
      if (mpi.size() > 1) {  // the other ranks would wait for this one forever: end the job
        std::fprintf(stderr, "hhv: error on rank %d: %s\n", mpi.rank(), e.what());
        mpi.abort(exit_code_of(e));
      }
      throw;
    }
  });
}

}  // namespace hhv::cli
