// Thesis §7.4, Fig. 7.10 / Table 7.4: energy of the CEV, IEV and IHV by DP on WLTP class 3.
#include "experiments/experiment.hpp"

namespace hhv::experiments {

Experiment ihv_energy_table7_4() {
  return {"ihv_energy_table7_4",
          "§7.4, Fig. 7.10, Table 7.4",
          "CEV, IEV and in-wheel hydraulic hybrid (IHV) battery energy by DP on WLTC class 3b (docs/ihv-case-study.md)",
          {"ihv-study", "--cycle", "wltc_class3b"},
          "Table 7.1 (the benchmark SUV) and Table 7.4's absolute figures did not survive; the SUV is a Jaguar "
          "I-PACE EV400 with Table 7.5's masses (data/vehicles/suv_*.toml), the maps are scaled ADVISOR and "
          "derived ones; only the thesis's relative differences are expected",
          {{"ihv_vs_cev", 0.40, "§7.4.4"}, {"ihv_vs_iev", 0.34, "§7.4.4"}}};
}

}  // namespace hhv::experiments
