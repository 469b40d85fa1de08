// One design point of a study: the vehicle with the point's values, its fuel over every case by
// the DP (thesis §3.2, eq 3.1–3.5) and/or the rule-based EMS (§3.3), both on one plant
// (controllers/ems_case.hpp), and the design metrics of §2.3.2 that need no simulation.
//
// Fuel per case and strategy is corrected to the initial pressure by eq (3.17) (RunMetrics of
// controllers/simulator.hpp): the rule-based EMS ends wherever its rules take the HPA, the DP
// anywhere in its final window. recovery_rate is the energy into the HPA over the braking steps
// divided by the braking energy at the wheels (§3.5).
//
// Reuse: the per-step precomputation of the DP problem (the engine's fuel rows per gear, wheel
// demands, capped accelerations: plant::VehiclePlant::StepTable) depends on the case and on every
// vehicle key but the accumulators'; when every design key is an accumulator's (hpa.*, lpa.*) the
// Evaluator keeps one table per case, so such a sweep builds one per case instead of recomputing
// it in every pass of every point (same bits).
//
// The HPA of core/accumulator.hpp (eq 2.16) is parameterized exactly as the thesis's design
// variables: hpa.pressure_min_MPa is the pre-charge P0 = the minimum working pressure, and
// hpa.gas_volume_L is V0, the gas volume at P0 ("the corresponding inert gas volume at the minimum
// pressure", §2.3.2). A point (P0, V0) therefore changes both the state range [P0, P_max] of the DP
// and the P(V_oil) curve; the usable oil V0·(1 − (P0/P_max)^(1/k)) and the capacity follow.
//
// Design metrics (no DP):
//   shell volume   the bladder accumulator's shell holds the gas at pre-charge: V_shell ≈ V0.
//   mass proxy     thin-walled steel cylinder for P_max: m ≈ 2·ρ_s·P_max·V_shell/σ_a (hoop stress,
//                  heads neglected), ρ_s = 7850 kg/m³, σ_a = 300 MPa (a 4130-class shell with a
//                  safety factor ≈ 2.5–3; our choice). 70 L at 40 MPa → 146 kg, the order of
//                  catalogue 40 MPa bladder accumulators of that size.
//   braking        §2.3.2 / Fig. 3.3 line OA: below braking intensity z = 0.1 the HPM alone brakes,
//                  so at the minimum pressure (HPA empty, P = P0, LPA at its pre-charge) the HPM at
//                  full displacement in pump mode must give the wheel torque z·M·g·R_w. Available:
//                  |T_shaft(x = −1, Δp(P0), ω_h)| of core/hpm.hpp (ideal torque plus the friction
//                  the unit absorbs) through the HPM gear and final drive, evaluated at
//                  constraints.braking_speed_kmh (default 30 km/h). brake_margin = available /
//                  required − 1 ≥ 0 meets it.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "core/drive_cycle.hpp"
#include "core/plant/vehicle_plant.hpp"
#include "core/vehicle_config.hpp"
#include "design/study.hpp"

namespace hhv::design {

struct DesignMetrics {
  double gas_volume_L = 0;  ///< V0 at P0
  double pressure_min_MPa = 0, pressure_max_MPa = 0;
  double usable_oil_L = 0;    ///< oil between P0 and P_max
  double capacity_kJ = 0;     ///< energy between P0 and P_max, eq (2.16)
  double shell_volume_L = 0;  ///< ≈ V0
  double mass_proxy_kg = 0;
  double brake_torque_available_Nm = 0, brake_torque_required_Nm = 0;  ///< at the wheels
  double brake_margin = 0;  ///< available / required − 1 (+inf without a requirement)
  /// Constraint values g ≤ 0 (scaled to O(1)): braking, gas volume, mass; 0 where not set.
  std::vector<double> constraints;
  bool meets_constraints(double tol = 1e-9) const;
};

/// One strategy on one case.
struct StrategyMetrics {
  bool feasible = false;
  double fuel_g = NAN;            ///< as run
  double fuel_corrected_g = NAN;  ///< eq (3.17), to the initial pressure
  double fuel_L_per_100km = NAN;  ///< of fuel_corrected_g
  double p_final_MPa = NAN, recovery_rate = NAN;
  double seconds = 0;  ///< DP solve or simulation
};

struct CaseMetrics {
  StrategyMetrics dp, rule;  ///< each only when the objective asks for it
  double setup_seconds = 0;  ///< the plant (VehiclePlant, step table)
};

struct PointMetrics {
  std::vector<double> x;  ///< design vector in the keys' units
  DesignMetrics design;
  std::vector<CaseMetrics> cases;
  bool feasible = false;   ///< the objective's strategy ran every case
  double objective = NAN;  ///< Σ w·L/100km / Σ w of the objective's strategy; NaN when infeasible
  double fuel_g = NAN;     ///< Σ w·fuel_corrected_g / Σ w of the same
  double rule_objective = NAN, rule_fuel_g = NAN;  ///< objective "both": the same for the rule
};

/// Names of the constraint entries of DesignMetrics::constraints.
const std::vector<std::string>& constraint_names();

class Evaluator {
 public:
  /// Loads the base vehicle (study.vehicle with study.set) and the cycles once, and checks that
  /// every design key is a numeric key of that vehicle. @throws InputError.
  explicit Evaluator(const Study& study);
  const Study& study() const { return study_; }
  const std::vector<std::string>& keys() const { return keys_; }
  /// The study's vehicle before any design variable is applied.
  const VehicleConfig& base_vehicle() const { return base_; }

  /// The vehicle of a design vector (keys() order, each value in its key's unit) for a case's
  /// mass: the base vehicle with each key set by core/vehicle_config's set_numeric.
  /// @throws InputError naming the design point when the values make no valid vehicle.
  VehicleConfig vehicle(std::span<const double> x, double mass_kg) const;
  /// The cheap metrics (no DP). @throws InputError for an invalid vehicle.
  DesignMetrics design_metrics(std::span<const double> x) const;
  /// Everything, DP/rule included, with `threads` OpenMP threads inside each DP solve. Thread-safe.
  PointMetrics evaluate(std::span<const double> x, int threads) const;

  /// Column names of a flattened point (design keys first), and the flattening; `timing` gets
  /// setup and solve seconds per case (kept out of the table: they are not reproducible).
  std::vector<std::string> columns() const;
  std::vector<std::string> column_units() const;
  std::vector<double> row(const PointMetrics& p) const;
  std::vector<std::string> timing_columns() const;
  std::vector<double> timing_row(const PointMetrics& p) const;
  /// Step tables built so far (tests: one per case for an accumulator sweep).
  std::size_t step_tables_built() const { return tables_built_; }

 private:
  using StepTable = plant::VehiclePlant::StepTable;
  CaseMetrics solve_case(std::size_t c, const VehicleConfig& v, int threads) const;
  std::shared_ptr<const StepTable> shared_table(std::size_t c) const;
  void keep_table(std::size_t c, std::shared_ptr<const StepTable> table) const;
  bool runs_dp() const { return study_.objective != ObjectiveKind::Rule; }
  bool runs_rule() const { return study_.objective != ObjectiveKind::Dp; }

  Study study_;
  std::vector<std::string> keys_;
  VehicleConfig base_;
  std::vector<DriveCycle> cycles_;
  bool share_tables_ = false;
  mutable std::atomic<std::size_t> tables_built_{0};
  mutable std::mutex tables_mutex_;
  // Per case (null until its first point): with only accumulator keys swept, every point of a case
  // has the same step physics (VehiclePlant checks it).
  mutable std::vector<std::shared_ptr<const StepTable>> tables_;
};

}  // namespace hhv::design
