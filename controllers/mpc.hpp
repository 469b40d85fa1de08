// Receding-horizon DP (model predictive control) for the PHHV, a Strategy of the forward simulator
// (controllers/simulator.hpp) on the DP's plant.
//
// At step k, from the actual HPA pressure P_k and the actual mode of step k−1 (clutches, gear: so
// that the transition into step k is charged as the plant charges it), the DP of thesis §3.2
// (dp/problems/vehicle_problem.hpp, eq 3.1–3.5) over the preview of steps k … e−1, e = min(k + H,
// N), H the horizon in steps; the first control of its optimal trajectory (displacement, engine
// gear or declutched, HPM clutch) is applied, and the next step solves again from where the plant
// went. The window is a dp::HorizonProblem of one VehicleProblem built at reset() on the plant's
// tabulated step physics; the sub-problem's grids are the options' (coarser than the full DP's:
// it is solved once per step).
//
// Terminal valuation at the horizon's end:
//   e < N   φ(P_e) = s ΔE F((E_t − E(P_e)) / ΔE), the stored energy valued as the A-ECMS values it
//           (controllers/ecms.hpp): F(U) = ∫_0^U clamp(1 + k u, 0, s_max/s0) du, so −dφ/dE is the
//           A-ECMS's factor s0 · clamp(1 + k (E_t − E)/ΔE, 0, s_max/s0) (k = 0: the linear
//           eq 3.17-like worth s0 · (E_t − E(P_e)), the fuel the engine would burn to put the
//           energy back). E the HPA's stored energy (eq 2.16), ΔE = E(P_max) − E(P_min), s0
//           `terminal_factor` (default reference_equivalence_factor(), the ECMS's 0.85 × best
//           BSFC), E_t(v) = clamp(E(P_ref) − η_regen ½ M v², E(P_min), E(P_max)) at the speed v
//           at the horizon's end (room for the braking that speed can give back), P_ref the
//           run's initial pressure.
//   e = N   the full DP's own end condition: P_N in VehicleProblem::final_window(P_ref), by its
//           boundary-line method, so that the MPC ends where the DP ends and their fuel compares
//           like with like. When that window cannot be reached from P_k (the preview's steps
//           cannot charge or discharge enough), the valuation above at the cycle's final speed.
// With H >= N and the full DP's grids every step's sub-problem is the tail [k, N) of the full DP:
// by Bellman's principle its first control is the full DP's forward-pass control at step k, and
// the run is the DP's (tests/controllers/mpc_test.cpp).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "controllers/simulator.hpp"
#include "dp/problems/horizon_problem.hpp"
#include "dp/problems/vehicle_problem.hpp"
#include "dp/solver.hpp"

namespace hhv::ctl {

struct MpcOptions {
  double horizon_s = 20.0;                ///< s, the preview H (rounded to whole steps, at least one)
  std::size_t horizon_pressure_points = 101;      ///< state grid of the sub-problem; >= 2
  std::size_t horizon_displacement_points = 101;  ///< displacement grid of the sub-problem; odd, >= 3
  double terminal_factor = 0.0;           ///< kg/J, s0 of the valuation; 0: reference_equivalence_factor()
  double terminal_gain = 0.0;             ///< k of the valuation (−); 0: linear
  double regen_efficiency = 0.6;          ///< η_regen of the valuation's target (−)
  /// @throws InputError naming the option and the rule.
  void validate() const;
};

class MpcStrategy final : public Strategy {
 public:
  /// `problem`: the full DP's options, of which the sub-problem keeps all but the grids (shift
  /// penalty, final tolerance); `threads`: OpenMP threads of each sub-DP (0: OpenMP's default).
  /// @throws InputError for bad options.
  MpcStrategy(const MpcOptions& options, const dp::VehicleProblemOptions& problem, int threads);
  ~MpcStrategy() override;
  MpcStrategy(const MpcStrategy&) = delete;
  MpcStrategy& operator=(const MpcStrategy&) = delete;

  std::string name() const override { return "mpc"; }
  void reset(const VehiclePlant& plant) override;
  Control decide(const VehiclePlant& plant, const StepPhysics& d, double pressure) override;
  void observe(const OperatingPoint& point) override;
  std::vector<std::string> signal_names() const override {
    return {"horizon_steps", "planned_end_pressure", "end_window"};
  }
  std::vector<std::string> signal_units() const override { return {"1", "Pa", "1"}; }
  void signals(std::span<double> out) const override;
  /// The horizon in steps (after reset()).
  std::size_t horizon_steps() const { return horizon_; }

 private:
  using Window = dp::HorizonProblem<dp::VehicleProblem>;
  // kg, φ of the header at pressure p for the target energy of the last solve.
  double valuation(double p) const;
  dp::DpOptions valuation_options() const;
  // The first control of a solved sub-problem; `ok` false when it is infeasible.
  Control first_control(const VehiclePlant& plant, const dp::DpResult& r, bool& ok);

  MpcOptions opt_;
  dp::VehicleProblemOptions problem_options_;
  int threads_ = 0;
  bool hydraulics_ = false;
  std::size_t horizon_ = 1;
  double s0_ = 0, e_min_ = 0, e_max_ = 0, p_ref_ = 0, e_ref_ = 0, mass_ = 0, target_ = 0;
  std::unique_ptr<dp::VehicleProblem> problem_;
  std::unique_ptr<Window> window_;                       // H steps, moved along the cycle
  std::unique_ptr<dp::DpSolver<Window>> solver_;         // on window_, with the valuation
  Mode mode_;
  int gear_ = 1;
  double horizon_steps_used_ = 0, planned_end_ = 0, end_window_ = 0;  // signals of the last step
};

}  // namespace hhv::ctl
