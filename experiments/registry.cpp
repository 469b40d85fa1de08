#include <utility>

#include "experiments/experiment.hpp"

namespace hhv::experiments {
namespace {

ExpectedFigure figure(std::string key, double value, std::string unit, std::string label, std::string source) {
  ExpectedFigure f;
  f.key = std::move(key);
  f.value = value;
  f.unit = std::move(unit);
  f.label = std::move(label);
  f.source = std::move(source);
  return f;
}

}  // namespace

ExpectedFigure within_percent(std::string key, double value, std::string unit, double percent, std::string label,
                              std::string source) {
  ExpectedFigure f = figure(std::move(key), value, std::move(unit), std::move(label), std::move(source));
  f.tolerance_percent = percent;
  return f;
}

ExpectedFigure within(std::string key, double value, std::string unit, double tolerance, std::string label,
                      std::string source) {
  ExpectedFigure f = figure(std::move(key), value, std::move(unit), std::move(label), std::move(source));
  f.tolerance = tolerance;
  return f;
}

ExpectedFigure not_reproducible(std::string key, double value, std::string unit, std::string reason,
                                std::string label, std::string source) {
  ExpectedFigure f = figure(std::move(key), value, std::move(unit), std::move(label), std::move(source));
  f.not_reproducible = std::move(reason);
  return f;
}

const std::vector<Experiment>& all_experiments() {
  static const std::vector<Experiment> all{
      hpa_design_fig2_8(),        hpa_sizing_optimum(),       fuel_economy_table3_1(),   mass_sweep_fig3_19(),
      driveline_modes_table4_3(), driveline_modes_table4_5(), driveline_modes_table4_6(), engine_excitation_fig4_5(),
      hpm_excitation_fig4_5(),    mode_switch_fig5_7(),       mode_switch_weight_fig5_10(), gear_shift_fig6_6(),
      shift_capability_fig6_13(), ihv_energy_table7_4(),      quarter_car_fig7_12(),      dpm_hev_crosscheck()};
  return all;
}

const Experiment* find_experiment(const std::string& name) {
  for (const Experiment& e : all_experiments())
    if (e.name == name) return &e;
  return nullptr;
}

}  // namespace hhv::experiments
