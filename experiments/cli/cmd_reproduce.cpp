// `hhv reproduce [--quick] [-o DIR] [--only NAME,...] [--json] [--quiet]`: every registered
// experiment (hhv experiments) run as a child hhv process, each figure of the thesis beside hhv's
// within the registry's tolerance (experiments/reproduce.hpp), DIR/results.json written, and
// DIR/index.html rendered from it by tools/report.py (Debian's python3, matplotlib, h5py): one
// self-contained page, a section per thesis chapter. An experiment that fails is in the page and in
// the exit code (the first failure's: 2 bad input, 3 infeasible, 4 output, 1 otherwise), after the
// page is written; a figure that differs is a finding, not a failure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"
#include "experiments/child_process.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/progress_bar.hpp"
#include "experiments/reproduce.hpp"

namespace hhv::cli {
namespace {

const char* const kPython = "/usr/bin/python3";  // Debian's: it sees python3-matplotlib and python3-h5py

struct ReproduceCommand {
  bool quick = false, json = false;
  std::string output = "results/reproduce";
  std::vector<std::string> only;
};

std::filesystem::path report_script() { return project_data_dir().parent_path() / "tools" / "report.py"; }

std::filesystem::path prepare_output_dir(const std::string& dir) {
  std::error_code ec;
  const std::filesystem::path path = std::filesystem::absolute(dir);
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec))
    throw InputError(dir + ": the output of hhv reproduce is a directory; this is a file");
  std::filesystem::create_directories(path / "data", ec);
  if (ec) throw InputError(dir + ": cannot create the output directory: " + ec.message());
  return path;
}

// The first failed experiment's exit code says what kind of failure the run had.
[[noreturn]] void throw_failures(const experiments::ReproduceResult& r, const std::filesystem::path& page) {
  std::string what;
  int code = kExitOk;
  for (const auto& o : r.outcomes) {
    if (o.exit_code == 0) continue;
    if (code == kExitOk) code = o.exit_code;
    what += (what.empty() ? "" : "; ") + o.experiment->name + " (exit " + std::to_string(o.exit_code) + ": " +
            o.error + ")";
  }
  const std::string message = "reproduce: " + std::to_string(r.failed()) + " of " + std::to_string(r.outcomes.size()) +
                              " experiments failed: " + what + "; " + page.string() + " shows them";
  if (code == kExitInput) throw InputError(message);
  if (code == kExitInfeasible) throw InfeasibleError(message);
  if (code == kExitOutput) throw OutputError(message);
  throw std::runtime_error(message);
}

}  // namespace

void add_reproduce_command(CLI::App& app) {
  auto cmd = std::make_shared<ReproduceCommand>();
  auto* c = app.add_subcommand(
      "reproduce", "Run every thesis study and cross-check, and write one HTML page of hhv's figures beside the thesis's");
  c->add_flag("--quick", cmd->quick, "coarse grids and short studies (a few minutes at most)");
  c->add_option("-o,--output", cmd->output, "output directory: index.html, results.json, data/")->capture_default_str();
  c->add_option("--only", cmd->only, "only these experiments (comma-separated names of hhv experiments)")
      ->delimiter(',');
  c->add_flag("--json", cmd->json, "print the run's summary as JSON");
  c->callback([cmd] {
    experiments::ReproduceOptions o;
    o.only = cmd->only;
    experiments::selected_experiments(o.only);  // an unknown name is refused before anything runs
    const std::filesystem::path script = report_script();
    HHV_THROW_UNLESS(std::filesystem::is_regular_file(script),
                     "reproduce: the report's renderer " + script.string() + " is missing (it is in the source tree)");
    HHV_THROW_UNLESS(std::filesystem::exists(kPython),
                     std::string("reproduce: ") + kPython + " is missing (scripts/install-deps.sh installs it)");
    o.output_dir = prepare_output_dir(cmd->output);
    o.hhv_binary = std::filesystem::read_symlink("/proc/self/exe");
    o.quick = cmd->quick;
    if (!quiet()) o.progress = ExperimentProgress();

    const experiments::ReproduceResult r = experiments::reproduce(o);
    const nlohmann::ordered_json results = experiments::results_json(r, o);
    write_file_atomically(o.output_dir / "results.json", results.dump(1) + "\n");

    const std::filesystem::path page = o.output_dir / "index.html";
    if (!quiet()) std::fprintf(stderr, "hhv reproduce: drawing %s\n", page.c_str());
    const std::filesystem::path log = o.output_dir / "data" / "report.log";
    const experiments::ChildResult rendered = experiments::run_child(
        kPython, {"-B", script.string(), o.output_dir.string()}, o.output_dir / "data" / "report.out", log);
    if (rendered.exit_code != 0)
      throw OutputError(page.string() + ": cannot render the report (tools/report.py exit " +
                        std::to_string(rendered.exit_code) + "): " + experiments::last_line(log));

    using experiments::Agreement;
    if (cmd->json) {
      nlohmann::ordered_json j;
      j["report"] = page.string();
      j["quick"] = o.quick;
      j["seconds"] = r.seconds;
      j["report_seconds"] = rendered.seconds;
      j["experiments"] = r.outcomes.size();
      j["experiments_failed"] = r.failed();
      j["agreement_counts"] = results["agreement_counts"];
      std::cout << j.dump(2) << "\n";
    } else {
      std::printf("hhv reproduce: %zu experiments%s in %.1f s (report %.1f s), %zu failed; thesis figures: %zu agree, "
                  "%zu differ, %zu not reproducible, %zu missing\n%s\n",
                  r.outcomes.size(), o.quick ? " (quick)" : "", r.seconds, rendered.seconds, r.failed(),
                  r.count(Agreement::kAgrees), r.count(Agreement::kDiffers), r.count(Agreement::kNotReproducible),
                  r.count(Agreement::kMissing), page.c_str());
      std::fflush(stdout);
    }
    if (r.failed() > 0) throw_failures(r, page);
  });
}

}  // namespace hhv::cli
