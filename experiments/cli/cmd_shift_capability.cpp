// `hhv shift-capability [--cycle NAME ...] [--pressures-MPa 17,40] [--vehicle phhv|FILE] [--mass KG]
// [-o F.h5] [--json]`: can the HPM replace the engine's traction during power-on gear shifts (thesis
// §6.2, Fig. 6.11–6.13; controllers/shift_capability.hpp)? Per cycle the rule-based EMS runs as in
// `hhv simulate` (the "dp" schedule from a DP run of the same cycle); the points of the first cycle's
// schedule and every gear change of each run are tested against the HPM's force at full displacement
// at each pressure and, for the runs, at the HPA pressure the run has at the change. JSON:
// schedule_points and cycles with the compensable shares; HDF5: every point and event, with units.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "controllers/shift_capability.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/result_file.hpp"
#include "core/units.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/ems_reports.hpp"
#include "experiments/run_output.hpp"

namespace hhv::cli {
namespace {

struct ShiftCapabilityCommand {
  VehicleOptions vehicle;
  OutputOptions output;
  EmsCliOptions ems;
  std::vector<std::string> cycles = {"udds", "nedc", "wltc_class3b", "uddshdv"};
  std::vector<double> pressures_MPa = {17.0, 40.0};
  double step_s = 1.0;
};

using Json = nlohmann::ordered_json;

std::string pressure_key(double p_MPa) { return format_number(p_MPa) + "_MPa"; }

// {"17_MPa": value(i), ...}, plus "actual_pressure" when given.
template <class Value>
Json per_pressure(const std::vector<double>& pressures_MPa, Value value) {
  Json j;
  for (std::size_t i = 0; i < pressures_MPa.size(); ++i) j[pressure_key(pressures_MPa[i])] = value(i);
  return j;
}

Json shares_json(const std::vector<double>& pressures_MPa, const std::vector<double>& share, double actual) {
  Json j = per_pressure(pressures_MPa, [&](std::size_t i) { return share[i]; });
  j["actual_pressure"] = actual;
  return j;
}

void write_points(ResultFile& f, const std::string& g, const std::vector<ctl::ShiftPointCapability>& pts,
                  std::size_t np) {
  std::vector<std::int32_t> from, to;
  std::vector<double> pedal, speed, required, available, compensable;
  for (const auto& s : pts) {
    from.push_back(s.from_gear);
    to.push_back(s.to_gear);
    pedal.push_back(s.pedal);
    speed.push_back(units::mps_to_kmh(s.speed));
    required.push_back(s.required_force);
    for (std::size_t i = 0; i < np; ++i) {
      available.push_back(s.available_force[i]);
      compensable.push_back(s.compensable(i) ? 1.0 : 0.0);
    }
  }
  f.write_int_dataset(g + "/from_gear", from, "1");
  f.write_int_dataset(g + "/to_gear", to, "1");
  f.write_dataset(g + "/pedal", pedal, {pedal.size()}, "1");
  f.write_dataset(g + "/speed_kmh", speed, {speed.size()}, "km/h");
  f.write_dataset(g + "/required_N", required, {required.size()}, "N");
  f.write_dataset(g + "/available_N", available, {pts.size(), np}, "N");
  f.write_dataset(g + "/compensable", compensable, {pts.size(), np}, "1");
}

void write_events(ResultFile& f, const std::string& g, const ctl::RunShiftCapability& r, std::size_t np) {
  std::vector<std::int32_t> step, from, to;
  std::vector<double> time, speed, pressure, required, available, actual, compensable, compensable_actual;
  for (const auto& e : r.events) {
    step.push_back(static_cast<std::int32_t>(e.step));
    from.push_back(e.from_gear);
    to.push_back(e.to_gear);
    time.push_back(e.time);
    speed.push_back(units::mps_to_kmh(e.speed));
    pressure.push_back(units::Pa_to_MPa(e.pressure));
    required.push_back(e.required_force);
    actual.push_back(e.available_force_actual);
    compensable_actual.push_back(e.compensable_actual() ? 1.0 : 0.0);
    for (std::size_t i = 0; i < np; ++i) {
      available.push_back(e.available_force[i]);
      compensable.push_back(e.compensable(i) ? 1.0 : 0.0);
    }
  }
  const std::size_t n = r.events.size();
  f.write_int_dataset(g + "/step", step, "1");
  f.write_int_dataset(g + "/from_gear", from, "1");
  f.write_int_dataset(g + "/to_gear", to, "1");
  f.write_dataset(g + "/time_s", time, {n}, "s");
  f.write_dataset(g + "/speed_kmh", speed, {n}, "km/h");
  f.write_dataset(g + "/hpa_pressure_MPa", pressure, {n}, "MPa");
  f.write_dataset(g + "/required_N", required, {n}, "N");
  f.write_dataset(g + "/available_N", available, {n, np}, "N");
  f.write_dataset(g + "/available_actual_N", actual, {n}, "N");
  f.write_dataset(g + "/compensable", compensable, {n, np}, "1");
  f.write_dataset(g + "/compensable_actual", compensable_actual, {n}, "1");
}

void run_shift_capability(const ShiftCapabilityCommand& c) {
  if (!c.output.output.empty()) check_output_path(c.output.output);
  std::vector<double> pressures;
  std::set<double> seen;
  for (double p : c.pressures_MPa) {
    HHV_THROW_UNLESS(seen.insert(p).second, "--pressures-MPa " + format_number(p) + " is given twice");
    pressures.push_back(units::MPa_to_Pa(p));
  }
  ctl::check_pressures(pressures);
  const VehicleConfig vehicle = c.vehicle.load();
  HHV_THROW_UNLESS(vehicle.has_hydraulics(), "--vehicle " + c.vehicle.vehicle + " has no hydraulic drive");
  std::vector<DriveCycle> cycles;
  std::set<std::string> names;
  for (const std::string& name : c.cycles) {
    cycles.push_back(CycleOptions{name, c.step_s}.load(c.vehicle.data_dir));
    HHV_THROW_UNLESS(names.insert(cycles.back().name()).second, "--cycle " + name + " is given twice");
  }
  const ctl::EmsOptions ems = c.ems.resolved();

  const double p_lo = vehicle.hpa.pressure_min, p_hi = vehicle.hpa.pressure_max;
  std::vector<double> outside;
  for (std::size_t i = 0; i < pressures.size(); ++i)
    if (pressures[i] < p_lo || pressures[i] > p_hi) outside.push_back(c.pressures_MPa[i]);
  const std::string range =
      "[" + format_number(units::Pa_to_MPa(p_lo)) + ", " + format_number(units::Pa_to_MPa(p_hi)) + "] MPa";
  for (double p : outside)
    std::cerr << "hhv: note: " << format_number(p) << " MPa lies outside the HPA's working range " << range << "\n";

  std::vector<ctl::CycleShiftCapability> results;
  for (const DriveCycle& cycle : cycles) {
    results.push_back(ctl::cycle_shift_capability(vehicle, cycle, ems, pressures));
    experiments::require_completed(results.back().run);
  }
  const std::size_t np = pressures.size();
  const auto& points = results.front().schedule_points;
  Json j;
  j["vehicle"] = vehicle.name;
  j["mass_kg"] = vehicle.vehicle.mass;
  j["pressures_MPa"] = c.pressures_MPa;
  j["hpa_range_MPa"] = {units::Pa_to_MPa(p_lo), units::Pa_to_MPa(p_hi)};
  j["outside_hpa_range_MPa"] = outside;
  j["schedule"] = results.front().schedule.name();
  j["schedule_cycle"] = results.front().cycle;
  Json sp = Json::array();
  std::vector<int> point_count(np, 0);
  for (const auto& s : points) {
    for (std::size_t i = 0; i < np; ++i) point_count[i] += s.compensable(i) ? 1 : 0;
    sp.push_back({{"from_gear", s.from_gear},
                  {"to_gear", s.to_gear},
                  {"pedal", s.pedal},
                  {"speed_kmh", units::mps_to_kmh(s.speed)},
                  {"required_N", s.required_force},
                  {"available_N", per_pressure(c.pressures_MPa, [&](std::size_t i) { return s.available_force[i]; })},
                  {"compensable", per_pressure(c.pressures_MPa, [&](std::size_t i) { return s.compensable(i); })}});
  }
  j["schedule_points"] = sp;
  j["schedule_compensable_points"] = per_pressure(c.pressures_MPa, [&](std::size_t i) { return point_count[i]; });
  Json cj = Json::array();
  for (const auto& r : results) {
    const auto& s = r.shifts;
    cj.push_back(
        {{"cycle", r.cycle},
         {"schedule", r.schedule.name()},
         {"shift_events", s.events.size()},
         {"power_on_shift_events", s.power_on_events},
         {"compensable_share", shares_json(c.pressures_MPa, s.share, s.share_actual)},
         {"power_on_compensable_share", shares_json(c.pressures_MPa, s.power_on_share, s.power_on_share_actual)}});
  }
  j["cycles"] = cj;

  if (c.output.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("schedule %s (%s): %zu points, compensable", j["schedule"].get<std::string>().c_str(),
                results.front().cycle.c_str(), points.size());
    for (std::size_t i = 0; i < np; ++i)
      std::printf("%s %d at %s MPa", i ? "," : "", point_count[i], format_number(c.pressures_MPa[i]).c_str());
    std::printf("\n");
    for (const auto& r : results) {
      const auto& s = r.shifts;
      std::printf("%s: %zu shifts (%zu power-on), power-on compensable share", r.cycle.c_str(), s.events.size(),
                  s.power_on_events);
      for (std::size_t i = 0; i < np; ++i)
        std::printf("%s %.3f at %s MPa", i ? "," : "", s.power_on_share[i], format_number(c.pressures_MPa[i]).c_str());
      std::printf(", %.3f at the run's pressure\n", s.power_on_share_actual);
    }
  }
  if (!c.output.output.empty()) {
    ResultFile f(c.output.output, command_line(), to_toml(vehicle));
    f.write_dataset("/pressures_MPa", c.pressures_MPa, {np}, "MPa");
    write_points(f, "/schedule_points", points, np);
    for (const auto& r : results) {
      const std::string g = "/cycles/" + r.cycle;
      write_events(f, g + "/shift_events", r.shifts, np);
      f.write_dataset(g + "/compensable_share", r.shifts.share, {np}, "1");
      f.write_dataset(g + "/compensable_share_actual", std::vector<double>{r.shifts.share_actual}, {1}, "1");
      f.write_dataset(g + "/power_on_compensable_share", r.shifts.power_on_share, {np}, "1");
      f.write_dataset(g + "/power_on_compensable_share_actual", std::vector<double>{r.shifts.power_on_share_actual},
                      {1}, "1");
      experiments::write_schedule(f, r.schedule, g + "/schedule");
    }
    f.write_attribute("/summary", "json", j.dump());
    f.commit();
  }
}

}  // namespace

void add_shift_capability_command(CLI::App& app) {
  auto c = std::make_shared<ShiftCapabilityCommand>();
  auto* sub =
      app.add_subcommand("shift-capability",
                         "HPM torque-compensation capability during power-on gear shifts (thesis 6.2, Fig. 6.11-6.13)");
  sub->add_option("--cycle", c->cycles,
                  "driving cycles, comma-separated or repeated; the first gives schedule_points (at 7000 kg "
                  "the PHHV follows the default ones with --cap-demand)")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--step", c->step_s, "time step [s] the cycles are resampled to")->capture_default_str();
  sub->add_option("--pressures-MPa", c->pressures_MPa, "HPA pressures the HPM's force is evaluated at [MPa]")
      ->delimiter(',')
      ->capture_default_str();
  c->vehicle.add_to(*sub);
  c->output.add_to(*sub);
  c->ems.add_to(*sub);
  sub->callback([c] { run_shift_capability(*c); });
}

}  // namespace hhv::cli
