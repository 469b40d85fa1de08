// A truck powertrain in the time domain (thesis Fig. 5.1, eq 5.1–5.7; Fig. 6.1, eq 6.1–6.8; eq 2.2
// for the load): a driveline network (data/drivelines/phhv6.toml by default; phhv7 adds the AMT's
// gears and synchronizer; original6/original7 have no HPM), in the scenario's gear and mass, with
// its friction elements — the engine clutch, the synchronizer and the HPM clutch if the network has
// them, the engine's and the HPM rotor's friction to ground and the tyres' rolling resistance — and
// the components that drive it:
//  - the engine (EngineModel): combustion torque after a first-order lag of 50 ms (fuel-injection
//    response within a few firing events; turbo lag ignored at these loads — our choice), zero
//    until the scenario fuels it; its friction T_drag(ω) is the ground friction element's capacity
//    (cranking drag below ignition, motoring drag above), so the engine at rest stays at rest until
//    the clutch torque exceeds it; no idle governor (the controller sets the torque);
//  - the engine clutch, eq (2.18): capacity μ F_n R_c N_c from the [clutch] keys, the normal force
//    following its command after a 30 ms first-order actuator lag (our choice, a pneumatic AMT
//    clutch actuator); the HPM clutch likewise (μ 0.3, 2 faces, 0.10 m, 17 kN: 1020 N·m, 1.5 × the
//    HPM's torque at 40 MPa — our choice);
//  - the HPM (core/hpm.hpp) at the displacement of its control, hpm_actuator.hpp: its ideal torque
//    x D Δp/2π on the rotor, its friction losses (viscous, Coulomb, hydrodynamic) as the rotor's
//    ground friction; the HPA/LPA (core/accumulator.hpp) whose oil volume is a state;
//  - the synchronizer (eq 6.3–6.4): a cone clutch, T_s = μ F r_c / sin α (oil, μ 0.1; 60 mm cone
//    radius, 7° cone angle, 2.5 kN from the shift actuator: 123 N·m; 20 ms actuator lag — our
//    choices for a medium-duty AMT); it joins the input shaft and the gears across the selected
//    gear's ratio, so it can only stick when the speeds match; stuck, its dog teeth are engaged and
//    hold any torque (a form fit) until the shift actuator releases it (release());
//  - the road load of eq (2.2): aerodynamic drag as a torque on the vehicle node, rolling
//    resistance M g f_r R_w as that node's ground friction (so a vehicle at rest stays at rest).
// The energy integrals ride along as quadratures: engine combustion (indicated) work, HPM ideal
// work, aerodynamic work, damping and friction work per element, hydraulic work Δp·Q, fuel mass.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "controllers/transient/driveline.hpp"
#include "controllers/transient/hpm_actuator.hpp"
#include "controllers/transient/hybrid_system.hpp"
#include "core/accumulator.hpp"
#include "core/engine.hpp"
#include "core/error.hpp"
#include "core/hpm.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::transient {

/// What the powertrain needs beyond the vehicle file. Defaults: the choices in the header comment.
struct PowertrainOptions {
  std::string driveline = "phhv6";      ///< preset or file (vibration::load_driveline)
  int gear = 4;                         ///< AMT gear held during the scenario
  double engine_torque_lag = 0.05;      ///< s
  double clutch_actuator_lag = 0.03;    ///< s, both clutches
  double hpm_clutch_friction_coefficient = 0.3;
  double hpm_clutch_mean_radius = 0.10;  ///< m
  double hpm_clutch_surfaces = 2;
  double hpm_clutch_max_normal_force = 17000.0;  ///< N
  double synchronizer_friction_coefficient = 0.1;
  double synchronizer_cone_radius = 0.06;  ///< m
  double synchronizer_cone_angle = 0.12217304763960307;  ///< rad (7°)
  double synchronizer_max_force = 2500.0;  ///< N
  double synchronizer_actuator_lag = 0.02;  ///< s
  double static_friction_ratio = 1.0;   ///< static / kinetic capacity of every friction element
  HpmActuatorParams hpm_actuator;
  /// Whether external torques may act on the nodes (set_external_torque): their work is then one more
  /// quadrature (without them the run's quadratures, and its steps, are as before).
  bool external_torques = false;
  void validate() const;  ///< @throws ParameterError naming the field
};

/// The actuators' commands at one instant.
struct PowertrainCommand {
  double engine_torque = 0.0;        ///< N·m, brake torque wanted (the combustion part follows with its lag)
  bool engine_fuelled = false;       ///< false: no combustion (before ignition)
  double engine_clutch_force = 0.0;  ///< N, normal force wanted
  double hpm_clutch_force = 0.0;     ///< N
  double hpm_displacement = 0.0;     ///< displacement fraction wanted, [−1, 1]
  double synchronizer_force = 0.0;   ///< N, axial force wanted
};

/// Where a scenario starts.
struct InitialCondition {
  double hpa_pressure = 0.0;  ///< Pa (ignored without an HPM)
  double speed = 0.0;         ///< m/s, every shaft turning with the vehicle, springs relaxed
  bool engine_coupled = false;  ///< true: the engine clutch stuck, the engine at its gear's speed; false: at rest, open
};

/// What a controller measures (and what the run records).
struct PowertrainMeasurement {
  double engine_speed = 0.0;         ///< rad/s
  double clutch_speed = 0.0;         ///< rad/s, engine clutch disc
  double input_speed = 0.0;          ///< rad/s, AMT input shaft
  double gears_speed = 0.0;          ///< rad/s, AMT gears on the output shaft (the output's without them)
  double driveshaft_speed = 0.0;     ///< rad/s (AMT output)
  double hpm_speed = 0.0;            ///< rad/s
  double vehicle_speed = 0.0;        ///< m/s
  double vehicle_acceleration = 0.0; ///< m/s²
  double engine_torque = 0.0;        ///< N·m, brake torque (combustion + friction)
  double engine_clutch_torque = 0.0; ///< N·m, transmitted, engine → clutch disc
  double engine_clutch_capacity = 0.0;  ///< N·m
  double hpm_clutch_torque = 0.0;    ///< N·m, transmitted, clutch disc → rotor (negative: driving)
  double synchronizer_torque = 0.0;  ///< N·m, on the input shaft's side
  /// N·m per friction element (Driveline order): the torque its b side receives from its a side.
  std::array<double, 8> friction_torque{};
  double hpm_torque = 0.0;           ///< N·m, HPM shaft torque
  double hpm_displacement = 0.0;     ///< fraction
  double hpa_pressure = 0.0;         ///< Pa
  double pressure_difference = 0.0;  ///< Pa, HPA − LPA
  double driveshaft_torque = 0.0;    ///< N·m, in the driveshaft spring
  bool engine_clutch_stuck = false;
  bool hpm_clutch_stuck = false;
};

class Powertrain {
 public:
  /// @throws InputError for a vehicle without hydraulics, a bad driveline or options.
  Powertrain(const VehicleConfig& vehicle, const PowertrainOptions& options);

  // State layout.
  int size() const { return hpa_oil_ + 1; }
  int mechanical() const { return 0; }
  int engine_torque_state() const { return engine_torque_; }
  int engine_clutch_force_state() const { return engine_clutch_force_; }
  int hpm_clutch_force_state() const { return hpm_clutch_force_; }
  int synchronizer_force_state() const { return synchronizer_force_; }
  int actuator_state() const { return actuator_; }
  int hpa_oil_state() const { return hpa_oil_; }
  /// The quadratures, J (fuel in kg), in this order (kHpmShaft: the HPM's ideal torque's work; its
  /// losses are in the friction terms; kFriction0 + f: friction element f's work), then, with
  /// options().external_torques, the external torques' work (external_work()):
  enum EnergyTerm { kCombustion, kHpmShaft, kAero, kDamping, kHydraulic, kFuel, kFriction0 };
  int quadrature_count() const { return external_work() + (options_.external_torques ? 1 : 0); }
  int external_work() const { return kFriction0 + driveline_.frictions(); }
  void quadratures(std::span<const double> y, const PowertrainCommand& cmd, std::span<double> qdot);

  /// The state at `start`: the HPM clutch (and the synchronizer) stuck, the engine clutch as asked.
  /// @throws InputError for an HPA pressure outside its range.
  std::vector<double> initial_state(const InitialCondition& start);

  void derivatives(double t, std::span<const double> y, const PowertrainCommand& cmd, std::span<double> ydot);
  /// The measurements at a state (they depend on the state alone: the commands act through lags).
  PowertrainMeasurement measure(std::span<const double> y);

  // The friction elements' events (Driveline's), evaluated with the command in force.
  int event_count() const { return driveline_.frictions(); }
  void event_functions(double t, std::span<const double> y, const PowertrainCommand& cmd, std::span<double> g);
  int event_direction(int i) const { return driveline_.event_direction(i); }
  std::vector<std::string> settle(double t, std::span<double> y, const PowertrainCommand& cmd,
                                  std::span<const int> fired);

  /// Mechanical energy stored (kinetic + springs), J.
  double stored_energy(std::span<const double> y) const;
  /// The run's mechanical energy balance from independent quantities: (combustion + HPM work −
  /// aerodynamic, damping and friction work − Δ stored energy) / input work, from the start and end
  /// states and the end quadratures.
  double energy_residual_relative(std::span<const double> y_start, std::span<const double> y_end,
                                  std::span<const double> q_end) const;
  /// The driveline's recorded signals (node speeds, shaft twists, friction torques) and their values,
  /// the first entries of every scenario's series.
  std::vector<SignalInfo> driveline_signals() const;
  /// Writes driveline_signals()' values at (y, m) from values[0]; returns how many.
  std::size_t sample_driveline(std::span<const double> y, const PowertrainMeasurement& m,
                               std::span<double> values) const;
  /// HPA energy, eq (2.16), J, at the state's oil volume.
  double hpa_energy(std::span<const double> y) const;
  double hpa_pressure(std::span<const double> y) const;

  const Driveline& driveline() const { return driveline_; }
  const VehicleConfig& vehicle() const { return vehicle_; }
  const EngineModel& engine() const { return engine_; }
  const Hpm& hpm() const { return hpm_; }
  const Accumulator& hpa() const { return hpa_; }
  bool has_hpm() const { return hpm_node_ >= 0; }
  bool has_synchronizer() const { return synchronizer_ >= 0; }
  /// Selects the AMT gear (the synchronizer must be slipping). @throws InputError.
  void select_gear(int gear) {
    driveline_.set_gear(gear);
    invalidate();
  }
  /// Lets a stuck friction element slip (its direction is decided at the next settle()).
  void release(int friction) {
    if (driveline_.contact(friction) == Contact::kStuck) driveline_.set_contact(friction, Contact::kSlipping, 0);
    invalidate();
  }
  /// An external torque on a node (N·m, in the node's coordinates; a process disturbance such as the
  /// road's or the combustion's), constant until set again: a change of the discrete state, so set it
  /// at an event. Its work is a quadrature (external_work()), an input of the energy balance.
  /// @throws InputError unless options().external_torques.
  void set_external_torque(int node, double torque) {
    HHV_THROW_UNLESS(options_.external_torques, "powertrain: external torques need options.external_torques");
    external_.at(static_cast<std::size_t>(node)) = torque;
    invalidate();
  }
  /// The engine clutch's friction coefficient relative to its [clutch] value (1; a process
  /// disturbance lets it drift), constant until set again: set it at an event.
  void set_engine_clutch_friction_factor(double factor) {
    engine_clutch_factor_ = factor;
    invalidate();
  }
  double engine_clutch_friction_factor() const { return engine_clutch_factor_; }
  const PowertrainOptions& options() const { return options_; }
  double gear_ratio() const;
  /// N·m of clutch capacity per N of normal force.
  double engine_clutch_gain() const;
  double hpm_clutch_gain() const;
  double synchronizer_gain() const;
  // Node and element indices.
  int engine_node() const { return engine_node_; }
  int clutch_node() const { return clutch_node_; }
  int hpm_node() const { return hpm_node_; }
  int vehicle_node() const { return vehicle_node_; }
  int engine_clutch() const { return engine_clutch_; }
  int hpm_clutch() const { return hpm_clutch_; }  ///< −1 without an HPM
  int synchronizer() const { return synchronizer_; }  ///< −1 without one
  int input_node() const { return input_node_; }
  int output_node() const { return output_node_; }

 private:
  static constexpr double kDogClutchCapacity = 1e7;  // N·m: a form fit, never slips
  void loads(std::span<const double> y, std::span<double> torque, std::span<double> capacity);
  // Every function of the state alone (loads, the driveline's evaluation, the HPM's operating point,
  // the accumulators' pressures) is evaluated once per state: the integrator asks the measurements,
  // the derivatives, the quadratures and the event functions at the same state, and each of them
  // used to repeat it. Cached on the state's values and invalidated by every change of the discrete
  // state (contacts, gear); the values are the same bits as an evaluation from scratch.
  void evaluate(std::span<const double> y);
  void invalidate() { cached_ = false; }
  bool cached_ = false;
  std::vector<double> cache_key_;
  double drag_ = 0.0, p_hpa_ = 0.0, dp_ = 0.0, x_ = 0.0;
  HpmPoint hp_{};  // at the rotor's speed, or 1e-300 rad/s at rest (loads())

  VehicleConfig vehicle_;
  PowertrainOptions options_;
  EngineModel engine_;
  Hpm hpm_;
  Accumulator hpa_;
  LowPressureAccumulator lpa_;
  HpmActuator actuator_model_;
  Driveline driveline_;
  DrivelineForces forces_;
  int engine_node_ = 0, clutch_node_ = 0, input_node_ = 0, gears_node_ = -1, output_node_ = 0, hpm_node_ = -1;
  int vehicle_node_ = 0;
  int engine_clutch_ = 0, synchronizer_ = -1, hpm_clutch_ = -1, engine_friction_ = 0, hpm_friction_ = -1, rolling_ = 0;
  int driveshaft_shaft_ = 0;
  int engine_torque_ = 0, engine_clutch_force_ = 0, hpm_clutch_force_ = 0, synchronizer_force_ = 0, actuator_ = 0;
  int hpa_oil_ = 0;
  std::vector<double> torque_, capacity_, mech_dot_;
  std::vector<double> external_;  // N·m per node
  double engine_clutch_factor_ = 1.0;
};

}  // namespace hhv::transient
