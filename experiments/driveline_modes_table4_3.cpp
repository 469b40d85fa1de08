// Thesis §4.3, Table 4.3: natural frequencies of the PHHV driveline in hybrid driving mode.
#include "experiments/experiment.hpp"

namespace hhv::experiments {

Experiment driveline_modes_table4_3() {
  return {"driveline_modes_table4_3",
          "§4.3, Table 4.3",
          "natural frequencies of the 14-DOF PHHV driveline, hybrid mode (docs/vibration.md)",
          {"modal", "--model", "phhv14", "--mode", "hybrid", "--gear", "1"},
          "Table 4.2's parameters did not survive; phhv14 is calibrated to Table 4.3 (hhv calibrate-driveline), "
          "whose 1st mode is lost",
          {{"damped_natural_frequencies_Hz.2", 14.2, "Table 4.3"},
           {"damped_natural_frequencies_Hz.3", 84.2, "Table 4.3"},
           {"damped_natural_frequencies_Hz.4", 138.8, "Table 4.3"},
           {"damped_natural_frequencies_Hz.5", 212.0, "Table 4.3"},
           {"damped_natural_frequencies_Hz.6", 325.9, "Table 4.3"},
           {"damped_natural_frequencies_Hz.13", 2084.7, "Table 4.3"}}};
}

}  // namespace hhv::experiments
