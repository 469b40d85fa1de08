// Thesis §3.2–3.5, Table 3.1: fuel of the original truck and the PHHV by DP and by the rule-based
// EMS, the PHHV's reduction and the rule-vs-DP gap, at half load (7000 kg).
#include "experiments/experiment.hpp"

namespace hhv::experiments {

Experiment fuel_economy_table3_1() {
  return {"fuel_economy_table3_1",
          "§3.4-3.5, Table 3.1, Fig. 3.1 and 3.10",
          "original vs PHHV, DP vs rule-based EMS on one plant; fuel corrected by eq (3.17)",
          {"compare", "--cycle", "nedc", "--mass", "7000", "--cap-demand"},
          "the thesis ran the CTUDC, which did not survive into its text; hhv runs the NEDC (capped where the "
          "7000 kg truck cannot follow its 120 km/h), so only the reductions and the gap compare",
          {{"reduction_dp", 0.275, "§3.2: 776.4 g original, 563.2 g PHHV by DP on the CTUDC"},
           {"reduction_rule", 0.274, "Table 3.1: rule-based, eq (3.17)-corrected"},
           {"gap_phhv", 0.0153, "§3.5: PHHV rule-based 1.53 % above DP"}}};
}

Experiment mass_sweep_fig3_19() {
  return {"mass_sweep_fig3_19",
          "§3.5, Fig. 3.19",
          "the PHHV's fuel reduction by DP and by the rule-based EMS from empty to full load",
          {"compare", "--cycle", "nedc", "--mass-sweep", "3300:10700:5", "--cap-demand"},
          "NEDC instead of the CTUDC (see fuel_economy_table3_1); Fig. 3.19's values are read off a plot",
          {}};
}

}  // namespace hhv::experiments
