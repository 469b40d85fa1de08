// `hhv cycle info NAME|FILE [--json] [--data-dir DIR] [--step S]`: loads a driving cycle (built-in,
// named along the data path of core/data_path.hpp, or a CSV file), optionally resamples it to a fixed
// step, and prints its statistics (core/drive_cycle.hpp) as one line or as JSON.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "core/drive_cycle.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/cycle_report.hpp"

namespace hhv::cli {
namespace {

struct CycleInfoOptions {
  std::string cycle;
  std::string data_dir;
  double step_s = 0.0;
  bool json = false;
};

}  // namespace

void add_cycle_command(CLI::App& app) {
  auto* cycle = app.add_subcommand("cycle", "Driving cycles: statistics of built-in, named or CSV cycles");
  cycle->require_subcommand(1);
  auto options = std::make_shared<CycleInfoOptions>();
  auto* info = cycle->add_subcommand("info", "Print a cycle's duration, distance, speeds, idle share, stops");
  info->add_option("cycle", options->cycle, "built-in name (nedc, ece15, eudc), a name on the data path, or a CSV file")
      ->required();
  info->add_option("--data-dir", options->data_dir, "directory searched first for NAME.csv");
  auto* step =
      info->add_option("--step", options->step_s, "resample to this fixed step [s] before computing statistics");
  info->add_flag("--json", options->json, "print the summary as JSON");
  info->callback([options, step] {
    DriveCycle c = load_drive_cycle(options->cycle, options->data_dir);
    if (step->count() > 0) c = c.resampled(options->step_s);
    print_summary(std::cout, experiments::cycle_summary(c), options->json);
  });
}

}  // namespace hhv::cli
