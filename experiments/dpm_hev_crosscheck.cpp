// Cross-check: DPM's standard HEV example (Sundström & Guzzella) on hhv's generic DP engine,
// against DPM's own optimum (docs/porting-from-dpm.md).
#include "experiments/experiment.hpp"

namespace hhv::experiments {

Experiment dpm_hev_crosscheck() {
  Experiment e;
  e.name = "dpm_hev_crosscheck";
  e.reference = "cross-check with DPM (dp/problems/dpm_hev.hpp)";
  e.summary = "DPM's HEV example, boundary line, 61 x 21 grid";
  e.command = {"dp-example", "dpm-hev"};
  e.thesis_figure = "DPM's optimum of its HEV example in GNU Octave, boundary-line method, 61 x 21 grid";
  e.expected = {within_percent("fuel_kg", 0.1203050, "kg", 0.1, "optimal fuel",
                               "../shared/data/dpm_hev_example/PROBLEM.md (DPM in Octave)")};
  e.seconds = 0.1;
  e.quick_seconds = 0.1;
  return e;
}

}  // namespace hhv::experiments
