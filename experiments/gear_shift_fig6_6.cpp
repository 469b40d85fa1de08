// Thesis §6.2 and §6.4, Fig. 6.6 and 6.11-6.13: the power-on gear shift with the HPM's torque
// compensation, and whether the HPM can compensate the shifts of typical cycles.
#include "experiments/experiment.hpp"

namespace hhv::experiments {

Experiment gear_shift_fig6_6() {
  Experiment e;
  e.name = "gear_shift_fig6_6";
  e.chapter = 6;
  e.reference = "§6.2, Fig. 6.6";
  e.summary = "the 3rd to 4th power-on upshift of the PHHV with HPM compensation beside the original truck's";
  e.command = {"gearshift", "--from", "3", "--to", "4", "--compare"};
  e.thesis_figure =
      "Fig. 6.6: torques, speeds and acceleration through the 3-4 upshift; the PHHV keeps its acceleration while "
      "the original truck's drops and its speed falls (no values printed)";
  e.seconds = 0.3;
  e.quick_seconds = 0.3;
  return e;
}

Experiment shift_capability_fig6_13() {
  Experiment e;
  e.name = "shift_capability_fig6_13";
  e.chapter = 6;
  e.reference = "§6.4, Fig. 6.11-6.13";
  e.summary = "the HPM's traction at 17 and 40 MPa against the traction of every gear change on UDDS and NEDC";
  e.command = {"shift-capability", "--cycle", "udds,nedc", "--cap-demand"};
  e.quick_command = {"shift-capability", "--cycle", "udds,nedc", "--cap-demand", "--grid-pressure", "61",
                     "--grid-displacement", "21"};
  e.inputs_note = "the gear changes are the rule-based EMS's with the DP-extracted schedule, at 7000 kg";
  e.thesis_figure =
      "Fig. 6.11-6.13: the traction force at the shift schedule's points and at the gear changes of the CTUDC, "
      "UDDS and NEDC beside the HPM's at 17 and 40 MPa; at 40 MPa every shift of the cycles can be compensated";
  e.expected = {within("cycles.0.compensable_share.40_MPa", 1, "1", 0, "UDDS gear changes compensable at 40 MPa",
                       "§6.4: all of them"),
                within("cycles.1.compensable_share.40_MPa", 1, "1", 0, "NEDC gear changes compensable at 40 MPa",
                       "§6.4: all of them")};
  e.seconds = 3;
  e.quick_seconds = 1;
  return e;
}

}  // namespace hhv::experiments
