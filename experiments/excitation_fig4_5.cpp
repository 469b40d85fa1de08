// Thesis §4.2, Fig. 4.5: the order spectra of the engine's and the HPM's torque at 900 rpm.
#include "experiments/experiment.hpp"

namespace hhv::experiments {

Experiment engine_excitation_fig4_5() {
  Experiment e;
  e.name = "engine_excitation_fig4_5";
  e.chapter = 4;
  e.reference = "§4.2, eq (4.17)-(4.18), Fig. 4.5";
  e.summary = "the engine's torque over a cycle and its order spectrum at 900 rpm, full load";
  e.command = {"excitation", "engine", "--speed-rpm", "900"};
  e.inputs_note = "the thesis gives neither the load nor the pressure trace of its engine; hhv's is at full load";
  e.thesis_figure =
      "Fig. 4.5: frequency analysis of the engine and the HPM torque at 900 rpm; the largest engine harmonic is "
      "309 % of the mean torque";
  e.expected = {within_percent("max_harmonic_ratio", 3.09, "1", 5, "largest harmonic / mean torque", "§4.2")};
  e.seconds = 0.2;
  e.quick_seconds = 0.2;
  return e;
}

Experiment hpm_excitation_fig4_5() {
  Experiment e;
  e.name = "hpm_excitation_fig4_5";
  e.chapter = 4;
  e.reference = "§4.2, eq (4.19)-(4.21), Fig. 4.5";
  e.summary = "the HPM's torque ripple and its order spectrum at 900 rpm, 30 MPa, full displacement";
  e.command = {"excitation", "hpm", "--speed-rpm", "900"};
  e.inputs_note = "the thesis does not give the HPM's pressure or displacement for Fig. 4.5";
  e.thesis_figure = "Fig. 4.5: the largest HPM harmonic is 0.64 % of its mean torque";
  e.expected = {within_percent("max_harmonic_ratio", 0.0064, "1", 5, "largest harmonic / mean torque", "§4.2")};
  e.seconds = 0.2;
  e.quick_seconds = 0.2;
  return e;
}

}  // namespace hhv::experiments
