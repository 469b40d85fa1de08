// Thesis §2.3.2, Fig. 2.8: the PHHV's DP fuel over the HPA's minimum pressure and gas volume, and
// the sizing optimum the thesis chose from it.
#include "experiments/experiment.hpp"

namespace hhv::experiments {

Experiment hpa_design_fig2_8() {
  Experiment e;
  e.name = "hpa_design_fig2_8";
  e.chapter = 2;
  e.reference = "§2.3.2, Fig. 2.8";
  e.summary = "DP fuel over HPA minimum pressure x gas volume (data/studies/fig2_8.toml)";
  e.command = {"sweep", "data/studies/fig2_8.toml"};
  e.quick_command = {"sweep", "data/studies/fig2_8_quick.toml"};
  e.inputs_note = "an urban cycle of the shared data (CSHVR) stands in for the CTUDC (see the study file)";
  e.thesis_figure =
      "Fig. 2.8: PHHV fuel during the CTUDC over the HPA's minimum working pressure and its gas volume at that "
      "pressure; fuel is least for a minimum pressure between 10 and 18 MPa and falls with the gas volume";
  e.expected = {within("best_design.hpa.pressure_min_MPa", 14, "MPa", 4,
                       "minimum pressure of the least-fuel design (the thesis: between 10 and 18 MPa)", "§2.3.2")};
  e.seconds = 40;
  e.quick_seconds = 6;
  return e;
}

Experiment hpa_sizing_optimum() {
  Experiment e;
  e.name = "hpa_sizing_optimum";
  e.chapter = 2;
  e.reference = "§2.3.2";
  e.summary =
      "the HPA sizing by NLopt over the DP fuel with the braking requirement (data/studies/nlopt_sizing.toml)";
  e.command = {"optimize", "data/studies/nlopt_sizing.toml"};
  e.quick_command = {"optimize", "data/studies/nlopt_sizing_quick.toml"};
  e.inputs_note = "CSHVR instead of the CTUDC; the thesis reports a choice, not an optimizer's optimum";
  e.thesis_figure =
      "§2.3.2: compromising accumulator size, fuel and the regenerative-braking requirement, the thesis chooses "
      "a minimum HPA pressure of 17 MPa and 70 L of gas at it";
  e.expected = {
      within_percent("best_design.hpa.pressure_min_MPa", 17, "MPa", 5,
                     "minimum HPA pressure of the chosen design (hhv: the least fuel meeting the braking requirement)",
                     "§2.3.2"),
      not_reproducible("best_design.hpa.gas_volume_L", 70, "L",
                       "a compromise of fuel against accumulator size and cost that the thesis does not quantify",
                       "gas volume of the chosen design (hhv: the least fuel within 90 L)", "§2.3.2")};
  e.seconds = 15;
  e.quick_seconds = 3;
  return e;
}

}  // namespace hhv::experiments
