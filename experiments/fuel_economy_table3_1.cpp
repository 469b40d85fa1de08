// Thesis §3.2–3.5, Table 3.1: fuel of the original truck and the PHHV by DP and by the rule-based
// EMS, the PHHV's reduction and the rule-vs-DP gap, at half load (7000 kg).
#include "experiments/experiment.hpp"

namespace hhv::experiments {
namespace {

const char* const kCtudc = "a CTUDC figure: the cycle did not survive into the thesis text";

}  // namespace

Experiment fuel_economy_table3_1() {
  Experiment e;
  e.name = "fuel_economy_table3_1";
  e.chapter = 3;
  e.reference = "§3.4-3.5, Table 3.1, Fig. 3.1 and 3.10";
  e.summary = "original vs PHHV, DP vs rule-based EMS on one plant; fuel corrected by eq (3.17)";
  e.command = {"compare", "--cycle", "cshvr", "--mass", "7000", "--cap-demand"};
  e.quick_command = {"compare", "--cycle", "cshvr", "--mass", "7000", "--cap-demand", "--grid-pressure", "61",
                     "--grid-displacement", "21"};
  e.inputs_note =
      "the thesis ran the CTUDC, which did not survive into its text; hhv runs CSHVR, the urban heavy-duty cycle "
      "closest to it (data/studies/fig2_8.toml says why), so only the reductions, the gaps and the run's means "
      "compare";
  e.thesis_figure =
      "Table 3.1 (with Fig. 3.1 and 3.10): fuel of the original truck and the PHHV on the CTUDC at 7000 kg, by "
      "DP and by the rule-based EMS, the PHHV's fuel corrected for the HPA's end energy by eq (3.17)";
  e.expected = {
      not_reproducible("original_dp_g", 776.4, "g", kCtudc, "original truck, DP", "§3.2, Table 3.1"),
      not_reproducible("phhv_dp_g", 563.2, "g", kCtudc, "PHHV, DP", "§3.2, Table 3.1"),
      not_reproducible("original_rule_g", 787.3, "g", kCtudc, "original truck, rule-based", "§3.5, Table 3.1"),
      not_reproducible("phhv_rule_g", 571.8, "g", kCtudc, "PHHV, rule-based, eq (3.17)-corrected", "Table 3.1"),
      within("reduction_dp", 0.275, "1", 0.01, "PHHV fuel reduction by DP", "§3.2, Table 3.1"),
      within("reduction_rule", 0.274, "1", 0.01, "PHHV fuel reduction, rule-based", "Table 3.1"),
      within("gap_phhv", 0.0153, "1", 0.01, "PHHV rule-based above DP", "§3.5"),
      within("gap_original", 0.0140, "1", 0.01, "original truck rule-based above DP (787.3 / 776.4 - 1)",
             "Table 3.1"),
      not_reproducible("phhv_rule_equivalent_fuel_g", 9.9, "g",
                       "the HPA's end energy (0.0553 kWh, 30 -> 36.42 MPa) is the CTUDC run's",
                       "equivalent fuel of the HPA's end energy, eq (3.17)", "§3.5"),
      within_percent("phhv_rule_hpm_mean_efficiency", 0.77, "1", 5, "PHHV rule-based: mean HPM efficiency",
                     "§3.5, eq (3.17)"),
      within_percent("phhv_rule_engine_mean_bsfc_g_per_kWh", 232.9, "g/kWh", 5,
                     "PHHV rule-based: mean engine BSFC", "§3.5, eq (3.17)"),
      within("recovery_rate", 0.774, "1", 0.01, "braking energy recovered (1.03 of 1.33 kWh)", "§3.5, Fig. 3.18")};
  e.seconds = 8;
  e.quick_seconds = 1;
  return e;
}

Experiment mass_sweep_fig3_19() {
  Experiment e;
  e.name = "mass_sweep_fig3_19";
  e.chapter = 3;
  e.reference = "§3.5, Fig. 3.19";
  e.summary = "the PHHV's fuel reduction by DP and by the rule-based EMS from empty to full load";
  e.command = {"compare", "--cycle", "cshvr", "--mass-sweep", "3300:10700:5", "--cap-demand"};
  e.quick_command = {"compare", "--cycle",         "cshvr", "--mass-sweep",          "3300:10700:3", "--cap-demand",
                     "--grid-pressure", "61", "--grid-displacement", "21"};
  // not the NEDC: at full load (10700 kg) the PHHV cannot start its run (exit 3)
  e.inputs_note =
      "CSHVR instead of the CTUDC (see fuel_economy_table3_1); Fig. 3.19's values are read off a plot, none printed";
  e.thesis_figure =
      "Fig. 3.19: fuel of the original truck and the PHHV from no load (3300 kg) to full load (10700 kg); the "
      "PHHV's saving is lower at low mass and falls slightly at the largest";
  e.seconds = 30;
  e.quick_seconds = 3;
  return e;
}

}  // namespace hhv::experiments
