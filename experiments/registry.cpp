#include "experiments/experiment.hpp"

namespace hhv::experiments {

const std::vector<Experiment>& all_experiments() {
  static const std::vector<Experiment> all{hpa_design_fig2_8(),  hpa_sizing_optimum(),       fuel_economy_table3_1(),
                                           mass_sweep_fig3_19(), driveline_modes_table4_3(), ihv_energy_table7_4(),
                                           dpm_hev_crosscheck()};
  return all;
}

const Experiment* find_experiment(const std::string& name) {
  for (const Experiment& e : all_experiments())
    if (e.name == name) return &e;
  return nullptr;
}

}  // namespace hhv::experiments
