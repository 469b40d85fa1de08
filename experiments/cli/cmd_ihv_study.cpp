// `hhv ihv-study [--cycle wltc_class3b] [--grid-soc N] [--grid-pressure N] [--oil-volume-points N]
// [--cev F] [--iev F] [--ihv F] [--set VEHICLE:KEY=VALUE ...] [-o F.h5] [--json]`: the case study of
// thesis ch. 7 (§7.4, Fig. 7.4–7.10, Table 7.4): the CEV, the IEV and the IHV on the same cycle,
// each by its DP (controllers/ev_run.hpp), with their energy, SoC and HPA pressure, the relative
// differences the thesis reports (IHV +40 % vs CEV, +34 % vs IEV), every run's energy audit, and
// the quarter-car frequencies of the three vehicles (§7.5, Table 7.5). HDF5: each vehicle's series.
#include <CLI/CLI.hpp>
#include <array>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "controllers/ev_run.hpp"
#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/ev_config.hpp"
#include "core/format.hpp"
#include "core/result_file.hpp"
#include "core/units.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/progress_bar.hpp"
#include "vibration/quarter_car.hpp"

namespace hhv::cli {
namespace {

using Json = nlohmann::ordered_json;

struct IhvStudyCommand {
  CycleOptions cycle{"wltc_class3b", 1.0};
  std::array<std::string, 3> vehicles = {"suv_cev", "suv_iev", "suv_ihv"};
  std::vector<std::string> overrides;  // VEHICLE:KEY=VALUE
  std::string data_dir;
  ctl::EvRunOptions run;
  double pressure_initial_MPa = -1.0;
  double pressure_tolerance_MPa = 0.2;
  OutputOptions output;
};

constexpr std::array<const char*, 3> kKinds = {"cev", "iev", "ihv"};

std::vector<std::string> overrides_for(const IhvStudyCommand& c, const std::string& kind) {
  std::vector<std::string> out;
  for (const std::string& o : c.overrides) {
    const auto colon = o.find(':');
    HHV_THROW_UNLESS(colon != std::string::npos && colon > 0,
                     "--set " + o + ": expected VEHICLE:KEY=VALUE with VEHICLE cev, iev or ihv");
    const std::string who = o.substr(0, colon);
    HHV_THROW_UNLESS(who == "cev" || who == "iev" || who == "ihv",
                     "--set " + o + ": the vehicle '" + who + "' is not cev, iev or ihv");
    if (who == kind) out.push_back(o.substr(colon + 1));
  }
  return out;
}

Json audit_json(const ctl::EvEnergyAudit& a) {
  const auto kwh = [](double j) { return j / 3.6e6; };
  return {{"battery_kWh", kwh(a.battery)},
          {"kinetic_kWh", kwh(a.kinetic)},
          {"road_load_kWh", kwh(a.road_load)},
          {"brakes_kWh", kwh(a.brakes)},
          {"machine_losses_kWh", kwh(a.machine_losses)},
          {"transmission_losses_kWh", kwh(a.transmission_losses)},
          {"hydraulic_losses_kWh", kwh(a.hydraulic_losses)},
          {"battery_losses_kWh", kwh(a.battery_losses)},
          {"hydraulic_storage_kWh", kwh(a.hydraulic_storage)},
          {"auxiliaries_kWh", kwh(a.auxiliaries)},
          {"residual_kWh", kwh(a.residual)},
          {"energy_cycled_kWh", kwh(a.energy_cycled)},
          {"residual_relative", a.residual_relative()}};
}

Json run_json(const ctl::EvRun& r) {
  Json j;
  j["vehicle"] = r.vehicle;
  j["energy_kWh"] = r.energy / 3.6e6;
  j["energy_kWh_per_100km"] = r.energy_kWh_per_100km();
  j["distance_km"] = r.distance / 1e3;
  j["soc_initial"] = r.soc_initial;
  j["soc_final"] = r.soc_final;
  if (r.kind == EvKind::Ihv) {
    j["p_initial_MPa"] = units::Pa_to_MPa(r.pressure_initial);
    j["p_final_MPa"] = units::Pa_to_MPa(r.pressure_final);
    j["p_window_MPa"] = units::Pa_to_MPa(r.pressure_window);
  }
  j["energy_audit"] = audit_json(r.audit);
  j["grid"] = {{"state_nodes", r.state_nodes}, {"controls", r.controls}};
  j["evaluations"] = r.evaluations;
  j["setup_s"] = r.setup_seconds;
  j["solve_s"] = r.solve_seconds;
  j["threads"] = r.threads;
  return j;
}

void write_run(ResultFile& f, const std::string& g, const ctl::EvRun& r) {
  const std::size_t n = r.steps.size();
  const auto column = [&](const char* name, const char* unit, auto get) {
    std::vector<double> v(n);
    for (std::size_t k = 0; k < n; ++k) v[k] = get(r.steps[k]);
    f.write_dataset(g + "/" + name, v, {n}, unit);
  };
  using R = ctl::EvStepRecord;
  column("time_s", "s", [](const R& s) { return s.time; });
  column("speed_kmh", "km/h", [](const R& s) { return units::mps_to_kmh(s.speed); });
  column("soc", "1", [](const R& s) { return s.soc; });
  column("battery_power_kW", "kW", [](const R& s) { return s.battery_power / 1e3; });
  column("battery_current_A", "A", [](const R& s) { return s.battery_current; });
  column("rear_share", "1", [](const R& s) { return s.rear_share; });
  column("front_speed_rpm", "rpm", [](const R& s) { return units::rad_per_s_to_rpm(s.front_speed); });
  column("front_torque_Nm", "N m", [](const R& s) { return s.front_torque; });
  column("rear_speed_rpm", "rpm", [](const R& s) { return units::rad_per_s_to_rpm(s.rear_speed); });
  column("rear_torque_Nm", "N m", [](const R& s) { return s.rear_torque; });
  column("front_power_kW", "kW", [](const R& s) { return s.front_power / 1e3; });
  column("rear_power_kW", "kW", [](const R& s) { return s.rear_power / 1e3; });
  column("brake_power_kW", "kW", [](const R& s) { return s.brake_power / 1e3; });
  if (r.kind == EvKind::Ihv) {
    column("hpa_pressure_MPa", "MPa", [](const R& s) { return units::Pa_to_MPa(s.pressure); });
    column("hpa_gas_volume_L", "L", [](const R& s) { return s.gas_volume * 1e3; });
    column("oil_volume_in_L", "L", [](const R& s) { return s.oil_volume_in * 1e3; });
    column("cem_speed_rpm", "rpm", [](const R& s) { return units::rad_per_s_to_rpm(s.cem_speed); });
    column("cem_torque_Nm", "N m", [](const R& s) { return s.cem_torque; });
    column("chm_speed_rpm", "rpm", [](const R& s) { return units::rad_per_s_to_rpm(s.chm_speed); });
    column("chm_torque_Nm", "N m", [](const R& s) { return s.chm_torque; });
    column("chm_displacement", "1", [](const R& s) { return s.chm_displacement; });
    column("chm_flow_L_per_s", "L/s", [](const R& s) { return s.chm_flow * 1e3; });
  }
}

void run_ihv_study(const IhvStudyCommand& c) {
  if (!c.output.output.empty()) check_output_path(c.output.output);
  const DriveCycle cycle = c.cycle.load(c.data_dir);
  ctl::EvRunOptions o = c.run;
  o.ev.soc_points = o.ihv.soc_points;  // like with like: one SoC grid for the three vehicles
  o.pressure_initial = c.pressure_initial_MPa > 0.0 ? units::MPa_to_Pa(c.pressure_initial_MPa) : -1.0;
  o.pressure_final_tolerance = units::MPa_to_Pa(c.pressure_tolerance_MPa);
  o.validate();
  std::vector<EvConfig> configs;
  for (std::size_t i = 0; i < 3; ++i) {
    configs.push_back(load_ev_config(c.vehicles[i], overrides_for(c, kKinds[i]), c.data_dir));
    HHV_THROW_UNLESS(static_cast<std::size_t>(configs.back().kind) == i,
                     "--" + std::string(kKinds[i]) + " " + c.vehicles[i] + " is not a vehicle of kind " + kKinds[i]);
  }
  // The IHV first: its 2-D grid is the largest, so a grid beyond the machine's memory is refused
  // before anything is computed.
  std::vector<ctl::EvRun> runs(3);
  for (const std::size_t i : {2, 0, 1}) {
    const plant::EvPlant plant(configs[i], cycle, c.data_dir);
    auto bar = std::make_shared<ProgressBar>("hhv ihv-study " + std::string(kKinds[i]));
    o.progress = [bar](std::size_t done, std::size_t total) { bar->update(done, total); };
    runs[i] = ctl::run_ev_dp(plant, o);
    if (!runs[i].completed()) throw InfeasibleError(runs[i].message);
  }
  const double e_cev = runs[0].energy, e_iev = runs[1].energy, e_ihv = runs[2].energy;
  Json j;
  j["cycle"] = cycle.name();
  for (std::size_t i = 0; i < 3; ++i) j[kKinds[i]] = run_json(runs[i]);
  j["ihv_vs_cev"] = e_ihv / e_cev - 1.0;
  j["ihv_vs_iev"] = e_ihv / e_iev - 1.0;
  j["iev_vs_cev"] = e_iev / e_cev - 1.0;
  j["thesis"] = {{"ihv_vs_cev", 0.40}, {"ihv_vs_iev", 0.34}, {"iev_vs_cev_note", "slightly above 0 (§7.4.4)"}};
  Json q;
  for (const char* kind : kKinds) {
    const vibration::QuarterCarParams qc = vibration::load_quarter_car(kind);
    const auto f = vibration::undamped_frequencies_Hz(qc);
    q[kind] = {{"sprung_mass_kg", qc.sprung_mass},
               {"unsprung_mass_kg", qc.unsprung_mass},
               {"undamped_frequencies_Hz", std::vector<double>(f.begin(), f.end())}};
  }
  j["quarter_car"] = q;

  if (c.output.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s, %.2f km\n", cycle.name().c_str(), runs[0].distance / 1e3);
    for (std::size_t i = 0; i < 3; ++i) {
      const ctl::EvRun& r = runs[i];
      std::printf("%s: %.3f kWh (%.2f kWh/100 km), SoC %.4f -> %.4f", kKinds[i], r.energy / 3.6e6,
                  r.energy_kWh_per_100km(), r.soc_initial, r.soc_final);
      if (r.kind == EvKind::Ihv)
        std::printf(", HPA %.2f -> %.2f MPa", units::Pa_to_MPa(r.pressure_initial), units::Pa_to_MPa(r.pressure_final));
      std::printf(", audit residual %.2e\n", r.audit.residual_relative());
    }
    std::printf("IHV vs CEV %+.1f %% (thesis +40 %%), IHV vs IEV %+.1f %% (thesis +34 %%), IEV vs CEV %+.1f %%\n",
                100.0 * (e_ihv / e_cev - 1.0), 100.0 * (e_ihv / e_iev - 1.0), 100.0 * (e_iev / e_cev - 1.0));
  }
  if (!c.output.output.empty()) {
    ResultFile f(c.output.output, command_line(), to_toml(configs[2]));
    for (std::size_t i = 0; i < 3; ++i) {
      write_run(f, std::string("/") + kKinds[i] + "/series", runs[i]);
      f.write_attribute(std::string("/") + kKinds[i], "config_toml", to_toml(configs[i]));
    }
    f.write_attribute("/summary", "json", j.dump());
    f.commit();
  }
}

}  // namespace

void add_ihv_study_command(CLI::App& app) {
  auto c = std::make_shared<IhvStudyCommand>();
  auto* sub = app.add_subcommand(
      "ihv-study", "CEV, IEV and in-wheel hydraulic hybrid (IHV) energy by DP on one cycle (thesis ch. 7, Table 7.4)");
  sub->add_option("--cycle", c->cycle.cycle, "driving cycle")->capture_default_str();
  sub->add_option("--step", c->cycle.step_s, "time step [s] the cycle is resampled to")->capture_default_str();
  sub->add_option("--cev", c->vehicles[0], "CEV vehicle file or name")->capture_default_str();
  sub->add_option("--iev", c->vehicles[1], "IEV vehicle file or name")->capture_default_str();
  sub->add_option("--ihv", c->vehicles[2], "IHV vehicle file or name")->capture_default_str();
  sub->add_option("--set", c->overrides, "override a key of one vehicle: VEHICLE:section.key=value (cev|iev|ihv)");
  sub->add_option("--data-dir", c->data_dir, "directory searched first for cycles, maps and battery data");
  grid_points(sub->add_option("--grid-soc", c->run.ihv.soc_points, "SoC nodes (all three vehicles)")
                  ->capture_default_str());
  grid_points(sub->add_option("--grid-pressure", c->run.ihv.pressure_points, "IHV HPA pressure nodes")
                  ->capture_default_str());
  grid_points(sub->add_option("--oil-volume-points", c->run.ihv.oil_volume_points,
                              "IHV hydraulic control levels (odd), besides CHM off")
                  ->capture_default_str(),
              3);
  grid_points(sub->add_option("--split-points", c->run.ev.split_points, "CEV/IEV front/rear split points")
                  ->capture_default_str(),
              1);
  sub->add_option("--p0-MPa", c->pressure_initial_MPa, "IHV HPA start (and end) pressure [MPa]; default the file's");
  sub->add_option("--pressure-tolerance-MPa", c->pressure_tolerance_MPa,
                  "IHV HPA end window half-width around its start [MPa]")
      ->capture_default_str();
  thread_count(sub->add_option("--threads", c->run.threads, "OpenMP threads (0: all cores)")->capture_default_str());
  c->output.add_to(*sub);
  sub->callback([c] { run_ihv_study(*c); });
}

}  // namespace hhv::cli
