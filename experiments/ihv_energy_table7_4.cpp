// Thesis §7.4-7.5, Fig. 7.10 / Table 7.4: energy of the CEV, IEV and IHV by DP on WLTP class 3, and
// the quarter-vehicle vibration of Fig. 7.12.
#include "experiments/experiment.hpp"

namespace hhv::experiments {

Experiment ihv_energy_table7_4() {
  Experiment e;
  e.name = "ihv_energy_table7_4";
  e.chapter = 7;
  e.reference = "§7.4, Fig. 7.10, Table 7.4";
  e.summary =
      "CEV, IEV and in-wheel hydraulic hybrid (IHV) battery energy by DP on WLTC class 3b (docs/ihv-case-study.md)";
  e.command = {"ihv-study", "--cycle", "wltc_class3b"};
  e.quick_command = {"ihv-study", "--cycle", "wltc_class3b", "--grid-soc", "31", "--grid-pressure", "31"};
  e.inputs_note =
      "Table 7.1 (the benchmark SUV) and Table 7.4's absolute figures did not survive; the SUV is a Jaguar "
      "I-PACE EV400 with Table 7.5's masses (data/vehicles/suv_*.toml), the maps are scaled ADVISOR and "
      "derived ones; only the thesis's relative differences are expected";
  e.thesis_figure =
      "Fig. 7.10 and Table 7.4: energy consumption and SoC of the CEV, IEV and IHV by DP; the IHV needs 40 % more "
      "energy than the CEV and 34 % more than the IEV";
  e.expected = {within("ihv_vs_cev", 0.40, "1", 0.01, "IHV energy above the CEV's", "§7.4.4"),
                within("ihv_vs_iev", 0.34, "1", 0.01, "IHV energy above the IEV's", "§7.4.4")};
  e.seconds = 10;
  e.quick_seconds = 2;
  return e;
}

Experiment quarter_car_fig7_12() {
  Experiment e;
  e.name = "quarter_car_fig7_12";
  e.chapter = 7;
  e.reference = "§7.5, Table 7.5, Fig. 7.12";
  e.summary = "the IHV's quarter-vehicle natural frequencies and road FRFs (Table 7.5's masses)";
  e.command = {"quarter-car", "--vehicle", "ihv"};
  e.thesis_figure =
      "Fig. 7.12: sprung and unsprung acceleration, suspension and tyre deflection per road input for the CEV, IEV "
      "and IHV; the IHV stays close to the CEV, the IEV is worst (no values printed)";
  e.seconds = 0.2;
  e.quick_seconds = 0.2;
  return e;
}

}  // namespace hhv::experiments
