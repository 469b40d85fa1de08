// hhv.dp, hhv.simulate, hhv.compare: `hhv dp`, `hhv simulate` and `hhv compare` at one mass
// (experiments/ems_reports.hpp), their keyword options the commands' flags (experiments/cli/options.hpp
// DpCliOptions, EmsCliOptions, CycleOptions' step). The solves run without the GIL.
#include <memory>

#include "core/format.hpp"
#include "core/regen_braking.hpp"
#include "core/result_file.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/ems_reports.hpp"
#include "experiments/run_output.hpp"
#include "python/bindings.hpp"

namespace hhv::python {
namespace {

// A run of hhv.dp or hhv.simulate: one of the two reports, the cycle it ran, the call.
struct RunResult {
  std::string call;
  DriveCycle cycle;
  std::shared_ptr<const experiments::DpReport> dp;
  std::shared_ptr<const experiments::SimulateReport> simulate;

  const ctl::EmsCase& ems_case() const { return dp ? *dp->ems_case : *simulate->ems_case; }
  const ctl::EvaluatedRun& run() const { return dp ? dp->run : simulate->run; }
  const Summary& summary() const { return dp ? dp->summary : simulate->summary; }

  void to_hdf5(const std::string& path) const {
    check_output_path(path);
    ResultFile f(path, call, to_toml(ems_case().vehicle));
    if (dp)
      experiments::write_dp_report(f, *dp, cycle, "");
    else
      experiments::write_simulate_report(f, *simulate, cycle);
    f.write_summary(summary());
    f.commit();
  }
};

struct CompareResult {
  std::string call;
  DriveCycle cycle;
  std::shared_ptr<const experiments::CompareReport> report;

  void to_hdf5(const std::string& path) const {
    check_output_path(path);
    ResultFile f(path, call, to_toml(report->phhv_case->vehicle));
    experiments::write_compare_report(f, *report, cycle);
    f.write_summary(report->summary);
    f.commit();
  }
};

// braking = 'ideal' | 'ibeta' | 'bd', as --braking.
void take_braking(Options& o, BrakingConstraint& braking) {
  std::string name = to_string(braking);
  o.take("braking", name);
  braking = braking_constraint_from(name);
}

// The options hhv.simulate and hhv.compare share with `hhv simulate` and `hhv compare`.
void take_ems_options(Options& o, cli::EmsCliOptions& e) {
  take_braking(o, e.ems.plant.braking);
  o.take("schedule", e.ems.rule.schedule);
  o.take("hysteresis_kmh", e.ems.rule.hysteresis_kmh);
  o.take("pressure_reserve_MPa", e.reserve_MPa);
  o.take("rule_params", e.ems.rule.calibrated_file);
  o.take("p0_MPa", e.p0_MPa);
  o.take("cap_demand", e.ems.plant.cap_demand);
  o.take("grid_pressure", e.ems.problem.pressure_points);
  o.take("grid_displacement", e.ems.problem.displacement_points);
  o.take("threads", e.ems.threads);
  o.take("ecms_factor_g_per_kWh", e.ecms_factor_g_per_kWh);
  o.take("aecms_gain", e.ems.ecms.adaptation_gain);
  o.take("ecms_shift_penalty_g", e.ecms_shift_penalty_g);
  o.take("aecms_target_MPa", e.aecms_target_MPa);
  o.take("mpc_horizon_s", e.ems.mpc.horizon_s);
  o.take("mpc_grid_pressure", e.ems.mpc.horizon_pressure_points);
  o.take("mpc_grid_displacement", e.ems.mpc.horizon_displacement_points);
  o.take("mpc_terminal_factor_g_per_kWh", e.mpc_terminal_factor_g_per_kWh);
  o.take("mpc_terminal_gain", e.ems.mpc.terminal_gain);
}

// The cycle on the run's step (--step, default 1 s) and the progress option, taken last.
DriveCycle take_step(Options& o, const py::object& cycle) {
  double step = cli::CycleOptions{}.step_s;
  o.take("step", step);
  return cli::on_step(as_cycle(cycle), step);
}

ctl::EmsOptions with_progress(Options& o, ctl::EmsOptions ems) {
  bool progress = true;
  o.take("progress", progress);
  if (!progress) ems.dp_progress = nullptr;
  return ems;
}

std::string name_of(const py::object& x) {
  return py::isinstance<py::str>(x) ? py::repr(x).cast<std::string>() : py::repr(x.attr("name")).cast<std::string>();
}

py::dict series_of(const RunResult& r) {
  py::dict d;
  for (const auto& s : experiments::run_series(r.run().run, r.cycle)) d[py::str(s.name)] = to_array(s.values);
  return d;
}

py::dict series_units_of(const RunResult& r) {
  py::dict d;
  for (const auto& s : experiments::run_series(r.run().run, r.cycle)) d[py::str(s.name)] = s.units;
  return d;
}

std::string n(double v) { return format_number(v); }

// The docstrings name the defaults of the option structs, so that they cannot drift.
std::string dp_doc() {
  const cli::DpCliOptions d;
  return "The global-optimal fuel by dynamic programming (`hhv dp`, thesis §3.2).\n\n"
         "Options (the command's flags in snake case, its defaults): braking ('ideal' | 'ibeta' | 'bd'), p0_MPa, "
         "p_min_MPa, p_max_MPa, grid_pressure (" +
         std::to_string(d.ems.problem.pressure_points) + "), grid_displacement (" +
         std::to_string(d.ems.problem.displacement_points) + "), threads (0: all cores), final_tolerance_MPa (" +
         n(d.final_tolerance_MPa) + "), cap_demand (False), engine_stop ('start-stop' | 'idle'), shift_penalty_g (" +
         n(d.shift_penalty_g) + "), save_cost_to_go (False), step (" + n(cli::CycleOptions{}.step_s) +
         " s), progress (True: a bar on a terminal's stderr).\n"
         "vehicle: a Vehicle or a preset name; cycle: a Cycle or a name. Raises InputError, InfeasibleError.";
}

std::string ems_options_doc() {
  const cli::EmsCliOptions e;
  return "Options (the command's flags in snake case, its defaults): braking ('ideal' | 'ibeta' | 'bd'), schedule ('" +
         e.ems.rule.schedule +
         "' | 'economic' | 'dynamic' | a CSV file), hysteresis_kmh (" + n(e.ems.rule.hysteresis_kmh) +
         "), pressure_reserve_MPa (" + n(e.reserve_MPa) + "), rule_params ('" + e.ems.rule.calibrated_file +
         "': rule-opt's frozen thresholds), p0_MPa, cap_demand, grid_pressure, grid_displacement, threads (the DP of schedule 'dp'), "
         "ecms_factor_g_per_kWh (0: 0.85 x the best BSFC), aecms_gain (" +
         n(e.ems.ecms.adaptation_gain) + "), ecms_shift_penalty_g (0), aecms_target_MPa (0: 0.276 of the HPA's usable energy), mpc_horizon_s (" + n(e.ems.mpc.horizon_s) +
         "), mpc_grid_pressure (" + std::to_string(e.ems.mpc.horizon_pressure_points) + "), mpc_grid_displacement (" +
         std::to_string(e.ems.mpc.horizon_displacement_points) +
         "), mpc_terminal_factor_g_per_kWh (0: the ECMS's s0), mpc_terminal_gain (" + n(e.ems.mpc.terminal_gain) +
         "), step (" + n(cli::CycleOptions{}.step_s) +
         " s), progress (True).";
}

}  // namespace

void bind_ems(py::module_& m) {
  py::class_<RunResult>(m, "RunResult", "A run of hhv.dp or hhv.simulate.")
      .def_property_readonly(
          "summary", [](const RunResult& r) { return to_dict(r.summary()); },
          "The run's figures: the keys and values of the command's --json.")
      .def_property_readonly(
          "summary_units", [](const RunResult& r) { return units_of(r.summary()); }, "The unit of each summary key.")
      .def_property_readonly("series", &series_of,
                             "Per step: time_s, the plant's signals and the strategy's own, as NumPy arrays "
                             "(the file's /series).")
      .def_property_readonly("units", &series_units_of, "The unit of each series.")
      .def_property_readonly(
          "pressure_MPa",
          [](const RunResult& r) -> py::object {
            if (!r.ems_case().plant.has_hydraulics()) return py::none();
            std::vector<double> p = r.run().run.pressure;
            for (double& x : p) x /= 1e6;
            return to_array(p);
          },
          "HPA pressure at every step boundary (steps + 1 values, MPa); None for the original truck.")
      .def_property_readonly(
          "cost_to_go_kg",
          [](const RunResult& r) -> py::object {
            if (!r.dp || r.dp->run.dp.cost_to_go.empty()) return py::none();
            const auto& J = r.dp->run.dp.cost_to_go;
            const std::size_t nodes = r.dp->ems_case->problem.state_grid().size();
            return to_array(J, J.size() / nodes, nodes);
          },
          "hhv.dp with save_cost_to_go=True: J_k at every pressure node, (steps + 1) x nodes (kg); else None.")
      .def_property_readonly("vehicle", [](const RunResult& r) { return r.ems_case().vehicle; })
      .def_property_readonly(
          "cycle", [](const RunResult& r) { return r.cycle; }, "The cycle as run (on its step).")
      .def("to_hdf5", &RunResult::to_hdf5, py::arg("path"),
           "Writes the command's result file (-o): /series, /trajectory, /summary, ... (atomically).");

  py::class_<CompareResult>(m, "CompareResult", "hhv.compare at one mass.")
      .def_property_readonly(
          "summary", [](const CompareResult& r) { return to_dict(r.report->summary); },
          "The keys and values of `hhv compare --json`.")
      .def_property_readonly(
          "summary_units", [](const CompareResult& r) { return units_of(r.report->summary); },
          "The unit of each summary key.")
      .def("to_hdf5", &CompareResult::to_hdf5, py::arg("path"),
           "Writes `hhv compare -o`'s file: the four runs, both schedules, the gear distributions.");

  m.def(
      "dp",
      [](const py::object& vehicle, const py::object& cycle, py::kwargs kwargs) {
        Options o("hhv.dp", kwargs);
        cli::DpCliOptions d;
        o.take("p0_MPa", d.p0_MPa);
        o.take("p_min_MPa", d.pmin_MPa);
        o.take("p_max_MPa", d.pmax_MPa);
        o.take("grid_pressure", d.ems.problem.pressure_points);
        o.take("grid_displacement", d.ems.problem.displacement_points);
        o.take("threads", d.ems.threads);
        o.take("final_tolerance_MPa", d.final_tolerance_MPa);
        take_braking(o, d.ems.plant.braking);
        o.take("cap_demand", d.ems.plant.cap_demand);
        o.take("engine_stop", d.engine_stop);
        o.take("shift_penalty_g", d.shift_penalty_g);
        o.take("save_cost_to_go", d.save_cost_to_go);
        RunResult r{o.call({name_of(vehicle), name_of(cycle)}), take_step(o, cycle), nullptr, nullptr};
        const ctl::EmsOptions ems = with_progress(o, d.resolved());
        o.finish();
        const VehicleConfig v = as_vehicle(vehicle);
        {
          py::gil_scoped_release release;
          r.dp = std::make_shared<experiments::DpReport>(experiments::dp_report(v, r.cycle, ems));
        }
        return r;
      },
      py::arg("vehicle"), py::arg("cycle"), dp_doc().c_str());

  m.def(
      "simulate",
      [](const py::object& vehicle, const py::object& cycle, const std::string& strategy, py::kwargs kwargs) {
        Options o("hhv.simulate", kwargs);
        cli::EmsCliOptions e;
        take_ems_options(o, e);
        RunResult r{o.call({name_of(vehicle), name_of(cycle), "strategy='" + strategy + "'"}), take_step(o, cycle),
                    nullptr, nullptr};
        const ctl::EmsOptions ems = with_progress(o, e.resolved());
        o.finish();
        const VehicleConfig v = as_vehicle(vehicle);
        {
          py::gil_scoped_release release;
          r.simulate =
              std::make_shared<experiments::SimulateReport>(experiments::simulate_report(v, r.cycle, ems, strategy));
        }
        return r;
      },
      py::arg("vehicle"), py::arg("cycle"), py::arg("strategy") = "rule",
      ("A practical EMS in the forward simulator on the DP's plant (`hhv simulate`): strategy 'rule' (thesis "
       "§3.3), 'rule-opt' (its calibrated thresholds), 'ecms', 'aecms' or 'mpc'.\n\n" +
       ems_options_doc())
          .c_str());

  m.def(
      "compare",
      [](const py::object& cycle, const py::object& vehicle, const py::object& original,
         const std::vector<std::string>& strategies, py::kwargs kwargs) {
        Options o("hhv.compare", kwargs);
        cli::EmsCliOptions e;
        take_ems_options(o, e);
        CompareResult r{o.call({name_of(cycle), "vehicle=" + name_of(vehicle), "original=" + name_of(original)}),
                        take_step(o, cycle), nullptr};
        bool decompose = false;
        o.take("decompose", decompose);
        const ctl::EmsOptions ems = with_progress(o, e.resolved());
        o.finish();
        const VehicleConfig hybrid = as_vehicle(vehicle);
        // a preset original runs at the hybrid's mass, as `hhv compare --original NAME` does
        VehicleConfig orig = py::isinstance<py::str>(original)
                                 ? cli::VehicleOptions{original.cast<std::string>(), {}, hybrid.vehicle.mass, ""}.load()
                                 : as_vehicle(original);
        {
          py::gil_scoped_release release;
          r.report = std::make_shared<experiments::CompareReport>(
              experiments::compare_report(hybrid, orig, r.cycle, ems, strategies, true, decompose));
        }
        return r;
      },
      py::arg("cycle"), py::arg("vehicle") = "phhv", py::arg("original") = "original",
      py::arg("strategies") = std::vector<std::string>{"rule"},
      (std::string("The original truck and the PHHV, each by DP and by the rule-based EMS on the same plant "
                   "(`hhv compare` at one mass, Table 3.1). original: a Vehicle, or a preset loaded at the "
                   "vehicle's mass; strategies: the PHHV's practical strategies (rule, rule-opt, ecms, aecms, mpc); "
                   "decompose (False): each strategy's gap to the DP in parts (--decompose).\n\n") +
       ems_options_doc())
          .c_str());
}

}  // namespace hhv::python
