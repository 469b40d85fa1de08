// `hhv dp-example dpm-hev [--grid-soc N] [--grid-u N] [--final-state line|window|none] [--threads N]
// [--data-dir DIR] [--json] [-o FILE.h5]`: DPM's standard HEV example (dp/problems/dpm_hev.hpp)
// solved with the generic DP engine; docs/porting-from-dpm.md walks through it.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "core/result_file.hpp"
#include "core/summary.hpp"
#include "dp/problems/dpm_hev.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"

namespace hhv::cli {
namespace {

struct DpmHevCommand {
  dp::DpmHevSetup setup;
  std::string final_state = "line";
  int threads = 0;
  std::string data_dir;
  OutputOptions output;
};

std::string config_toml(const dp::DpmHevSetup& s, const std::string& final_state, const std::string& folder) {
  std::ostringstream o;
  o.precision(17);
  o << "[dpm_hev]\n"
    << "data_folder = \"" << folder << "\"\n"
    << "grid_soc = " << s.soc_points << "\ngrid_u = " << s.u_points << "\nsoc_min = " << s.soc_min
    << "\nsoc_max = " << s.soc_max << "\nsoc_initial = " << s.soc_initial << "\nsoc_final_min = " << s.soc_final_min
    << "\nsoc_final_max = " << s.soc_final_max << "\nfinal_state = \"" << final_state << "\"\n";
  return o.str();
}

void write_result(const std::string& path, const std::string& config, const dp::DpmHevProblem& problem,
                  const dp::DpmHevRun& run, const Summary& summary) {
  ResultFile file(path, command_line(), config);
  const dp::DpTrajectory& tr = run.result.trajectory;
  const std::size_t n = tr.steps;
  std::vector<double> time(n), speed(n), gear(n), u(n), soc(n), fuel(n);
  for (std::size_t k = 0; k < n; ++k) {
    time[k] = static_cast<double>(k);
    speed[k] = problem.data().speed_mps[k];
    gear[k] = problem.data().gear[k];
    u[k] = tr.u(k);
    soc[k] = tr.x(k);
    fuel[k] = tr.stage_cost[k];
  }
  file.write_series("time_s", time, "s");
  file.write_series("speed_mps", speed, "m/s");
  file.write_series("gear", gear, "1");
  file.write_series("torque_split", u, "1");
  file.write_series("soc", soc, "1");
  file.write_series("fuel_kg", fuel, "kg");
  const char* units[] = {"rad/s", "N*m", "N*m", "N*m", "kg/s", "W", "A"};
  for (std::size_t i = 0; i < tr.signal_names.size(); ++i) {
    std::vector<double> s(n);
    for (std::size_t k = 0; k < n; ++k) s[k] = tr.signal(k, i);
    file.write_series(tr.signal_names[i], s, i < std::size(units) ? units[i] : "");
  }
  file.write_dataset("/trajectory/soc", tr.state, {n + 1}, "1");
  if (!run.result.line_lo.empty()) {
    file.write_dataset("/boundary_line/soc_lo", run.result.line_lo, {n + 1}, "1");
    file.write_dataset("/boundary_line/soc_hi", run.result.line_hi, {n + 1}, "1");
    file.write_dataset("/boundary_line/cost_lo_kg", run.result.line_cost_lo, {n + 1}, "kg");
    file.write_dataset("/boundary_line/cost_hi_kg", run.result.line_cost_hi, {n + 1}, "kg");
  }
  file.write_summary(summary);
  file.commit();
}

void run_dpm_hev(const DpmHevCommand& c) {
  if (!c.output.output.empty()) check_output_path(c.output.output);
  HHV_THROW_UNLESS(c.threads >= 0, "threads = " + std::to_string(c.threads) + " must be >= 0 (0 = all cores)");
  c.setup.validate();
  const dp::DpmHevFinalState mode = dp::parse_dpm_hev_final_state(c.final_state);
  const auto folder = dp::find_dpm_hev_folder(c.data_dir);
  const dp::DpmHevData data = dp::load_dpm_hev_data(folder);
  const dp::DpmHevProblem problem(data, c.setup);
  const dp::DpmHevRun run = dp::solve_dpm_hev(problem, mode, c.threads);
  const dp::DpResult& r = run.result;
  Summary summary("dp-example dpm-hev");
  summary.add("fuel_kg", run.fuel_kg, "kg")
      .add("soc_final", run.soc_final, "1")
      .add("solve_seconds", run.solve_seconds, "s")
      .add("grid",
           NamedValues{{"soc", static_cast<double>(c.setup.soc_points)}, {"u", static_cast<double>(c.setup.u_points)}},
           "points")
      .add("final_state", dp::to_string(mode))
      .add("threads", r.threads)
      .add("backward_seconds", r.backward_seconds, "s")
      .add("forward_seconds", r.forward_seconds, "s")
      .add("setup_seconds", r.setup_seconds, "s")
      .add("cost_to_go_initial_kg", r.cost_to_go_initial, "kg")
      .add("evaluations", static_cast<long long>(r.evaluations))
      .add("stages", static_cast<long long>(problem.num_steps()));
  if (!c.output.output.empty())
    write_result(c.output.output, config_toml(c.setup, c.final_state, folder.string()), problem, run, summary);
  print_summary(std::cout, summary, c.output.json);
}

}  // namespace

void add_dp_example_command(CLI::App& app) {
  auto* ex =
      app.add_subcommand("dp-example", "Worked DP examples ported from other DP tools (docs/porting-from-dpm.md)");
  ex->require_subcommand(1);
  auto* hev = ex->add_subcommand(
      "dpm-hev", "DPM's standard HEV example (parallel HEV, JN1015 cycle, SoC state, torque-split control)");
  auto c = std::make_shared<DpmHevCommand>();
  grid_points(hev->add_option("--grid-soc", c->setup.soc_points, "SoC grid points on [0.4, 0.7]"))->capture_default_str();
  grid_points(hev->add_option("--grid-u", c->setup.u_points, "torque-split grid points on [-1, 1]"))->capture_default_str();
  hev->add_option("--final-state", c->final_state,
                  "final SoC in [0.55, 0.56]: line (boundary-line method), window (hard window, +inf outside), "
                  "myinf (DPM without boundary method: cost 1000 outside, interpolated), none")
      ->capture_default_str();
  thread_count(hev->add_option("--threads", c->threads, "OpenMP threads (0 = all cores)"))->capture_default_str();
  hev->add_option(
      "--data-dir", c->data_dir,
      "folder holding dpm_hev_example/ (or the folder itself); default: HHV_DATA_PATH, data/, ../shared/data");
  c->output.add_to(*hev);
  hev->callback([c] { run_dpm_hev(*c); });
}

}  // namespace hhv::cli
