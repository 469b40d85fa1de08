// The driveline-vibration commands (thesis chapter 4):
//   modal    --model NAME|FILE [--mode M] [--gear N] [--mass KG] [--hpm-clutch-stiffness K]
//            natural frequencies (undamped, rigid-body modes as 0; damped |λ|/2π), damping ratios, shapes
//   frf      ... --input NODE [--f-min HZ --f-max HZ --points N]: receptance of every DOF
//   response ... --excitation engine|hpm: steady response to the source's torque normalized to 1 N·m
//            mean, over a speed range (Fig. 4.16)
//   sensitivity ... --parameter hpm-clutch-stiffness|mass --values a,b,c: frequencies and FRFs (Fig. 4.17-4.18)
//   calibrate-driveline --model phhv14-prior [--write FILE.toml]: fit the 14-DOF model to Table 4.3
// Each prints a table and a one-line summary, or JSON with --json, and writes HDF5 with -o FILE.h5.
// add_vibration_command() also registers `excitation` (cmd_excitation.cpp) and `quarter-car`
// (cmd_quarter_car.cpp).
#include <CLI/CLI.hpp>
#include <cmath>
#include <complex>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/result_file.hpp"
#include "core/summary.hpp"
#include "core/vehicle_config.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/report.hpp"
#include "experiments/cli/vibration_options.hpp"
#include "experiments/vibration_reports.hpp"
#include "vibration/calibrate.hpp"
#include "vibration/modal.hpp"
#include "vibration/network.hpp"
#include "vibration/speed_response.hpp"

namespace hhv::cli {
namespace {

using vibration::Network;
using vibration::System;

struct Output {
  std::string output;
  bool json = false;
  void add_to(CLI::App& c) {
    add_output_option(c, output, "write results to this HDF5 file");
    c.add_flag("--json", json, "print the summary as JSON");
  }
};

void run_modes(const ModelOptions& opt, const Output& out) {
  if (!out.output.empty()) check_output_path(out.output);
  const Network n = opt.network();
  const System sys = opt.system(n);
  const experiments::ModalReport r = experiments::modal_report(n, sys);
  const vibration::ModalResult& m = r.modes;
  const std::vector<double>& damped_f = r.damped_natural_frequencies_Hz;
  const std::vector<double>& zeta = r.damping_ratios;
  if (out.json) {
    nlohmann::ordered_json j = to_json(r.summary);
    j["dof_names"] = sys.dof_names;
    j["frequencies_Hz"] =
        std::vector<double>(m.frequencies_Hz.data(), m.frequencies_Hz.data() + m.frequencies_Hz.size());
    j["damped_natural_frequencies_Hz"] = damped_f;
    j["damping_ratios"] = zeta;
    nlohmann::ordered_json shapes = nlohmann::ordered_json::array();
    for (int k = 0; k < sys.size(); ++k) {
      std::vector<double> col(static_cast<std::size_t>(sys.size()));
      for (int d = 0; d < sys.size(); ++d) col[static_cast<std::size_t>(d)] = m.plot_shapes(d, k);
      shapes.push_back(col);
    }
    j["plot_shapes"] = shapes;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%-4s %14s %16s %8s  %s\n", "mode", "undamped_Hz", "damped_nat_Hz", "zeta", "shape (plot-normalized)");
    for (int k = 0; k < sys.size(); ++k) {
      const std::size_t ku = static_cast<std::size_t>(k);
      std::printf("%-4d %14.3f %16.3f %8.4f ", k, m.frequencies_Hz(k), ku < damped_f.size() ? damped_f[ku] : NAN,
                  ku < zeta.size() ? zeta[ku] : NAN);
      for (int d = 0; d < sys.size(); ++d)
        std::printf(" %s=%+.3f", sys.dof_names[static_cast<std::size_t>(d)].c_str(), m.plot_shapes(d, k));
      std::printf("\n");
    }
    print_summary(std::cout, r.summary, false);
  }
  if (!out.output.empty()) {
    ResultFile f(out.output, command_line(), r.network_toml);
    experiments::write_modal_report(f, r);
    f.write_summary(r.summary);
    f.commit();
  }
}

struct FrfOptions {
  std::string input = "engine";
  double f_min = 0.5;
  double f_max = 250.0;
  int points = 500;
};

void run_frf(const ModelOptions& opt, const FrfOptions& fo, const Output& out) {
  if (!out.output.empty()) check_output_path(out.output);
  const Network n = opt.network();
  const System sys = opt.system(n);
  const int input = sys.dof_of(fo.input);
  const std::vector<double> w = vibration::frequency_grid_rad(fo.f_min, fo.f_max, fo.points);
  const Eigen::MatrixXcd H = vibration::frf(sys, input, w);
  const double two_pi = 2.0 * std::numbers::pi;

  Summary s("frf");
  experiments::add_model_summary(s, n, sys);
  s.add("input", sys.dof_names[static_cast<std::size_t>(input)]);
  s.add("points", fo.points);
  NamedValues peak_f, peak_amp;
  for (int d = 0; d < sys.size(); ++d) {
    const Eigen::VectorXd mag = H.row(d).cwiseAbs().transpose();
    const Eigen::Index at = vibration::resonance_peak(mag);
    peak_f.emplace_back(sys.dof_names[static_cast<std::size_t>(d)], w[static_cast<std::size_t>(at)] / two_pi);
    peak_amp.emplace_back(sys.dof_names[static_cast<std::size_t>(d)], mag(at));
  }
  s.add("resonance_peak_frequency_Hz", peak_f, "Hz");
  s.add("resonance_peak_receptance_rad_per_Nm", peak_amp, "rad/(N*m)");

  if (out.json) {
    nlohmann::ordered_json j = to_json(s);
    j["dof_names"] = sys.dof_names;
    std::vector<double> f(w.size());
    for (std::size_t k = 0; k < w.size(); ++k) f[k] = w[k] / two_pi;
    j["frequencies_Hz"] = f;
    nlohmann::ordered_json amp = nlohmann::ordered_json::object();
    for (int d = 0; d < sys.size(); ++d) {
      std::vector<double> a(w.size());
      for (std::size_t k = 0; k < w.size(); ++k) a[k] = std::abs(H(d, static_cast<Eigen::Index>(k)));
      amp[sys.dof_names[static_cast<std::size_t>(d)]] = a;
    }
    j["amplitude_rad_per_Nm"] = amp;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%-22s %14s %18s\n", "dof", "peak_Hz", "peak_rad_per_Nm");
    for (std::size_t d = 0; d < peak_f.size(); ++d)
      std::printf("%-22s %14.3f %18.6g\n", peak_f[d].first.c_str(), peak_f[d].second, peak_amp[d].second);
    print_summary(std::cout, s, false);
  }
  if (!out.output.empty()) {
    ResultFile file(out.output, command_line(), vibration::to_toml(n));
    std::vector<double> f(w.size());
    for (std::size_t k = 0; k < w.size(); ++k) f[k] = w[k] / two_pi;
    file.write_dataset("/frf/frequencies_Hz", f, {f.size()}, "Hz");
    std::vector<double> amp, phase;
    for (int d = 0; d < sys.size(); ++d)
      for (std::size_t k = 0; k < w.size(); ++k) {
        amp.push_back(std::abs(H(d, static_cast<Eigen::Index>(k))));
        phase.push_back(std::arg(H(d, static_cast<Eigen::Index>(k))));
      }
    const std::size_t nd = static_cast<std::size_t>(sys.size());
    file.write_dataset("/frf/amplitude", amp, {nd, w.size()}, "rad/(N*m)");
    file.write_dataset("/frf/phase", phase, {nd, w.size()}, "rad");
    file.write_attribute("/frf", "dof_names", experiments::join_names(sys.dof_names));
    file.write_attribute("/frf", "input", sys.dof_names[static_cast<std::size_t>(input)]);
    file.write_summary(s);
    file.commit();
  }
}

struct CalibrateOptions {
  std::string model = "phhv14-prior";
  std::string write;
  std::string output;
  int restarts = 12;
  bool json = false;
};

void run_calibrate(const CalibrateOptions& o) {
  if (!o.output.empty()) check_output_path(o.output);
  if (!o.write.empty()) check_output_path(o.write);
  const Network prior = vibration::load_driveline(o.model);
  vibration::CalibrationSpec spec = vibration::phhv14_spec(prior);
  spec.restarts = o.restarts;
  const vibration::CalibrationResult r = vibration::calibrate(prior, spec);
  const std::vector<double> t = spec.targets_Hz;
  Summary s("calibrate-driveline");
  s.add("model", prior.name).add("evaluations", static_cast<long long>(r.evaluations));
  s.add("prior_cost", r.prior_cost, "1").add("cost", r.cost, "1");
  double worst = 0.0;
  for (std::size_t k = 0; k < t.size() && k < r.frequencies_Hz.size(); ++k)
    if (!std::isnan(t[k])) worst = std::max(worst, std::abs(r.frequencies_Hz[k] / t[k] - 1.0));
  s.add("worst_relative_error", worst, "1");
  if (o.json) {
    nlohmann::ordered_json j = to_json(s);
    j["targets_Hz"] = nlohmann::ordered_json::array();
    for (double v : t) j["targets_Hz"].push_back(std::isnan(v) ? nlohmann::ordered_json() : nlohmann::ordered_json(v));
    j["prior_frequencies_Hz"] = r.prior_frequencies_Hz;
    j["frequencies_Hz"] = r.frequencies_Hz;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%-5s %12s %12s %14s %10s\n", "mode", "thesis_Hz", "prior_Hz", "calibrated_Hz", "error_%");
    for (std::size_t k = 0; k < r.frequencies_Hz.size(); ++k) {
      const double tk = k < t.size() ? t[k] : NAN;
      std::printf("%-5zu %12.1f %12.1f %14.1f %10.2f\n", k + 1, tk, r.prior_frequencies_Hz[k], r.frequencies_Hz[k],
                  100.0 * (r.frequencies_Hz[k] / tk - 1.0));
    }
    print_summary(std::cout, s, false);
  }
  if (!o.output.empty()) {
    ResultFile f(o.output, command_line(), vibration::to_toml(r.network));
    f.write_dataset("/calibration/targets_Hz", t, {t.size()}, "Hz");  // NaN: not in the text
    f.write_dataset("/calibration/prior_frequencies_Hz", r.prior_frequencies_Hz, {r.prior_frequencies_Hz.size()}, "Hz");
    f.write_dataset("/calibration/frequencies_Hz", r.frequencies_Hz, {r.frequencies_Hz.size()}, "Hz");
    f.write_summary(s);
    f.commit();
  }
  if (!o.write.empty()) {
    Network n = r.network;
    n.description = "PHHV 14-DOF torsional model (thesis eq 4.1-4.16), calibrated to Table 4.3";
    write_file_atomically(o.write,
                          "# PHHV 14-DOF torsional model (thesis eq 4.1-4.16), calibrated to Table 4.3.\n"
                          "# GENERATED by `hhv calibrate-driveline --model " + o.model + " --write " + o.write + "`\n"
                          "# from " + prior.name + " (engineering priors; see that file and docs/vibration.md).\n"
                          "# Groups keep the lumped inertias of Table 4.4, so [reduction] gives phhv6 exactly.\n" +
                          vibration::to_toml(n));
  }
}

struct ResponseOptions {
  std::string excitation = "engine";
  std::optional<double> speed_min_rpm, speed_max_rpm;
  int points = 200;
  std::optional<double> max_order;
};

// Speed sweep of the steady response to the source's torque normalized to 1 N·m mean (Fig. 4.16).
void run_response(const ModelOptions& opt, const ExcitationFlags& ef, const ResponseOptions& ro, const Output& out) {
  if (!out.output.empty()) check_output_path(out.output);
  vibration::SpeedSweepOptions sweep;
  sweep.source = vibration::parse_excitation_source(ro.excitation);
  sweep.excitation = ef.operating_point();
  sweep.speed_min_rpm = ro.speed_min_rpm;
  sweep.speed_max_rpm = ro.speed_max_rpm;
  sweep.points = ro.points;
  sweep.max_order = ro.max_order;
  const Network n = opt.network();
  const System sys = opt.system(n);
  const VehicleConfig v = load_vehicle(ef.vehicle);
  const vibration::SpeedResponse r = vibration::speed_response(n, sys, v, sweep);
  const std::vector<double>& speeds = r.speeds_rpm;
  const std::vector<double>& amp = r.amplitude;
  const std::size_t nd = static_cast<std::size_t>(sys.size()), ns = r.speeds();

  Summary s("response");
  experiments::add_model_summary(s, n, sys);
  s.add("excitation", ro.excitation);
  s.add("speed_min_rpm", r.range.min_rpm, "rpm").add("speed_max_rpm", r.range.max_rpm, "rpm").add("points", ro.points);
  NamedValues peak, at;
  for (std::size_t d = 0; d < nd; ++d) {
    const std::size_t best = r.peak_index(d);
    peak.emplace_back(sys.dof_names[d], r.amplitude_at(d, best));
    at.emplace_back(sys.dof_names[d], speeds[best]);
  }
  s.add("peak_amplitude_rad_per_Nm", peak, "rad/(N*m)");
  s.add("peak_at_speed_rpm", at, "rpm");
  if (out.json) {
    nlohmann::ordered_json j = to_json(s);
    j["dof_names"] = sys.dof_names;
    j["speeds_rpm"] = speeds;
    j["vehicle_speed_km_per_h"] = r.vehicle_speed_km_per_h;
    nlohmann::ordered_json a = nlohmann::ordered_json::object();
    for (std::size_t d = 0; d < nd; ++d)
      a[sys.dof_names[d]] =
          std::vector<double>(amp.begin() + static_cast<long>(d * ns), amp.begin() + static_cast<long>((d + 1) * ns));
    j["amplitude_rad_per_Nm"] = a;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%-22s %18s %14s\n", "dof", "peak_rad_per_Nm", "at_rpm");
    for (std::size_t d = 0; d < nd; ++d)
      std::printf("%-22s %18.6g %14.1f\n", peak[d].first.c_str(), peak[d].second, at[d].second);
    print_summary(std::cout, s, false);
  }
  if (!out.output.empty()) {
    ResultFile f(out.output, command_line(), vibration::to_toml(n));
    f.write_series("source_speed_rpm", speeds, "rpm");
    f.write_series("vehicle_speed_km_per_h", r.vehicle_speed_km_per_h, "km/h");
    f.write_series("excitation_max_harmonic_ratio", r.excitation_max_harmonic_ratio, "1");
    for (std::size_t d = 0; d < nd; ++d)
      f.write_series("amplitude_" + sys.dof_names[d], std::span<const double>(amp.data() + d * ns, ns), "rad/(N*m)");
    f.write_dataset("/response/amplitude", amp, {nd, ns}, "rad/(N*m)");
    f.write_attribute("/response", "dof_names", experiments::join_names(sys.dof_names));
    f.write_attribute("/response", "excitation", ro.excitation);
    f.write_summary(s);
    f.commit();
  }
}

struct SensitivityOptions {
  std::string parameter;
  std::vector<double> values;
};

// Natural frequencies and FRFs for a list of values of one parameter (Fig. 4.17, 4.18).
void run_sensitivity(const ModelOptions& base, const SensitivityOptions& so, const FrfOptions& fo, const Output& out) {
  if (!out.output.empty()) check_output_path(out.output);
  HHV_THROW_UNLESS(!so.values.empty(), "--values: give at least one value");
  const bool stiffness = so.parameter == "hpm-clutch-stiffness";
  const std::string units = stiffness ? "N*m/rad" : "kg";
  const std::vector<double> w = vibration::frequency_grid_rad(fo.f_min, fo.f_max, fo.points);
  const double two_pi = 2.0 * std::numbers::pi;
  std::vector<std::vector<double>> undamped, damped;
  std::vector<Eigen::MatrixXcd> H;
  std::vector<std::string> dofs;
  Network first;
  for (std::size_t i = 0; i < so.values.size(); ++i) {
    ModelOptions o = base;
    if (stiffness)
      o.hpm_clutch_stiffness = so.values[i];
    else
      o.mass_kg = so.values[i];
    const Network n = o.network();
    const System sys = o.system(n);
    if (i == 0) {
      first = n;
      dofs = sys.dof_names;
    }
    const vibration::ModalResult m = vibration::modal_analysis(sys);
    undamped.emplace_back(m.frequencies_Hz.data(), m.frequencies_Hz.data() + m.frequencies_Hz.size());
    damped.push_back(vibration::damped_natural_frequencies_Hz(sys));
    H.push_back(vibration::frf(sys, sys.dof_of(fo.input), w));
  }
  const std::size_t nv = so.values.size(), nd = dofs.size(), nf = w.size();
  Summary s("sensitivity");
  s.add("model", first.name).add("mode", first.mode.empty() ? std::string("as-file") : first.mode);
  s.add("parameter", so.parameter).add("input", fo.input).add("values", static_cast<int>(nv));
  NamedValues hpm_mode;  // the lowest flexible undamped frequency per value, for the one-line summary
  for (std::size_t i = 0; i < nv; ++i) {
    double f1 = 0.0;
    for (double f : undamped[i])
      if (f > 0.0) {
        f1 = f;
        break;
      }
    hpm_mode.emplace_back(format_number(so.values[i]), f1);
  }
  s.add("first_flexible_frequency_Hz", hpm_mode, "Hz");
  if (out.json) {
    nlohmann::ordered_json j = to_json(s);
    j["parameter_values"] = so.values;
    j["dof_names"] = dofs;
    j["frequencies_Hz"] = undamped;
    j["damped_natural_frequencies_Hz"] = damped;
    std::cout << j.dump(2) << "\n";
  } else {
    for (std::size_t i = 0; i < nv; ++i) {
      std::printf("%s = %-10s", so.parameter.c_str(), format_number(so.values[i]).c_str());
      for (double f : damped[i]) std::printf(" %9.3f", f);
      std::printf("  Hz (damped natural)\n");
    }
    print_summary(std::cout, s, false);
  }
  if (!out.output.empty()) {
    ResultFile f(out.output, command_line(), vibration::to_toml(first));
    f.write_dataset("/points/" + std::string(stiffness ? "hpm_clutch_stiffness_Nm_per_rad" : "vehicle_mass_kg"),
                    so.values, {nv}, units);
    std::vector<double> fu, fdm;
    for (std::size_t i = 0; i < nv; ++i)
      for (std::size_t k = 0; k < nd; ++k) {
        fu.push_back(undamped[i][k]);
        fdm.push_back(k < damped[i].size() ? damped[i][k] : std::nan(""));
      }
    f.write_dataset("/points/frequencies_Hz", fu, {nv, nd}, "Hz");
    f.write_dataset("/points/damped_natural_frequencies_Hz", fdm, {nv, nd}, "Hz");
    std::vector<double> fr(nf);
    for (std::size_t k = 0; k < nf; ++k) fr[k] = w[k] / two_pi;
    f.write_dataset("/frf/frequencies_Hz", fr, {nf}, "Hz");
    for (std::size_t i = 0; i < nv; ++i) {
      std::vector<double> a;
      for (std::size_t d = 0; d < nd; ++d)
        for (std::size_t k = 0; k < nf; ++k)
          a.push_back(std::abs(H[i](static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(k))));
      f.write_dataset("/points/" + std::to_string(i) + "/frf_amplitude", a, {nd, nf}, "rad/(N*m)");
    }
    f.write_attribute("/points", "dof_names", experiments::join_names(dofs));
    f.write_attribute("/points", "parameter", so.parameter);
    f.write_attribute("/points", "input", fo.input);
    f.write_summary(s);
    f.commit();
  }
}

}  // namespace

void add_vibration_command(CLI::App& app) {
  auto mo = std::make_shared<ModelOptions>();
  auto mout = std::make_shared<Output>();
  auto* modal =
      app.add_subcommand("modal", "Natural frequencies, damping ratios and mode shapes of a driveline (ch. 4)");
  mo->add_to(*modal);
  mout->add_to(*modal);
  modal->callback([mo, mout] { run_modes(*mo, *mout); });

  auto fm = std::make_shared<ModelOptions>();
  auto fo = std::make_shared<FrfOptions>();
  auto fout = std::make_shared<Output>();
  auto* frf = app.add_subcommand("frf", "Frequency response H = (K - w^2 J + i w C)^-1 to a unit torque at a node");
  fm->add_to(*frf);
  frf->add_option("--input", fo->input, "excited node (engine, hpm, or any node/DOF name)")->capture_default_str();
  frf->add_option("--f-min", fo->f_min, "lowest frequency [Hz]")->capture_default_str();
  frf->add_option("--f-max", fo->f_max, "highest frequency [Hz]")->capture_default_str();
  grid_points(frf->add_option("--points", fo->points, "number of frequencies"))->capture_default_str();
  fout->add_to(*frf);
  frf->callback([fm, fo, fout] { run_frf(*fm, *fo, *fout); });

  auto co = std::make_shared<CalibrateOptions>();
  auto* cal = app.add_subcommand("calibrate-driveline", "Calibrate the 14-DOF driveline to Table 4.3 (NLopt BOBYQA)");
  cal->add_option("--model", co->model, "uncalibrated 14-DOF network")->capture_default_str();
  cal->add_option("--write", co->write, "write the calibrated network as TOML here");
  cal->add_option("--restarts", co->restarts, "perturbed restarts after the start from the prior")
      ->capture_default_str();
  add_output_option(*cal, co->output, "write the frequencies to this HDF5 file");
  cal->add_flag("--json", co->json, "print the summary as JSON");
  cal->callback([co] { run_calibrate(*co); });

  auto rm = std::make_shared<ModelOptions>();
  auto re = std::make_shared<ExcitationFlags>();
  auto ro = std::make_shared<ResponseOptions>();
  auto rout = std::make_shared<Output>();
  auto* resp = app.add_subcommand("response",
                                  "Response to engine or HPM torque normalized to 1 N*m mean, over speed (Fig. 4.16)");
  rm->add_to(*resp);
  resp->add_option("--excitation", ro->excitation, "engine or hpm")
      ->check(CLI::IsMember({"engine", "hpm"}))
      ->capture_default_str();
  resp->add_option("--speed-min-rpm", ro->speed_min_rpm,
                   "lowest source speed [rpm] (default: engine idle, or its HPM equivalent)");
  resp->add_option("--speed-max-rpm", ro->speed_max_rpm, "highest source speed [rpm]");
  grid_points(resp->add_option("--points", ro->points, "speeds, geometrically spaced"))->capture_default_str();
  resp->add_option("--max-order", ro->max_order, "highest excitation order used (default 12 engine, 72 HPM)");
  re->add_to(*resp);
  rout->add_to(*resp);
  resp->callback([rm, re, ro, rout] { run_response(*rm, *re, *ro, *rout); });

  auto sm = std::make_shared<ModelOptions>();
  auto so = std::make_shared<SensitivityOptions>();
  auto sf = std::make_shared<FrfOptions>();
  sf->input = "hpm";
  auto sout = std::make_shared<Output>();
  auto* sens = app.add_subcommand(
      "sensitivity", "Natural frequencies and FRFs over HPM clutch stiffness or vehicle mass (Fig. 4.17-4.18)");
  sm->add_to(*sens);
  sens->add_option("--parameter", so->parameter, "hpm-clutch-stiffness or mass")
      ->check(CLI::IsMember({"hpm-clutch-stiffness", "mass"}))
      ->required();
  sens->add_option("--values", so->values, "parameter values, e.g. 3300,7000,10700")->delimiter(',')->required();
  sens->add_option("--input", sf->input, "excited node")->capture_default_str();
  sens->add_option("--f-min", sf->f_min, "lowest frequency [Hz]")->capture_default_str();
  sens->add_option("--f-max", sf->f_max, "highest frequency [Hz]")->capture_default_str();
  grid_points(sens->add_option("--points", sf->points, "number of frequencies"))->capture_default_str();
  sout->add_to(*sens);
  sens->callback([sm, so, sf, sout] { run_sensitivity(*sm, *so, *sf, *sout); });

  add_excitation_commands(app);
  add_quarter_car_commands(app);
}

}  // namespace hhv::cli
