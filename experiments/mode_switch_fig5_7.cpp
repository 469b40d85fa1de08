// Thesis §5.6, Fig. 5.7-5.10: the PHHV's switch from HPM driving to engine driving in the time domain,
// its timeline and the LQR weight's effect on its quality.
#include "experiments/experiment.hpp"

namespace hhv::experiments {
namespace {

const char* const kStart =
    "the thesis gives neither its launch demand nor its switch condition, so the switch's start is not a prediction";

}  // namespace

Experiment mode_switch_fig5_7() {
  Experiment e;
  e.name = "mode_switch_fig5_7";
  e.chapter = 5;
  e.reference = "§5.6, Fig. 5.7";
  e.summary = "HPM launch, engine cranking by the clutch (LQR), speed regulation, torque transfer (docs/transient-control.md)";
  e.command = {"mode-switch"};
  e.inputs_note =
      "ours: 7000 kg, 30 MPa, 4th gear, a 2600 N·m wheel demand, the switch when 75 % of the HPM is needed; the "
      "LQR weight r = 10 was chosen to crank in the thesis's time and the torque-transfer time is the thesis's";
  e.thesis_figure =
      "Fig. 5.7: engine and clutch speeds, clutch, engine and HPM torques, acceleration and speed through the "
      "switch; it starts at 8.1 s, the engine ignites at 9.05 s, the clutch engages at 9.31 s, the torque is "
      "transferred by 9.81 s";
  e.expected = {
      not_reproducible("phases.1.start_s", 8.1, "s", kStart, "switch starts", "§5.6"),
      not_reproducible("phases.1.end_s", 9.05, "s", kStart, "engine ignites", "§5.6"),
      not_reproducible("phases.2.end_s", 9.31, "s", kStart, "engine clutch engaged", "§5.6"),
      not_reproducible("phases.3.end_s", 9.81, "s", kStart, "torque transferred", "§5.6"),
      within_percent("phases.1.duration_s", 0.95, "s", 5, "cranking (9.05 - 8.1 s; r chosen for it)", "§5.6"),
      within_percent("phases.2.duration_s", 0.26, "s", 5, "speed regulation (9.31 - 9.05 s)", "§5.6"),
      within_percent("phases.3.duration_s", 0.50, "s", 5, "torque transfer (9.81 - 9.31 s; our Δt_4 is the thesis's)",
                     "§5.6")};
  e.seconds = 0.3;
  e.quick_seconds = 0.3;
  return e;
}

Experiment mode_switch_weight_fig5_10() {
  Experiment e;
  e.name = "mode_switch_weight_fig5_10";
  e.chapter = 5;
  e.reference = "§5.6, Fig. 5.9-5.10";
  e.summary = "the mode switch for LQR weights r = 0.1, 1, 10, 100: jerk, clutch work, time, hydraulic energy";
  e.command = {"mode-switch", "--r", "0.1,1,10,100"};
  e.thesis_figure =
      "Fig. 5.10: a larger r gives less jerk and a lower clutch torque but a longer switch, more clutch work and "
      "more hydraulic energy (no values printed)";
  e.seconds = 0.6;
  e.quick_seconds = 0.6;
  return e;
}

}  // namespace hhv::experiments
