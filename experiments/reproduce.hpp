// `hhv reproduce`: every registered experiment (experiment.hpp) run, its figures put beside the
// thesis's, and the report written. Each experiment runs as a child `hhv` process with its command
// (or its quick command), `--json` and `-o DIR/data/NAME.h5`, so that one that fails or exits 3 is
// recorded and the others still run; its standard output (the JSON summary) and error are kept in
// DIR/data/NAME.json and NAME.log. Each expected figure is compared within its stated tolerance;
// DIR/results.json holds it all (the input of tools/report.py, which writes DIR/index.html).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/experiment.hpp"

namespace hhv::experiments {

enum class Agreement { kAgrees, kDiffers, kNotReproducible, kMissing };
/// "agrees", "differs", "not_reproducible", "missing" (the run failed or reported no such key).
const char* agreement_name(Agreement a);

struct FigureComparison {
  const ExpectedFigure* figure = nullptr;
  std::optional<double> hhv;  ///< hhv's value at the figure's key, if the run reported one
  Agreement agreement = Agreement::kMissing;
};

/// The value at a dotted key of a summary: object keys and array indices between dots, a key that
/// itself contains dots ("best_design" → "hpa.pressure_min_MPa") matched whole; null if absent.
const nlohmann::json* find_summary_value(const nlohmann::json& summary, const std::string& dotted);

/// `figure` against the summary of its run (null when the run failed).
FigureComparison compare_figure(const ExpectedFigure& figure, const nlohmann::json* summary);

/// The child's arguments: the experiment's (quick) command, its `data/...` paths found along the
/// data path (core/data_path.hpp: HHV_DATA_PATH, the project's data/), then --json -o `h5`.
std::vector<std::string> child_arguments(const Experiment& e, bool quick, const std::filesystem::path& h5);

struct ReproduceProgress {
  std::size_t index = 0, total = 0;  ///< experiment index (0-based) of `total`
  const Experiment* experiment = nullptr;
  bool finished = false;             ///< false: about to start it; true: it has ended (exit_code)
  int exit_code = 0;
  double seconds = 0;                ///< its own time, when finished
  double elapsed_seconds = 0;        ///< since the first experiment started
  double eta_seconds = 0;            ///< to the last one's end, from the typical times scaled by the run so far
};

struct ReproduceOptions {
  std::filesystem::path output_dir;     ///< must exist
  std::filesystem::path hhv_binary;     ///< the `hhv` executable the experiments run with
  bool quick = false;
  std::vector<std::string> only;        ///< experiment names (empty: all)
  std::function<void(const ReproduceProgress&)> progress;
};

struct ExperimentOutcome {
  const Experiment* experiment = nullptr;
  std::vector<std::string> arguments;   ///< as run, after `hhv`
  int exit_code = 0;
  double seconds = 0;
  std::string error;                    ///< the last line of its standard error when it failed
  nlohmann::json summary;               ///< its --json output (null when it failed)
  std::vector<FigureComparison> figures;
};

struct ReproduceResult {
  std::vector<ExperimentOutcome> outcomes;
  double seconds = 0;
  std::size_t count(Agreement a) const;
  std::size_t failed() const;           ///< experiments whose command did not exit 0
};

/// The experiments of `only`, in registry order. @throws InputError naming an unknown one.
std::vector<const Experiment*> selected_experiments(const std::vector<std::string>& only);

/// Runs the selected experiments one after the other (each child uses the machine's cores).
ReproduceResult reproduce(const ReproduceOptions& options);

/// DIR/results.json: the run (mode, time, hhv version), then per experiment its registry entry, the
/// command as run, exit code, time, error, summary, result file and the figures with their agreement.
nlohmann::ordered_json results_json(const ReproduceResult& result, const ReproduceOptions& options);

}  // namespace hhv::experiments
