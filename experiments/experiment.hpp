// The study registry: every thesis study hhv reproduces, and every cross-check against another
// tool, as a named experiment with its inputs (an `hhv` command line, over the project's data and
// ../shared/data), and the figures the thesis or the other tool reports for it. `hhv experiments`
// lists them; a report puts hhv's figures beside the expected ones. The expected figures are the
// source's, never hhv's own: where hhv's inputs differ from the source's (the CTUDC cycle did not
// survive into the thesis text), the experiment says so in `inputs_note`.
#pragma once

#include <string>
#include <vector>

namespace hhv::experiments {

/// A figure of the source: a key of the command's JSON summary (dotted for nested keys and array
/// indices: "grid.pressure", "damped_natural_frequencies_Hz.3"), its value
/// in the key's unit, and where it comes from.
struct ExpectedFigure {
  std::string key;
  double value = 0;
  std::string source;  ///< "Table 3.1", "PROBLEM.md (DPM, Octave)", …
};

struct Experiment {
  std::string name;                  ///< e.g. "fuel_economy_table3_1"
  std::string reference;             ///< thesis section, table or figure
  std::string summary;               ///< one line: what it shows
  std::vector<std::string> command;  ///< `hhv` arguments that run it (JSON summary with --json)
  std::string inputs_note;           ///< how hhv's inputs differ from the source's ("" if they do not)
  std::vector<ExpectedFigure> expected;
};

// One function per study file (experiments/<name>.cpp).
Experiment fuel_economy_table3_1();
Experiment mass_sweep_fig3_19();
Experiment hpa_design_fig2_8();
Experiment hpa_sizing_optimum();
Experiment driveline_modes_table4_3();
Experiment ihv_energy_table7_4();
Experiment dpm_hev_crosscheck();

/// Every experiment, in thesis order (cross-checks last).
const std::vector<Experiment>& all_experiments();
/// The experiment of that name, or null.
const Experiment* find_experiment(const std::string& name);

}  // namespace hhv::experiments
