// The HPM's displacement control, thesis eq (2.3)–(2.13): a 4/3 proportional valve (spool eq 2.3,
// control gaps eq 2.4–2.7) feeds the two chambers of the control cylinder (eq 2.8–2.12), whose
// pressure difference turns the swashplate (eq 2.13); the displacement follows from the angle,
// eq (2.14): x = tan α / tan α_max. A proportional angle loop (the unit's electro-proportional
// displacement control) sets the solenoid current, i = k_p (α − α_cmd) − k_d α̇, limited to ±i_max
// (a positive spool drains chamber 1 and fills chamber 2, which turns the swashplate back).
//
// States: spool position and velocity, the two chamber pressures, swashplate angle and rate.
// The control gaps follow the orifice law with √|Δp|; below `laminar_pressure` the flow is taken
// laminar (linear in Δp, continuous at the threshold), which bounds the flow gain at Δp = 0, as the
// HPM excitation model does (vibration/hpm_excitation.hpp).
//
// Parameters for the 107 cm³/rev unit (the thesis gives none; ours, from typical values of
// displacement-controlled axial-piston units of this size):
//  - spool: 20 g, 20 kN/m centring springs, ζ = 0.7 (160 Hz), 20 N/A solenoid, ±1 A → ±1 mm stroke;
//  - valve: C_v = 0.61 (sharp-edged orifice), 5 mm port width, 4 MPa servo supply (a reducing valve
//    off the HPA line), 0.1 MPa tank;
//  - control cylinder: Ø25 mm piston (4.9 cm²), 20 cm³ per chamber with its lines, the HPM's oil
//    bulk modulus 1.7 GPa, leakage resistance 10¹³ Pa·s/m³ (0.01 L/min at 1.5 MPa: "very small",
//    the thesis neglects it);
//  - swashplate: 0.01 kg·m² with the piston, 60 mm lever arm (x_p = r_sw α), 200 N·m/rad reset
//    spring, 5 N·m·s/rad damping, α_max = 20° (vibration/hpm_excitation's unit), M_sw = 0 (the
//    pistons' mean moment about the pivot; no data);
//  - loop: k_p = 5 A/rad (a 28 ms time constant once the spool no longer saturates),
//    k_d = 0.02 A·s/rad.
// Full-stroke step (0 → 100 %): 10–90 % in 0.103 s, slower than the engine's 50 ms torque lag
// (engine_dynamics.hpp), as Fig. 5.7 needs; tests/controllers/transient pin the figure.
#pragma once

#include <span>

namespace hhv::transient {

struct HpmActuatorParams {
  double spool_mass = 0.02;             ///< kg, m_sp
  double spool_damping = 28.0;          ///< N·s/m, c_sp (ζ = 0.7)
  double spool_stiffness = 2.0e4;       ///< N/m, k_sp
  double solenoid_gain = 20.0;          ///< N/A, k_i
  double current_max = 1.0;             ///< A
  double discharge_coefficient = 0.61;  ///< C_v
  double port_width = 5e-3;             ///< m, w_v
  double supply_pressure = 4e6;         ///< Pa, p_v
  double tank_pressure = 0.1e6;         ///< Pa, p_T
  double oil_density = 870.0;           ///< kg/m³, ρ_c
  double laminar_pressure = 0.05e6;     ///< Pa, below it the gap flow is linear in Δp
  double bulk_modulus = 1.7e9;          ///< Pa, B
  double piston_area = 4.909e-4;        ///< m², A_p (Ø25 mm)
  double chamber_volume = 2e-5;         ///< m³, V_1i = V_2i
  double leakage_resistance = 1e13;     ///< Pa·s/m³, R_L
  double swashplate_inertia = 0.01;     ///< kg·m², J_sw
  double lever_arm = 0.06;              ///< m, r_sw
  double reset_stiffness = 200.0;       ///< N·m/rad, k_sw
  double swashplate_damping = 5.0;      ///< N·m·s/rad, c_sw
  double angle_max = 0.3490658503988659;  ///< rad, α_max = 20°
  double position_gain = 5.0;           ///< A/rad, k_p (28 ms time constant once the spool no longer saturates)
  double rate_gain = 0.02;              ///< A·s/rad, k_d
  void validate() const;  ///< @throws ParameterError naming the field
};

class HpmActuator {
 public:
  static constexpr int kStates = 6;  // x_sp, v_sp, p1, p2, α, α̇
  explicit HpmActuator(const HpmActuatorParams& params);
  const HpmActuatorParams& params() const { return p_; }

  /// Rest state at angle 0 with both chambers at the pressure that holds it (half the supply).
  void rest_state(std::span<double> state) const;
  /// Derivatives for a commanded displacement fraction x_cmd ∈ [−1, 1].
  void derivatives(std::span<const double> state, double x_cmd, std::span<double> dot) const;
  /// Displacement fraction of the state, eq (2.14), clamped to [−1, 1] (the swashplate's stops).
  double displacement(std::span<const double> state) const;
  /// Swashplate angle (rad) for a displacement fraction.
  double angle_for(double x) const;
  /// Solenoid current (A) the loop sets at this state and command.
  double current(std::span<const double> state, double x_cmd) const;

 private:
  double gap_flow(double opening, double dp) const;
  HpmActuatorParams p_;
  double tan_max_ = 0.0;
};

}  // namespace hhv::transient
