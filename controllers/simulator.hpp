// Quasi-static forward simulator for practical energy-management strategies (thesis §3.3–3.5).
//
// The plant is the DP's own (controllers/plant.hpp over dp::VehicleProblem::operating_point):
// same component models, same cycle steps, same demand capping, same engine on/off rule (the
// cheaper of clutch closed and declutched, ties declutched). Each step a Strategy chooses
// (HPM displacement fraction, gear) at the actual HPA pressure; the plant answers with the full
// operating point, and the simulator integrates the pressure (exact polytropic HPA, eq 2.16).
// A Run holds the operating point of every step, so it is evaluated by the same code whether it
// comes from a strategy or from a DP trajectory (run_from_dp), and its signals are the DP forward
// pass's (VehicleProblem::signal_names()) plus the strategy's own.
//
// Metrics (evaluate_run): fuel; the equivalent fuel of the HPA energy difference at the end,
// eq (3.17), with the run's mean HPM efficiency (time average over the steps the HPM works) and
// mean BSFC (fuel over positive engine work); braking energy at the wheels (−T_w ω_w over the
// braking steps), the energy that went into the HPA during them (eq 2.16) and their ratio, the
// recovery rate; the share of HPM working time with η > 0.75 (Fig. 3.15); shifts; modes; and an
// energy balance: engine shaft work + hydraulic work taken by the HPM (Δp·q·Δt, the plant's own
// step) = wheel work + mechanical braking + driveline mesh and clutch-slip losses + HPM losses
// (T_loss·|ω| + |Δp|·|Q_loss|), each loss from its model, so the residual checks the plant's
// bookkeeping. Separately, hpa_step_defect is the gap between the plant's Δp·q·Δt at the
// start-of-step pressure and the exact change of the accumulators' stored energy (explicit step).
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "controllers/plant.hpp"
#include "dp/solver.hpp"

namespace hhv::ctl {

/// One step's decision.
struct Control {
  double displacement = 0.0;  ///< HPM displacement fraction ∈ [−1, 1] (0 for the original vehicle)
  int gear = 1;               ///< 1-based
};

/// A practical strategy: chooses once per step (a virtual call per step is fine).
class Strategy {
 public:
  virtual ~Strategy() = default;
  virtual std::string name() const = 0;
  /// Called once before step 0.
  virtual void reset(const Plant& plant) = 0;
  /// The control of step d.k at the actual HPA pressure [Pa].
  virtual Control decide(const Plant& plant, const StepDemand& d, double pressure) = 0;
  /// The plant's answer to the control just chosen (for the strategy's state and signals).
  virtual void observe(const dp::OperatingPoint& /*point*/) {}
  /// Extra per-step signals, fixed after reset().
  virtual std::vector<std::string> signal_names() const { return {}; }
  virtual std::vector<std::string> signal_units() const { return {}; }
  /// Values of the last step (size of signal_names()).
  virtual void signals(std::span<double> /*out*/) const {}
};

/// A simulated (or DP) run over a cycle.
struct Run {
  std::string source;                      ///< strategy name or "dp"
  std::vector<dp::OperatingPoint> points;  ///< per step
  std::vector<double> pressure;            ///< Pa, steps + 1 (PHHV; zeros for the original)
  std::vector<std::string> extra_names, extra_units;
  std::vector<double> extra;               ///< steps × extra_names.size()
};

struct SimOptions {
  std::optional<double> initial_pressure;  ///< Pa; default hpa.pressure_initial (30 MPa)
  /// Called every step with (steps done, total).
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Runs `strategy` over the plant's cycle. @throws InfeasibleError naming the step when the plant
/// cannot follow the strategy's choice (or the pressure leaves [P_min, P_max]).
Run simulate(const Plant& plant, Strategy& strategy, const SimOptions& options = {});

/// A DP trajectory as a Run (the operating point of every step at the DP's state and control).
Run run_from_dp(const Plant& plant, const dp::DpTrajectory& trajectory);

struct EnergyBalance {  ///< J over the run
  double engine = 0;       ///< engine shaft work (net, motoring counted negative)
  double hydraulic = 0;    ///< Σ Δp·q·Δt taken by the HPM from the accumulators (net)
  double wheel = 0;        ///< Σ T_w ω_w Δt (net demand at the wheels)
  double brakes = 0;       ///< mechanical braking
  double mesh_losses = 0;  ///< gearbox, final drive and HPM gear
  double slip_losses = 0;  ///< engine clutch slipping at idle (launch)
  double hpm_losses = 0;   ///< HPM torque and flow losses
  double residual = 0;     ///< engine + hydraulic − (wheel + brakes + losses)
  double scale = 0;        ///< Σ of the magnitudes of the flows (for a relative residual)
  double stored_change = 0;   ///< exact Δ(E_HPA − W_LPA) over the run (eq 2.16 and the LPA gas)
  double hpa_step_defect = 0; ///< −stored_change − hydraulic
};

struct RunMetrics {
  double fuel = 0;               ///< kg
  double distance = 0;           ///< m
  double p_initial = 0, p_final = 0;  ///< Pa
  double hpa_energy_change = 0;  ///< J, E_HPA(p_final) − E_HPA(p_initial), eq (2.16)
  double hpm_mean_efficiency = 0;  ///< time average over the steps with the HPM working
  double hpm_working_time = 0;     ///< s
  double hpm_eff_above_075_share = 0;  ///< share of the HPM working time with η > 0.75
  double engine_energy = 0;      ///< J, positive engine shaft work
  double engine_mean_bsfc = 0;   ///< kg/J, fuel / engine_energy
  double equivalent_fuel = 0;    ///< kg, eq (3.17) for hpa_energy_change
  double fuel_corrected = 0;     ///< kg, fuel − equivalent_fuel
  double braking_energy = 0;     ///< J at the wheels over the braking steps
  double recovered_energy = 0;   ///< J into the HPA over the braking steps
  double recovery_rate = 0;      ///< recovered / braking
  /// J, the braking energy of the steps the HPM can brake at all (moving, below its maximum speed:
  /// its clutch can close), and recovered / that: what the rule and the HPM make of that part.
  double braking_energy_hpm_range = 0;
  double recovery_rate_hpm_range = 0;
  double mechanical_brake_energy = 0;  ///< J
  int shift_count = 0;
  int capped_steps = 0;
  std::vector<double> mode_share;  ///< kDriveModeCount, share of time
  std::vector<double> gear_share;  ///< per gear, share of moving time with the engine coupled
  EnergyBalance balance;
};

RunMetrics evaluate_run(const Plant& plant, const Run& run);

}  // namespace hhv::ctl
