// `hhv gearshift --from G --to G' [--vehicle phhv|original|FILE] [--speed-kmh V] [--pedal P]
// [--pressure-MPa P] [-o F.h5] [--json]`: a power-on gear shift in the time domain (thesis §6.2,
// controllers/transient/gear_shift.hpp). `--compare` runs the original truck at the same operating
// point beside the PHHV (Fig. 6.6 e–f). `--estimator ekf` adds the EKF's figures against the shift
// (deterministic truth), on its own model, and on --runs truths of their own simulated with physical
// process disturbances (stochastic_truth). JSON: the shift's metrics and phases (a list with --compare);
// HDF5: every signal as /series (or /runs/<vehicle>/series), with units.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "controllers/transient/gear_shift.hpp"
#include "controllers/transient/shift_estimator.hpp"
#include "core/error.hpp"
#include "core/result_file.hpp"
#include "core/units.hpp"
#include "core/vehicle_config.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/run_output.hpp"

namespace hhv::cli {
namespace {

const transient::GearShiftOptions kShiftDefaults;

struct GearShiftCommand {
  VehicleOptions vehicle;
  OutputOptions out;
  int from = 3, to = 4;
  double speed_kmh = 0.0;
  double pedal = kShiftDefaults.pedal;
  double pressure_MPa = units::Pa_to_MPa(kShiftDefaults.hpa_pressure);
  bool compare = false;
  std::string estimator = "none";
  int runs = transient::EstimatorOptions{}.runs;
  std::uint64_t seed = transient::EstimatorOptions{}.seed;
};

nlohmann::ordered_json run_json(const std::string& vehicle, const transient::GearShiftRun& run) {
  nlohmann::ordered_json j;
  j["vehicle"] = vehicle;
  j["status"] = run.completed ? "completed" : "infeasible";
  if (!run.message.empty()) j["message"] = run.message;
  j["from_gear"] = run.options.from_gear;
  j["to_gear"] = run.options.to_gear;
  j["speed_kmh"] = units::mps_to_kmh(run.options.speed);
  const auto& m = run.metrics;
  j["accel_before_m_per_s2"] = m.accel_before;
  j["accel_drop_m_per_s2"] = m.accel_drop;
  j["speed_change_kmh"] = units::mps_to_kmh(m.speed_change);
  j["duration_s"] = m.duration;
  j["max_abs_jerk_m_per_s3"] = m.max_abs_jerk;
  j["clutch_work_J"] = m.clutch_work;
  j["synchronizer_work_J"] = m.synchronizer_work;
  j["hydraulic_energy_kJ"] = m.hydraulic_energy / 1e3;
  j["energy_residual_relative"] = m.energy_residual_relative;
  nlohmann::ordered_json phases = nlohmann::ordered_json::array();
  for (const auto& p : run.phases)
    phases.push_back({{"name", transient::shift_phase_name(p.phase)}, {"start_s", p.start}, {"end_s", p.end}});
  j["phases"] = phases;
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const auto& e : run.events) events.push_back({{"time_s", e.time}, {"event", e.what}});
  j["events"] = events;
  return j;
}

void run_gearshift(const GearShiftCommand& c) {
  if (!c.out.output.empty()) check_output_path(c.out.output);
  std::vector<std::pair<std::string, VehicleConfig>> vehicles{{c.vehicle.vehicle, c.vehicle.load()}};
  if (c.compare) {
    VehicleOptions original = c.vehicle;
    original.vehicle = "original";
    vehicles.emplace_back("original", original.load());
  }
  std::vector<transient::GearShiftRun> runs;
  for (const auto& [name, v] : vehicles) {
    transient::GearShiftOptions o;
    o.from_gear = c.from;
    o.to_gear = c.to;
    o.speed = units::kmh_to_mps(c.speed_kmh);
    o.pedal = c.pedal;
    o.hpa_pressure = units::MPa_to_Pa(c.pressure_MPa);
    runs.push_back(transient::simulate_gear_shift(v, o));
  }
  for (const auto& r : runs)
    if (!r.completed) throw InfeasibleError(r.message);
  std::optional<transient::EstimationResult> ekf, consistency, stochastic;
  transient::ProcessDisturbance disturbance;
  std::optional<transient::GearShiftRun> closed_loop;
  if (c.estimator == "ekf") {
    transient::EstimatorOptions eo;
    eo.runs = c.runs;
    eo.seed = c.seed;
    // The filter is scored against a truth integrated more accurately than the shift's metrics need.
    transient::GearShiftOptions t = runs[0].options;
    t.integrator = transient::estimation_truth_integrator(t.integrator);
    const transient::GearShiftRun truth = transient::simulate_gear_shift(vehicles[0].second, t);
    if (!truth.completed) throw InfeasibleError("the estimator's truth: " + truth.message);
    ekf = transient::estimate_engagement(vehicles[0].second, truth, eo);
    consistency = transient::model_consistency(vehicles[0].second, truth, eo);
    // Bar-Shalom's test done with a truth per run: the shift simulated with physical disturbances.
    transient::EstimatorOptions disturbed = eo;
    disturbance = disturbed.disturbance = transient::physical_disturbance(vehicles[0].second, truth);
    stochastic = transient::stochastic_truth_consistency(vehicles[0].second, truth, disturbed);
    transient::GearShiftOptions o = runs[0].options;
    o.estimated_feedback = true;
    o.estimator = eo;
    closed_loop = transient::simulate_gear_shift(vehicles[0].second, o);
    if (!closed_loop->completed) throw InfeasibleError("with the EKF in the loop: " + closed_loop->message);
  }
  auto first_json = [&] {
    nlohmann::ordered_json j = run_json(vehicles[0].first, runs[0]);
    if (ekf) {
      j["ekf_runs"] = ekf->runs;
      j["ekf_rms_clutch_speed_rad_s"] = ekf->rms_clutch_speed;
      j["ekf_rms_clutch_torque_Nm"] = ekf->rms_clutch_torque;
      j["open_loop_rms_clutch_speed_rad_s"] = ekf->open_loop_rms_clutch_speed;
      j["open_loop_rms_clutch_torque_Nm"] = ekf->open_loop_rms_clutch_torque;
      j["ekf_rms_hpm_torque_bias_Nm"] = ekf->rms_hpm_bias;
      j["nees_mean"] = ekf->nees_mean;
      j["nis_mean"] = ekf->nis_mean;
      j["nees_in_bounds_share"] = ekf->nees_in_bounds;
      j["nees_above_bounds_share"] = ekf->nees_above_bounds;
      j["nis_in_bounds_share"] = ekf->nis_in_bounds;
      j["nees_bounds"] = {ekf->nees_bounds.low, ekf->nees_bounds.high};
      j["nis_bounds"] = {ekf->nis_bounds.low, ekf->nis_bounds.high};
      j["ekf_clutch_friction_factor"] = ekf->friction_factor_mean;
      j["true_clutch_friction_factor"] = ekf->friction_factor_true;
      j["model_consistency"] = {{"nees_mean", consistency->nees_mean},
                                {"nis_mean", consistency->nis_mean},
                                {"nees_in_bounds_share", consistency->nees_in_bounds},
                                {"nis_in_bounds_share", consistency->nis_in_bounds},
                                {"nees_bounds", {consistency->nees_bounds.low, consistency->nees_bounds.high}},
                                {"nis_bounds", {consistency->nis_bounds.low, consistency->nis_bounds.high}}};
      j["stochastic_truth"] = {{"runs", stochastic->runs},
                               {"samples", stochastic->samples},
                               {"disturbance_engine_torque_Nm", disturbance.engine_torque},
                               {"disturbance_road_torque_Nm", disturbance.road_torque},
                               {"disturbance_clutch_torque_Nm", disturbance.clutch_torque},
                               {"disturbance_friction_factor_walk_per_sqrt_s", disturbance.friction_factor_walk},
                               {"nees_mean", stochastic->nees_mean},
                               {"nis_mean", stochastic->nis_mean},
                               {"nees_in_bounds_share", stochastic->nees_in_bounds},
                               {"nees_above_bounds_share", stochastic->nees_above_bounds},
                               {"nis_in_bounds_share", stochastic->nis_in_bounds},
                               {"nees_bounds", {stochastic->nees_bounds.low, stochastic->nees_bounds.high}},
                               {"nis_bounds", {stochastic->nis_bounds.low, stochastic->nis_bounds.high}},
                               {"ekf_rms_clutch_speed_rad_s", stochastic->rms_clutch_speed},
                               {"ekf_rms_clutch_torque_Nm", stochastic->rms_clutch_torque}};
      j["closed_loop"] = run_json(vehicles[0].first + " (LQR fed by the EKF)", *closed_loop);
      j["closed_loop"].erase("events");
    }
    return j;
  };
  if (c.out.json) {
    if (runs.size() == 1) {
      std::cout << first_json().dump(2) << "\n";
    } else {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      list.push_back(first_json());
      for (std::size_t k = 1; k < runs.size(); ++k) list.push_back(run_json(vehicles[k].first, runs[k]));
      std::cout << list.dump(2) << "\n";
    }
  } else {
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto& m = runs[k].metrics;
      std::printf("%s %d→%d at %.1f km/h: accel %.3f m/s², drop %.3f m/s², speed change %+.3f km/h, %.3f s, max "
                  "|jerk| %.2f m/s³, clutch %.0f J, synchronizer %.1f J, HPA %.2f kJ\n",
                  vehicles[k].first.c_str(), c.from, c.to, units::mps_to_kmh(runs[k].options.speed), m.accel_before,
                  m.accel_drop, units::mps_to_kmh(m.speed_change), m.duration, m.max_abs_jerk, m.clutch_work,
                  m.synchronizer_work, m.hydraulic_energy / 1e3);
    }
    if (ekf)
      std::printf("EKF over the engagement (%d runs): clutch speed RMS %.3f rad/s (model alone %.3f), clutch torque "
                  "RMS %.2f N·m (model alone %.2f); NEES %.2f, NIS %.2f; clutch friction factor %.4f (true %.4f)\n",
                  ekf->runs, ekf->rms_clutch_speed, ekf->open_loop_rms_clutch_speed, ekf->rms_clutch_torque,
                  ekf->open_loop_rms_clutch_torque, ekf->nees_mean, ekf->nis_mean, ekf->friction_factor_mean,
                  ekf->friction_factor_true);
    if (stochastic)
      std::printf(
          "EKF on %d truths of their own (disturbances per 1 ms sample: engine %.2f, road %.0f, clutch %.2f "
          "N·m): NEES %.2f in [%.2f, %.2f] (%.0f %% of the steps within, %.0f %% above), NIS %.2f (%.0f %% within)\n",
          stochastic->runs, disturbance.engine_torque, disturbance.road_torque, disturbance.clutch_torque,
          stochastic->nees_mean, stochastic->nees_bounds.low, stochastic->nees_bounds.high,
          100.0 * stochastic->nees_in_bounds, 100.0 * stochastic->nees_above_bounds, stochastic->nis_mean,
          100.0 * stochastic->nis_in_bounds);
  }
  if (!c.out.output.empty()) {
    ResultFile file(c.out.output, command_line(), to_toml(vehicles[0].second));
    for (std::size_t k = 0; k < runs.size(); ++k) {
      experiments::write_trajectory(file, runs[k].trajectory,
                                    runs.size() == 1 ? "/series" : "/runs/" + vehicles[k].first + "/series");
      file.write_attribute(runs.size() == 1 ? "/summary" : "/runs/" + vehicles[k].first + "/summary", "json",
                           run_json(vehicles[k].first, runs[k]).dump());
    }
    if (ekf) {
      file.write_dataset("/ekf/time_s", ekf->time, {ekf->time.size()}, "s");
      auto put = [&](const char* name, const std::vector<double>& v, const char* unit) {
        file.write_dataset(std::string("/ekf/") + name, v, {v.size()}, unit);
      };
      put("clutch_speed_estimate_rad_per_s", ekf->clutch_speed_estimate, "rad/s");
      put("clutch_speed_sigma_rad_per_s", ekf->clutch_speed_sigma, "rad/s");
      put("clutch_torque_estimate_Nm", ekf->clutch_torque_estimate, "N*m");
      put("clutch_torque_sigma_Nm", ekf->clutch_torque_sigma, "N*m");
      put("open_loop_clutch_speed_rad_per_s", ekf->open_loop_clutch_speed, "rad/s");
      put("open_loop_clutch_torque_Nm", ekf->open_loop_clutch_torque, "N*m");
      put("clutch_friction_factor_estimate", ekf->friction_factor_estimate, "1");
      put("clutch_friction_factor_sigma", ekf->friction_factor_sigma, "1");
    }
    file.commit();
  }
}

}  // namespace

void add_gearshift_command(CLI::App& app) {
  auto c = std::make_shared<GearShiftCommand>();
  auto* sub = app.add_subcommand("gearshift", "Power-on gear shift with HPM torque compensation (thesis 6.2, Fig. 6.6-6.7)");
  sub->add_option("--from", c->from, "gear before the shift")->capture_default_str();
  sub->add_option("--to", c->to, "gear after it (a neighbour)")->capture_default_str();
  sub->add_option("--speed-kmh", c->speed_kmh, "vehicle speed [km/h]; 0: the engine at 1900 rpm (up) / 1200 rpm (down)")
      ->capture_default_str();
  sub->add_option("--pedal", c->pedal, "pedal α of eq (2.17): engine torque / full-load torque")->capture_default_str();
  sub->add_option("--pressure-MPa", c->pressure_MPa, "HPA pressure at the start [MPa]")->capture_default_str();
  sub->add_flag("--compare", c->compare, "also run the original truck at the same operating point");
  sub->add_option("--estimator", c->estimator, "none, or ekf: estimate the clutch speed and torque (thesis 6.3)")
      ->check(CLI::IsMember({"none", "ekf"}))
      ->capture_default_str();
  sub->add_option("--runs", c->runs,
                  "Monte-Carlo runs of the EKF (noise seeds seed, seed+1, ...), and as many disturbed truths for its "
                  "consistency test")
      ->capture_default_str();
  sub->add_option("--seed", c->seed, "first noise seed")->capture_default_str();
  c->vehicle.add_to(*sub);
  c->out.add_to(*sub);
  sub->callback([c] { run_gearshift(*c); });
}

}  // namespace hhv::cli
