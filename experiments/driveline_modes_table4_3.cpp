// Thesis §4.3, Tables 4.3, 4.5 and 4.6: natural frequencies of the PHHV driveline, the 14-DOF model
// in hybrid driving mode and the simplified 6-DOF one in hybrid and in HPM driving mode.
#include "experiments/experiment.hpp"

#include <cmath>
#include <string>

namespace hhv::experiments {
namespace {

ExpectedFigure mode(int index, double hz, const std::string& source) {
  return within_percent("damped_natural_frequencies_Hz." + std::to_string(index), hz, "Hz", 5,
                        "natural frequency " + std::to_string(index), source);
}

}  // namespace

Experiment driveline_modes_table4_3() {
  Experiment e;
  e.name = "driveline_modes_table4_3";
  e.chapter = 4;
  e.reference = "§4.3, Table 4.3";
  e.summary = "natural frequencies of the 14-DOF PHHV driveline, hybrid mode (docs/vibration.md)";
  e.command = {"modal", "--model", "phhv14", "--mode", "hybrid", "--gear", "1"};
  e.inputs_note =
      "Table 4.2's parameters did not survive; phhv14 is calibrated to Table 4.3 (hhv calibrate-driveline), "
      "so agreement here is the calibration's fit, not a prediction";
  e.thesis_figure =
      "Table 4.3 and Fig. 4.7-4.10: the 13 natural frequencies and mode shapes of the 14-DOF PHHV driveline in "
      "hybrid driving mode (a rigid-body mode at 0 Hz; the 1st frequency is lost from the text)";
  e.expected = {not_reproducible("damped_natural_frequencies_Hz.1", std::nan(""), "Hz", "the value is lost from Table 4.3",
                                 "natural frequency 1", "Table 4.3")};
  const double table4_3[] = {14.2, 84.2, 138.8, 212.0, 325.9, 378.5, 437.7, 649.2, 904.7, 1145.3, 1710.2, 2084.7};
  for (int i = 0; i < 12; ++i) e.expected.push_back(mode(i + 2, table4_3[i], "Table 4.3"));
  e.seconds = 0.2;
  e.quick_seconds = 0.2;
  return e;
}

Experiment driveline_modes_table4_5() {
  Experiment e;
  e.name = "driveline_modes_table4_5";
  e.chapter = 4;
  e.reference = "§4.3, Table 4.4-4.5, Fig. 4.12";
  e.summary = "natural frequencies of the simplified 6-DOF PHHV driveline (Table 4.4), hybrid mode, 1st gear";
  e.command = {"modal", "--model", "phhv6", "--mode", "hybrid", "--gear", "1"};
  e.thesis_figure =
      "Table 4.5 and Fig. 4.12: natural frequencies and mode shapes of the 6-DOF PHHV driveline in hybrid mode "
      "beside the original truck's; the HPM adds the 2nd mode (14.2 Hz), the highest is 193.6 Hz";
  e.expected = {mode(2, 14.2, "§4.3 (the HPM's mode)"), mode(5, 193.6, "§4.3 (the highest)")};
  e.seconds = 0.2;
  e.quick_seconds = 0.2;
  return e;
}

Experiment driveline_modes_table4_6() {
  Experiment e;
  e.name = "driveline_modes_table4_6";
  e.chapter = 4;
  e.reference = "§4.3, Table 4.6, Fig. 4.13";
  e.summary = "natural frequencies of the 6-DOF PHHV driveline in HPM driving mode (engine clutch open)";
  e.command = {"modal", "--model", "phhv6", "--mode", "hpm", "--gear", "1"};
  e.thesis_figure =
      "Table 4.6 and Fig. 4.13: natural frequencies and mode shapes in HPM driving mode; the 1st is 12.8 Hz, the "
      "HPM's own mode 15 Hz";
  e.expected = {mode(1, 12.8, "§4.4 (the 1st)"), mode(2, 15.0, "§4.3 (the HPM's mode)")};
  e.seconds = 0.2;
  e.quick_seconds = 0.2;
  return e;
}

}  // namespace hhv::experiments
