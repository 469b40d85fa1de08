// `hhv quarter-car --vehicle cev|iev|ihv|FILE`: the quarter-vehicle model of §7.5 (eq 7.14–7.18,
// Table 7.5): its two natural frequencies and the four road-excitation FRFs of Fig. 7.12 (sprung
// and unsprung acceleration, suspension and tyre deflection per unit road displacement).
// JSON: frequencies_Hz (damped natural |λ|/2π), undamped_frequencies_Hz, damping_ratios; with
// --frf the FRF amplitudes too. HDF5 /quarter_car and /frf.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/result_file.hpp"
#include "core/summary.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/cli/vibration_options.hpp"
#include "experiments/vibration_reports.hpp"
#include "vibration/modal.hpp"
#include "vibration/quarter_car.hpp"

namespace hhv::cli {
namespace {

struct QuarterCarCommand {
  std::string vehicle = "cev";
  experiments::FrfRange range;
  bool frf_json = false;
  std::string output;
  bool json = false;
};

void run_quarter_car(const QuarterCarCommand& c) {
  if (!c.output.empty()) check_output_path(c.output);
  const experiments::QuarterCarReport r =
      experiments::quarter_car_report(vibration::load_quarter_car(c.vehicle), c.range);
  const auto& names = vibration::quarter_car_outputs();
  const auto& modes = r.modes;
  const auto& undamped = r.undamped_frequencies_Hz;
  if (c.json) {
    nlohmann::ordered_json j = to_json(r.summary);
    j["frequencies_Hz"] = modes.natural_frequencies_Hz;
    j["damping_ratios"] = modes.damping_ratios;
    j["undamped_frequencies_Hz"] = std::vector<double>(undamped.begin(), undamped.end());
    if (c.frf_json) {
      j["frf_frequencies_Hz"] = r.frequencies_Hz;
      for (std::size_t o = 0; o < names.size(); ++o) {
        std::vector<double> a(r.frequencies_Hz.size());
        for (std::size_t k = 0; k < a.size(); ++k)
          a[k] = std::abs(r.frf(static_cast<Eigen::Index>(o), static_cast<Eigen::Index>(k)));
        j["frf_amplitude"][names[o]] = a;
      }
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%-6s %16s %14s %8s\n", "mode", "damped_nat_Hz", "undamped_Hz", "zeta");
    for (std::size_t k = 0; k < modes.natural_frequencies_Hz.size(); ++k)
      std::printf("%-6zu %16.3f %14.3f %8.4f\n", k + 1, modes.natural_frequencies_Hz[k], k < 2 ? undamped[k] : NAN,
                  modes.damping_ratios[k]);
    print_summary(std::cout, r.summary, false);
  }
  if (!c.output.empty()) {
    ResultFile file(c.output, command_line(), experiments::quarter_car_toml(r.params));
    experiments::write_quarter_car_report(file, r);
    file.write_summary(r.summary);
    file.commit();
  }
}

}  // namespace

void add_quarter_car_commands(CLI::App& app) {
  auto c = std::make_shared<QuarterCarCommand>();
  auto* sub =
      app.add_subcommand("quarter-car", "Quarter-vehicle natural frequencies and road FRFs (thesis 7.5, Fig. 7.12)");
  sub->add_option("--vehicle", c->vehicle, "cev, iev, ihv (Table 7.5) or a TOML file")->capture_default_str();
  sub->add_option("--f-min", c->range.f_min_Hz, "lowest FRF frequency [Hz]")->capture_default_str();
  sub->add_option("--f-max", c->range.f_max_Hz, "highest FRF frequency [Hz]")->capture_default_str();
  grid_points(sub->add_option("--points", c->range.points, "number of FRF frequencies"))->capture_default_str();
  sub->add_flag("--frf", c->frf_json, "include the FRF amplitudes in the JSON");
  add_output_option(*sub, c->output, "write results to this HDF5 file");
  sub->add_flag("--json", c->json, "print the summary as JSON");
  sub->callback([c] { run_quarter_car(*c); });
}

}  // namespace hhv::cli
