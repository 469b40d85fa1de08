// Quasi-static forward simulator for practical energy-management strategies (thesis §3.3–3.5).
//
// The plant is the DP's own (core/plant/vehicle_plant.hpp): same component models, same cycle
// steps, same demand capping, same engine on/off rule (the cheaper of clutch closed and
// declutched, ties declutched). Each step a Strategy chooses (HPM displacement fraction, gear) at
// the actual HPA pressure; the plant answers with the full operating point, and the simulator
// integrates the pressure (exact polytropic HPA, eq 2.16). A Run holds the operating point of every
// step, so it is evaluated by the same code whether it comes from a strategy or from a DP
// trajectory (run_from_dp; controllers/run_evaluation.hpp), and its signals are the plant's
// (core/plant/signals.hpp) plus the strategy's own.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "controllers/plant_names.hpp"
#include "core/plant/vehicle_plant.hpp"
#include "dp/solver.hpp"

namespace hhv::ctl {

/// One step's decision.
struct Control {
  double displacement = 0.0;  ///< HPM displacement fraction ∈ [−1, 1] (0 for the original vehicle)
  int gear = 1;               ///< 1-based
  /// The clutches too (VehiclePlant::operating_point_in: the engine coupled in mode.gear or
  /// declutched at 0, the HPM clutch as given), as a DP decides them; empty (default): the plant's
  /// cheaper engine choice in `gear`, the HPM clutch closed for x ≠ 0 only (operating_point).
  std::optional<Mode> mode;
  Control(double x = 0.0, int g = 1, std::optional<Mode> m = std::nullopt) : displacement(x), gear(g), mode(m) {}
};

/// A practical strategy: chooses once per step (a virtual call per step is fine).
class Strategy {
 public:
  virtual ~Strategy() = default;
  virtual std::string name() const = 0;
  /// Called once before step 0.
  virtual void reset(const VehiclePlant& plant) = 0;
  /// The control of step d.k at the actual HPA pressure [Pa].
  virtual Control decide(const VehiclePlant& plant, const StepPhysics& d, double pressure) = 0;
  /// The plant's answer to the control just chosen (for the strategy's state and signals).
  virtual void observe(const OperatingPoint& /*point*/) {}
  /// Extra per-step signals, fixed after reset().
  virtual std::vector<std::string> signal_names() const { return {}; }
  virtual std::vector<std::string> signal_units() const { return {}; }
  /// Values of the last step (size of signal_names()).
  virtual void signals(std::span<double> /*out*/) const {}
};

/// How a run ended: every step followed, or a step the strategy's choice could not follow.
enum class RunStatus { kCompleted, kInfeasible };

/// A simulated (or DP) run over a cycle.
struct Run {
  std::string source;  ///< strategy name or "dp"
  RunStatus status = RunStatus::kCompleted;
  std::string message;                 ///< kInfeasible: the step and why
  std::size_t infeasible_step = 0;     ///< kInfeasible: the step the run stopped at
  std::vector<OperatingPoint> points;  ///< per step (up to the infeasible one, excluded)
  std::vector<double> pressure;        ///< Pa, points + 1 (PHHV; zeros for the original)
  std::vector<std::string> extra_names, extra_units;
  std::vector<double> extra;  ///< steps × extra_names.size()
  bool ok() const { return status == RunStatus::kCompleted; }
};

struct SimOptions {
  std::optional<double> initial_pressure;  ///< Pa; default hpa.pressure_initial (30 MPa)
  /// Called every step with (steps done, total).
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Runs `strategy` over the plant's cycle. A choice the plant cannot follow (out of range,
/// infeasible, or a pressure outside [pressure_min, pressure_max]) ends the run with kInfeasible and
/// a message naming the step. @throws InputError for an initial pressure outside that range.
Run simulate(const VehiclePlant& plant, Strategy& strategy, const SimOptions& options = {});

/// A DP trajectory as a Run: the operating point of every step at the DP's state and control, its
/// fuel the stage fuel the DP minimized (kg per step, without penalties: the batched form's, equal to
/// the scalar operating point's to rounding).
Run run_from_dp(const VehiclePlant& plant, const dp::DpTrajectory& trajectory, std::span<const double> stage_fuel);

}  // namespace hhv::ctl
