// Thesis §2.3.2, Fig. 2.8: the PHHV's DP fuel over the HPA's minimum pressure and gas volume, and
// the sizing optimum the thesis chose from it.
#include "experiments/experiment.hpp"

namespace hhv::experiments {

Experiment hpa_design_fig2_8() {
  return {"hpa_design_fig2_8",
          "§2.3.2, Fig. 2.8",
          "DP fuel over HPA minimum pressure x gas volume (data/studies/fig2_8.toml)",
          {"sweep", "data/studies/fig2_8.toml", "-o", "results/fig2_8.h5"},
          "an urban cycle of the shared data stands in for the CTUDC (see the study file)",
          {}};
}

Experiment hpa_sizing_optimum() {
  return {"hpa_sizing_optimum",
          "§2.3.2",
          "the HPA sizing by NLopt over the DP fuel with the braking requirement (data/studies/nlopt_sizing.toml)",
          {"optimize", "data/studies/nlopt_sizing.toml", "-o", "results/nlopt_sizing.h5"},
          "the thesis reports its choice within a 10-18 MPa minimum-pressure band, not an optimum value",
          {}};
}

}  // namespace hhv::experiments
