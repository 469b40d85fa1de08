// The equivalent consumption minimization strategy (ECMS) and its adaptive form (A-ECMS) for the
// PHHV, as Strategies of the forward simulator (controllers/simulator.hpp) on the DP's plant.
//
// Each step, at the actual HPA pressure P, over every gear and a set of HPM displacements, the
// control of least equivalent fuel
//   J(x, g) = m_f(x, g) + s · (E(P) − E(P'(x)))            (kg; E the HPA's stored energy, eq 2.16)
// where m_f is the plant's fuel of the step with the transition from the previous mode (clutch,
// gear, engine start: core/plant/transitions.cpp) and s (kg/J) is the fuel worth of stored energy.
// The displacements tried: 21 uniform in [−1, 1], 0, the one that drives on the HPM alone, and the
// largest motoring and pumping ones the pressure window allows (VehiclePlant's helpers).
//
//   s (ecms)   fixed: by default s0 = η_ref · b_min, the fuel the engine at its best BSFC b_min
//              (VehiclePlant::sync_fuel_per_joule) burns for the work η_ref = 0.85 J of HPM output
//              that 1 J of stored energy gives back (eq 3.17's valuation with a typical HPM
//              efficiency); `equivalence_factor` sets it.
//   s (aecms)  s = s0 · clamp(1 + k (E_t(v) − E(P)) / (E(P_max) − E(P_min)), 0, s_max/s0): feedback
//              towards a target energy that leaves room for the braking to come,
//              E_t(v) = E(P_ref) − η_regen · ½ M v² (η_regen = 0.6, our choice: wheel → HPA), kept
//              within [E(P_min), E(P_max)]; above the target stored energy is cheap and is used,
//              below it is dear and is kept or charged. E(P_ref), what the HPA holds at standstill,
//              is by default 0.276 of its usable energy E(P_max) − E(P_min): 22 MPa on the
//              17–40 MPa, 70 L HPA, chosen over P_ref = 18, 20, 22, 25 and 30 MPa (the start
//              pressure) at k = 2, then k = 1 over k = 0.5, 1, 2 at 22 MPa, on the training cycles
//              New York bus, Orange County bus, UDDS HDV and CBD truck at 7000 kg under `bd`
//              braking (mean gap to the DP 1.33 %; 1.58 % at k = 2, 5.66 % at 30 MPa and k = 2;
//              docs/ems.md). Enough for half a launch to 40 km/h, room for any braking from it.
//              A fixed s set too high fills the HPA and leaves nothing for braking; the feedback
//              pulls it back (tests/controllers/ecms_test.cpp).
#pragma once

#include <string>
#include <vector>

#include "controllers/simulator.hpp"

namespace hhv::ctl {

struct EcmsOptions {
  double equivalence_factor = 0.0;  ///< kg/J; 0: s0 = 0.85 · the engine's best BSFC
  bool adaptive = false;            ///< A-ECMS
  double adaptation_gain = 1.0;     ///< k of the A-ECMS feedback (−), chosen with P_ref (header)
  double regen_efficiency = 0.6;    ///< η_regen of the A-ECMS target (−)
  double target_pressure = 0.0;     ///< Pa, P_ref of the A-ECMS target; 0: from target_energy_share
  double target_energy_share = 0.276;  ///< E(P_ref) as a share of the usable energy, when target_pressure is 0
  double shift_penalty = 0.0;       ///< kg per gear change with the engine coupled, besides the plant's transition
  /// @throws InputError naming the option and the rule.
  void validate() const;
};

/// kg/J, s0 = η_ref · b_min of the header: the fuel worth of 1 J of stored HPA energy.
double reference_equivalence_factor(const VehiclePlant& plant);
/// s_max / s0: the most the A-ECMS raises its factor.
inline constexpr double kMaxEquivalenceRatio = 3.0;

class EcmsStrategy final : public Strategy {
 public:
  explicit EcmsStrategy(const EcmsOptions& options);
  std::string name() const override { return opt_.adaptive ? "aecms" : "ecms"; }
  void reset(const VehiclePlant& plant) override;
  Control decide(const VehiclePlant& plant, const StepPhysics& d, double pressure) override;
  void observe(const OperatingPoint& point) override;
  std::vector<std::string> signal_names() const override { return {"equivalence_factor", "energy_target"}; }
  std::vector<std::string> signal_units() const override { return {"kg/J", "J"}; }
  void signals(std::span<double> out) const override;
  /// kg/J, the factor of the last step.
  double equivalence() const { return s_; }

 private:
  EcmsOptions opt_;
  double s0_ = 0.0, s_ = 0.0, target_ = 0.0;
  double e_min_ = 0.0, e_max_ = 0.0, e_ref_ = 0.0, mass_ = 0.0;
  Mode mode_;
  int gear_ = 1;
  std::vector<double> candidates_;
};

}  // namespace hhv::ctl
