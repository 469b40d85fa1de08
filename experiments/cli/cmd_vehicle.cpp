// `hhv vehicle show NAME|FILE [--set k=v ...] [--mass KG]`: prints the fully resolved vehicle
// configuration as TOML (every key, in its external unit), the text stored in every result file.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"

namespace hhv::cli {

void add_vehicle_command(CLI::App& app) {
  auto* vehicle = app.add_subcommand("vehicle", "Vehicle configurations");
  vehicle->require_subcommand(1);
  auto* show = vehicle->add_subcommand("show", "Print the resolved vehicle configuration as TOML");
  auto options = std::make_shared<VehicleOptions>();
  show->add_option("vehicle", options->vehicle, "preset name (phhv, original) or a TOML file")->required();
  show->add_option("--set", options->overrides, "override a key, e.g. --set vehicle.mass_kg=3300 (repeatable)")
      ->take_all();
  show->add_option("--mass", options->mass_kg, "vehicle mass [kg]");
  show->add_option("--data-dir", options->data_dir, "directory searched first for named vehicles");
  show->callback([options] { std::cout << to_toml(options->load()); });
}

}  // namespace hhv::cli
