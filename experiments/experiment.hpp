// The study registry: every thesis study hhv reproduces, and every cross-check against another
// tool, as a named experiment with its inputs (an `hhv` command line, over the project's data and
// ../shared/data), and the figures the thesis or the other tool reports for it. `hhv experiments`
// lists them; `hhv reproduce` runs them all and puts hhv's figures beside the expected ones. The
// expected figures are the source's, never hhv's own: where hhv's inputs differ from the source's
// (the CTUDC cycle did not survive into the thesis text), the experiment says so in `inputs_note`.
//
// Tolerances. The thesis states no uncertainty for its figures; the registry states, per figure,
// how close hhv's value must be to count as the same, by one rule for each kind of figure:
//   - a quantity of hhv's model of a thesis component or run (a frequency, a time, an efficiency):
//     within 5 % of the thesis's value (`within_percent`): hhv rebuilds models whose parameters the
//     thesis lost, so closer agreement would be chance and looser would hide a different model;
//   - a share or a difference given in percent (a fuel reduction, a gap): within 1 percentage point
//     (`within`, 0.01), because 5 % of a 1.5 % gap would be below the thesis's printed digits;
//   - a claim about all or none ("all shift points can be compensated"): exactly (`within`, 0);
//   - a band the thesis gives as a band (10-18 MPa): the band (`within`, half its width);
//   - a cross-check of the same method on the same grid against another tool: 0.1 %.
// A figure whose inputs did not survive (the CTUDC's absolute fuel) is `not_reproducible`, with
// the reason; hhv's value on its stand-in input is still shown beside it.
#pragma once

#include <string>
#include <vector>

namespace hhv::experiments {

/// A figure of the source: a key of the command's JSON summary (dotted for nested keys and array
/// indices: "grid.pressure", "damped_natural_frequencies_Hz.3"; a key that itself contains dots,
/// "best_design.hpa.pressure_min_MPa", is found too), its value in the key's unit, and where it
/// comes from.
struct ExpectedFigure {
  std::string key;
  double value = 0;  ///< NaN where the source's value is lost
  std::string source;            ///< "Table 3.1", "PROBLEM.md (DPM, Octave)", …
  std::string label;             ///< what it is, in words ("PHHV fuel by DP")
  std::string unit;              ///< of `value` and of the key ("Hz", "g"; "1" for a fraction)
  double tolerance = 0;          ///< absolute, in `unit`: agree when |hhv − value| <= tolerance
  double tolerance_percent = 0;  ///< or relative: agree when |hhv − value| <= percent/100 · |value|
  std::string not_reproducible;  ///< why hhv cannot reproduce it ("" when it is compared)
};

/// A figure compared within `percent` % of `value`.
ExpectedFigure within_percent(std::string key, double value, std::string unit, double percent, std::string label,
                              std::string source);
/// A figure compared within `tolerance` (absolute, in `unit`) of `value`.
ExpectedFigure within(std::string key, double value, std::string unit, double tolerance, std::string label,
                      std::string source);
/// A figure hhv cannot reproduce, and why; `key` (may be "") is hhv's value on its stand-in input.
ExpectedFigure not_reproducible(std::string key, double value, std::string unit, std::string reason,
                                std::string label, std::string source);

struct Experiment {
  std::string name;                  ///< e.g. "fuel_economy_table3_1"
  std::string reference;             ///< thesis section, table or figure
  std::string summary;               ///< one line: what it shows
  std::vector<std::string> command;  ///< `hhv` arguments that run it (JSON summary with --json, results with -o)
  std::string inputs_note;           ///< how hhv's inputs differ from the source's ("" if they do not)
  std::vector<ExpectedFigure> expected;
  int chapter = 0;                   ///< the thesis chapter it belongs to; 0 for a cross-check with another tool
  std::string thesis_figure;         ///< what the thesis's figure or table shows, for the report beside hhv's
  std::vector<std::string> quick_command;  ///< the same on coarse grids or short cycles (empty: `command`)
  double seconds = 1;                ///< typical wall time of `command` on the 2-core machine (progress ETA)
  double quick_seconds = 1;          ///< the same for `quick_command`
};

// One function per study file (experiments/<name>.cpp).
Experiment hpa_design_fig2_8();
Experiment hpa_sizing_optimum();
Experiment fuel_economy_table3_1();
Experiment mass_sweep_fig3_19();
Experiment driveline_modes_table4_3();
Experiment driveline_modes_table4_5();
Experiment driveline_modes_table4_6();
Experiment engine_excitation_fig4_5();
Experiment hpm_excitation_fig4_5();
Experiment mode_switch_fig5_7();
Experiment mode_switch_weight_fig5_10();
Experiment gear_shift_fig6_6();
Experiment shift_capability_fig6_13();
Experiment ihv_energy_table7_4();
Experiment quarter_car_fig7_12();
Experiment dpm_hev_crosscheck();

/// Every experiment, in thesis order (cross-checks last).
const std::vector<Experiment>& all_experiments();
/// The experiment of that name, or null.
const Experiment* find_experiment(const std::string& name);

}  // namespace hhv::experiments
