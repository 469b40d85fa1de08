// `hhv calibrate-rule [--cycles a,b,...] [--mass KG] [--braking bd] [--cap-demand] [-o FILE.toml]
// [--json]`: the rule-based EMS's thresholds calibrated with NLopt on training cycles against the
// DP with the same braking (design/rule_calibration.hpp), written as the frozen file `rule-opt`
// reads (controllers/rule_parameters_file.hpp; data/ems/rule_opt.toml is made by this command).
// Progress (evaluations, best mean gap) on stderr; the summary on stdout.
#include <CLI/CLI.hpp>
#include <chrono>
#include <ctime>
#include <iostream>
#include <memory>

#include "controllers/rule_parameters_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/output_file.hpp"
#include "core/units.hpp"
#include "design/rule_calibration.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/progress_bar.hpp"
#include "experiments/cli/report.hpp"

namespace hhv::cli {
namespace {

struct CalibrateRuleCommand {
  VehicleOptions vehicle;
  // the training cycles of docs/ems.md: none of the five evaluation cycles
  std::vector<std::string> cycles = {"new_york_bus", "orange_county_bus", "uddshdv", "cbd_truck"};
  design::RuleCalibrationOptions calibration;
  std::string output;
  bool json = false;
};

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

Summary calibration_summary(const ctl::RuleCalibrationRecord& record, const design::RuleCalibrationResult& r) {
  Summary s("calibrate-rule");
  std::string cycles;
  for (const auto& c : record.cycles) cycles += (cycles.empty() ? "" : ",") + c;
  s.add("cycles", cycles).add("mass_kg", record.mass_kg, "kg").add("braking", record.braking);
  s.add("cap_demand", record.cap_demand);
  s.add("objective_thesis", r.objective_thesis, "1").add("objective", r.objective, "1");
  s.add("evaluations", r.evaluations).add("algorithm", r.algorithm).add("status", r.status);
  const ctl::RuleParameters& p = r.parameters;
  s.add("parameters",
        NamedValues{{"pressure_reserve_MPa", units::Pa_to_MPa(p.pressure_reserve)},
                    {"assist_margin_MPa", units::Pa_to_MPa(p.assist_margin)},
                    {"hpm_only_speed_max_kmh", units::mps_to_kmh(p.hpm_only_speed_max)},
                    {"hpm_only_displacement_max", p.hpm_only_displacement_max},
                    {"engine_hold_s", p.engine_hold_s},
                    {"engine_load_min", p.engine_load_min},
                    {"upshift_offset_kmh", units::mps_to_kmh(p.upshift_offset)},
                    {"downshift_offset_kmh", units::mps_to_kmh(p.downshift_offset)},
                    {"regen_share", p.regen_share}},
        "");
  NamedValues dp, thesis, calibrated;
  for (const auto& c : r.cycles) {
    dp.emplace_back(c.cycle, c.dp_g);
    thesis.emplace_back(c.cycle, c.thesis_g / c.dp_g - 1.0);
    calibrated.emplace_back(c.cycle, c.calibrated_g / c.dp_g - 1.0);
  }
  s.add("dp_g", dp, "g").add("gap_rule", thesis, "1").add("gap_rule-opt", calibrated, "1");
  return s;
}

}  // namespace

void add_calibrate_rule_command(CLI::App& app) {
  auto* c = app.add_subcommand("calibrate-rule",
                               "rule-opt: the rule-based EMS's thresholds calibrated with NLopt on training cycles "
                               "against the DP (thesis 3.3)");
  auto cmd = std::make_shared<CalibrateRuleCommand>();
  cmd->vehicle.add_to(*c);
  c->add_option("--cycles", cmd->cycles, "training cycles, comma-separated (names on the data path or CSV files)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->calibration.ems.plant.braking = BrakingConstraint::kRearLock;
  braking_option(*c, cmd->calibration.ems.plant.braking)->option_text("ideal|ibeta|bd (default bd)")->default_str("bd");
  c->add_flag("--cap-demand", cmd->calibration.ems.plant.cap_demand,
              "lower the acceleration of steps beyond the engine's capability (as hhv compare --cap-demand)");
  thread_count(c->add_option("--threads", cmd->calibration.ems.threads, "OpenMP threads of the DPs (0 = OpenMP default)"))
      ->capture_default_str();
  limit_size(c->add_option("--global-evaluations", cmd->calibration.global_evaluations,
                           "evaluations of the global phase (GN_DIRECT_L)"),
             0, 100000)
      ->capture_default_str();
  limit_size(c->add_option("--local-evaluations", cmd->calibration.local_evaluations,
                           "evaluations of the local phase (LN_SBPLX) from the best point"),
             0, 100000)
      ->capture_default_str();
  c->add_option("-o,--output", cmd->output, "write the frozen thresholds to this TOML file (rule-opt's --rule-params)")
      ->check(CLI::Validator([](std::string& v) { return v.empty() ? std::string("must not be empty") : std::string(); },
                             "FILE", "non-empty"));
  c->add_flag("--json", cmd->json, "print the summary as JSON");
  c->callback([cmd] {
    if (!cmd->output.empty()) check_output_path(cmd->output);
    HHV_THROW_UNLESS(!cmd->cycles.empty(), "--cycles: no training cycle");
    const VehicleConfig vehicle = cmd->vehicle.load();
    std::vector<DriveCycle> cycles;
    for (const std::string& name : cmd->cycles)
      cycles.push_back(on_step(load_drive_cycle(name, cmd->vehicle.data_dir), 1.0));
    design::RuleCalibrationOptions o = cmd->calibration;
    auto bar = std::make_shared<ProgressBar>("hhv calibrate-rule");
    o.progress = [bar](const design::RuleCalibrationProgress& p) { bar->update(p.evaluations, p.budget); };
    const design::RuleCalibrationResult r = design::calibrate_rule(vehicle, cycles, o);

    ctl::RuleParametersFile file;
    file.parameters = r.parameters;
    ctl::RuleCalibrationRecord& rec = file.calibration;
    rec.command = command_line();
    rec.cycles = cmd->cycles;
    rec.mass_kg = vehicle.vehicle.mass;
    rec.braking = to_string(o.ems.plant.braking);
    rec.cap_demand = o.ems.plant.cap_demand;
    rec.date = utc_now();
    rec.algorithm = r.algorithm;
    rec.evaluations = r.evaluations;
    rec.objective_thesis = r.objective_thesis;
    rec.objective_calibrated = r.objective;
    if (!cmd->output.empty())
      write_file_atomically(
          cmd->output,
          ctl::to_toml(file, {"rule-opt: the thresholds of the rule-based EMS (controllers/rule_based.hpp) calibrated",
                              "by `hhv calibrate-rule` (design/rule_calibration.hpp) on the cycles of [calibration],",
                              "then frozen. Objective: the mean over those cycles of the rule's eq (3.17)-corrected",
                              "fuel over the DP's with the same braking, minus 1 (thesis's thresholds: " +
                                  format_number(100 * r.objective_thesis, 4) + " %, calibrated: " +
                                  format_number(100 * r.objective, 4) + " %)."}));
    print_summary(std::cout, calibration_summary(rec, r), cmd->json);
  });
}

}  // namespace hhv::cli
