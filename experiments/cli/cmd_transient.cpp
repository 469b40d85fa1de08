// `hhv launch` and `hhv mode-switch`: the PHHV's hydraulic launch and its switch from HPM driving to
// engine driving in the time domain (thesis ch. 5; controllers/transient/mode_switch.hpp).
//   hhv launch [--throttle-rate K[,K...]]
//   hhv mode-switch [--r R[,R...]] [--q22 Q[,Q...]] [--q34 Q[,Q...]] [--feedback pid|none]
// with --vehicle/--set/--mass, -o F.h5 and --json. A list of values makes a sweep (the cartesian
// product of the lists), run in parallel over OpenMP threads (each run is deterministic and alone,
// so the results do not depend on the thread count). JSON: one object per run (a list for a sweep)
// with its phases and metrics; HDF5: every signal of every run as /series (one run) or
// /runs/<k>/series (a sweep), with units.
#include <CLI/CLI.hpp>
#include <omp.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "controllers/transient/mode_switch.hpp"
#include "core/error.hpp"
#include "core/result_file.hpp"
#include "core/summary.hpp"
#include "core/units.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/run_output.hpp"

namespace hhv::cli {
namespace {

const transient::ModeSwitchOptions kDefaults;

struct TransientCommand {
  bool launch_only = false;
  VehicleOptions vehicle;
  OutputOptions out;
  std::vector<double> throttle_rates{kDefaults.throttle_rate};
  std::vector<double> r{kDefaults.r};
  std::vector<double> q22{kDefaults.q22};
  std::vector<double> q34{kDefaults.q34};
  std::string feedback = "pid";
  double end_time = kDefaults.end_time;
  double demand_wheel_torque = kDefaults.demand_wheel_torque;
  int gear = kDefaults.powertrain.gear;
  double output_rate = kDefaults.integrator.output_rate;
  double relative_tolerance = kDefaults.integrator.relative_tolerance;
  int max_order = kDefaults.integrator.max_order;
  int threads = 0;
};

nlohmann::ordered_json run_json(const transient::ModeSwitchRun& run) {
  nlohmann::ordered_json j;
  j["status"] = run.status == transient::ModeSwitchStatus::kCompleted ? "completed" : "infeasible";
  if (!run.message.empty()) j["message"] = run.message;
  j["throttle_rate_per_s"] = run.options.throttle_rate;
  j["r"] = run.options.r;
  j["q22"] = run.options.q22;
  j["q34"] = run.options.q34;
  j["feedback"] = run.options.speed_feedback ? "pid" : "none";
  nlohmann::ordered_json phases = nlohmann::ordered_json::array();
  for (const auto& p : run.phases)
    phases.push_back({{"name", transient::phase_name(p.phase)},
                      {"start_s", p.start},
                      {"end_s", p.end},
                      {"duration_s", p.end - p.start}});
  j["phases"] = phases;
  const auto& m = run.metrics;
  j["max_abs_jerk_m_per_s3"] = m.max_abs_jerk;
  j["rms_jerk_m_per_s3"] = m.rms_jerk;
  j["clutch_work_J"] = m.clutch_work;
  j["hydraulic_energy_kJ"] = m.hydraulic_energy / 1e3;
  j["launch_hydraulic_energy_kJ"] = m.launch_hydraulic_energy / 1e3;
  j["duration_s"] = m.duration;
  j["max_speed_error_kmh"] = units::mps_to_kmh(m.max_speed_error);
  j["peak_clutch_torque_Nm"] = m.peak_clutch_torque;
  j["cranking_max_abs_jerk_m_per_s3"] = m.cranking_max_abs_jerk;
  j["cranking_rms_jerk_m_per_s3"] = m.cranking_rms_jerk;
  j["cranking_peak_clutch_torque_Nm"] = m.cranking_peak_clutch_torque;
  j["driveshaft_speed_fluctuation_rad_per_s"] = m.driveshaft_fluctuation;
  j["fuel_g"] = m.fuel * 1e3;
  j["energy_residual_relative"] = m.energy_residual_relative;
  j["final_speed_kmh"] = units::mps_to_kmh(run.trajectory.column("vehicle_speed_m_per_s").back());
  j["integrator_steps"] = run.trajectory.stats.steps;
  j["integrator_rhs_evaluations"] = run.trajectory.stats.rhs_evaluations;
  j["integrator_jacobians"] = run.trajectory.stats.jacobian_evaluations;
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const auto& e : run.events) events.push_back({{"time_s", e.time}, {"event", e.what}});
  j["events"] = events;
  return j;
}

void print_run(const transient::ModeSwitchRun& run) {
  std::printf("K %.3g/s  r %.4g  q22 %.4g  q34 %.4g  feedback %s: %s\n", run.options.throttle_rate, run.options.r,
              run.options.q22, run.options.q34, run.options.speed_feedback ? "pid" : "none",
              run.status == transient::ModeSwitchStatus::kCompleted ? "completed" : run.message.c_str());
  for (const auto& p : run.phases)
    std::printf("  %-17s %7.3f – %7.3f s\n", transient::phase_name(p.phase), p.start, p.end);
  const auto& m = run.metrics;
  std::printf("  jerk max %.3f rms %.3f m/s³, clutch work %.1f J, hydraulic %.2f kJ, switch %.3f s, speed error %.3f "
              "km/h, peak clutch %.1f N·m, driveshaft fluctuation %.3f rad/s, energy residual %.1e\n",
              m.max_abs_jerk, m.rms_jerk, m.clutch_work, m.hydraulic_energy / 1e3, m.duration,
              units::mps_to_kmh(m.max_speed_error), m.peak_clutch_torque, m.driveshaft_fluctuation,
              m.energy_residual_relative);
}

void write_runs(const TransientCommand& c, const std::vector<transient::ModeSwitchRun>& runs, const VehicleConfig& v) {
  ResultFile file(c.out.output, command_line(), to_toml(v));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    experiments::write_trajectory(file, runs[k].trajectory,
                                  runs.size() == 1 ? "/series" : "/runs/" + std::to_string(k) + "/series");
    const std::string group = runs.size() == 1 ? "/summary" : "/runs/" + std::to_string(k) + "/summary";
    file.write_attribute(group, "json", run_json(runs[k]).dump());
  }
  file.commit();
}

void run_transient(const TransientCommand& c) {
  if (!c.out.output.empty()) check_output_path(c.out.output);
  HHV_THROW_UNLESS(c.feedback == "pid" || c.feedback == "none",
                   "--feedback = " + c.feedback + ": must be pid or none");
  const VehicleConfig vehicle = c.vehicle.load();
  std::vector<transient::ModeSwitchOptions> cases;
  for (double k : c.throttle_rates)
    for (double r : c.r)
      for (double q22 : c.q22)
        for (double q34 : c.q34) {
          transient::ModeSwitchOptions o;
          o.mode_switch = !c.launch_only;
          o.throttle_rate = k;
          o.r = r;
          o.q22 = q22;
          o.q34 = q34;
          o.speed_feedback = c.feedback == "pid";
          o.end_time = c.end_time;
          o.demand_wheel_torque = c.demand_wheel_torque;
          o.powertrain.gear = c.gear;
          o.integrator.output_rate = c.output_rate;
          o.integrator.relative_tolerance = c.relative_tolerance;
          o.integrator.max_order = c.max_order;
          o.resolved(vehicle);  // every case's bad input before any run
          cases.push_back(o);
        }
  std::vector<transient::ModeSwitchRun> runs(cases.size());
  std::vector<std::string> errors(cases.size());
  if (c.threads > 0) omp_set_num_threads(c.threads);
#pragma omp parallel for schedule(dynamic)
  for (std::size_t k = 0; k < cases.size(); ++k) {
    try {
      runs[k] = transient::simulate_mode_switch(vehicle, cases[k]);
    } catch (const std::exception& e) {
      errors[k] = e.what();
    }
  }
  for (const auto& e : errors)
    if (!e.empty()) throw InfeasibleError(e);
  for (const auto& r : runs)
    if (r.status == transient::ModeSwitchStatus::kInfeasible) throw InfeasibleError(r.message);
  if (c.out.json) {
    if (runs.size() == 1) std::cout << run_json(runs[0]).dump(2) << "\n";
    else {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (const auto& r : runs) list.push_back(run_json(r));
      std::cout << list.dump(2) << "\n";
    }
  } else {
    for (const auto& r : runs) print_run(r);
  }
  if (!c.out.output.empty()) write_runs(c, runs, vehicle);
}

void add_common(CLI::App* sub, const std::shared_ptr<TransientCommand>& c) {
  c->vehicle.add_to(*sub);
  c->out.add_to(*sub);
  sub->add_option("--end-time", c->end_time, "simulated time [s]")->capture_default_str();
  sub->add_option("--demand-Nm", c->demand_wheel_torque, "driver's wheel torque demand at full throttle [N·m]")
      ->capture_default_str();
  sub->add_option("--gear", c->gear, "AMT gear held during the scenario")->capture_default_str();
  sub->add_option("--output-rate", c->output_rate, "samples per second of the recorded signals [Hz]")
      ->capture_default_str();
  sub->add_option("--rtol", c->relative_tolerance, "CVODE's relative tolerance")->capture_default_str();
  sub->add_option("--max-order", c->max_order, "CVODE's BDF order limit (1-5)")->capture_default_str();
  thread_count(sub->add_option("--threads", c->threads, "OpenMP threads over the runs of a sweep (0: all)"));
  sub->callback([c] { run_transient(*c); });
}

}  // namespace

void add_transient_commands(CLI::App& app) {
  auto launch = std::make_shared<TransientCommand>();
  launch->launch_only = true;
  auto* l = app.add_subcommand("launch", "Hydraulic launch of the PHHV in the time domain (thesis 5.4, Fig. 5.6)");
  l->add_option("--throttle-rate", launch->throttle_rates, "largest throttle rate K [1/s], a list sweeps")
      ->delimiter(',')
      ->capture_default_str();
  add_common(l, launch);

  auto sw = std::make_shared<TransientCommand>();
  auto* s = app.add_subcommand("mode-switch",
                               "Switch from HPM driving to engine driving, LQR clutch control (thesis ch. 5, Fig. 5.7-5.10)");
  s->add_option("--r", sw->r, "LQR weight r on the clutch torque rate, eq (5.19); a list sweeps")->delimiter(',')->capture_default_str();
  s->add_option("--q22", sw->q22, "LQR weight q22 on the engine speed error; a list sweeps")->delimiter(',')->capture_default_str();
  s->add_option("--q34", sw->q34, "LQR weight q34 on slip × clutch torque; a list sweeps")->delimiter(',')->capture_default_str();
  s->add_option("--throttle-rate", sw->throttle_rates, "largest throttle rate K [1/s]; a list sweeps")
      ->delimiter(',')
      ->capture_default_str();
  s->add_option("--feedback", sw->feedback, "vehicle speed control: pid (feed-forward + PID) or none (feed-forward)")
      ->capture_default_str();
  add_common(s, sw);
}

}  // namespace hhv::cli
