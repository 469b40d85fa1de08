// Cross-check: DPM's standard HEV example (Sundström & Guzzella) on hhv's generic DP engine,
// against DPM's own optimum (docs/porting-from-dpm.md).
#include "experiments/experiment.hpp"

namespace hhv::experiments {

Experiment dpm_hev_crosscheck() {
  return {"dpm_hev_crosscheck",
          "cross-check with DPM (dp/problems/dpm_hev.hpp)",
          "DPM's HEV example, boundary line, 61 x 21 grid",
          {"dp-example", "dpm-hev"},
          "",
          {{"fuel_kg", 0.1203050, "../shared/data/dpm_hev_example/PROBLEM.md (DPM in Octave)"}}};
}

}  // namespace hhv::experiments
