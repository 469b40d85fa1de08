// HPM transient torque, thesis §4.2.2, eq (4.19)–(4.21): an axial-piston unit with z pistons on a
// swash plate, each cylinder connected in turn to the two ports through the valve-plate timing.
//
// Piston i sits at φ_i = θ + 2π i / z. With V_c0 the cylinder volume at bottom dead centre (φ = 0,
// the volume at zero swash angle), the cylinder volume and pressure obey (eq 4.19, leakage Q_l
// neglected as in the thesis):
//   V(φ)  = V_c0 − R A (1 − cos φ) tan α,                A = π d²/4
//   dp/dφ = β (A R tan α ω sin φ − Q) / (ω V(φ))       (mass conservation; the thesis's leading
//                                                        minus sign measures φ the other way round)
//   Q     = Σ_ports sign(p − p_d) C_d A_d a_d(φ) √(2/ρ) |p − p_d| / √(|p − p_d| + p_t)    (4.20)
// Q is the flow out of the cylinder into each port; a_d(φ) is the normalized discharge area of the
// valve-plate timing (Fig. 4.4(a)); p_t = 0.05 MPa rounds the orifice law to laminar below it
// (otherwise dQ/dp is infinite at p = p_d and no integrator is stable). The ODE is integrated by
// backward Euler in φ (one scalar Newton solve per step, bracketed: dQ/dp > 0) at 0.01°, two
// revolutions, the second kept (the cylinder pressure is periodic after one).
// Shaft torque, positive in the direction of rotation (eq 4.21 is the torque the pistons put on the
// swash plate, which a pump absorbs):
//   T_h = −Σ_i A p_i tan α R sin φ_i
// so a motor (high-pressure port on the expanding half, π < φ < 2π) gives T_h ≈ +Δp D x / 2π.
//
// Valve-plate timing (ours; Fig. 4.4(a) is not in the text): a kidney port on each half, with dead
// zones around both dead centres and a V-shaped relief notch before each main opening. Port A
// (0 < φ < π, where the volume shrinks) over φ in degrees: closed to 4°, notch opening to 5 % of the
// area at 16°, main port to 100 % at 36°, full to 156°, closing to 0 at 176°; port B the same
// shifted by 180°. Dead zones 176–184° and 356–364°: the cylinder is sealed across the dead centres.
//
// Geometry for the 107 cm³/rev unit (Table 2.2, core/hpm.hpp), typical of 9-piston 100–125 cm³
// swash-plate units: z = 9 (an odd z gives 2z pulses per revolution: 18 × 241.7 rpm / 60 = 72.5 Hz,
// the thesis's lowest HPM excitation frequency at engine idle), d = 22 mm, α_max = 20°, and R from
// D = 2 z A R tan α_max: R = 43.0 mm. Dead volume at full stroke 6 cm³ per cylinder (half the 11.9
// cm³ swept), port area A_d = 2.0 cm², C_d = 0.7; oil ρ and β of the vehicle's [hpm] section.
#pragma once

#include <vector>

#include "core/hpm.hpp"

namespace hhv::vibration {

enum class HpmOperation { Motor, Pump };

struct HpmExcitationParams {
  int pistons = 9;
  double displacement = 107e-6;                                    // m³/rev at full stroke (hpm.displacement_cc)
  double piston_diameter = 0.022;                                  // m
  double max_swash_angle = 20.0 * 3.14159265358979323846 / 180.0;  // rad
  double dead_volume = 6e-6;                                       // m³ per cylinder at full stroke
  double port_area = 2.0e-4;                                       // m², A_d at a_d = 1
  double discharge_coefficient = 0.7;                              // C_d
  double transition_pressure = 0.05e6;                             // Pa, p_t
  double oil_density = 870.0;                                      // kg/m³ (hpm.oil_density)
  double bulk_modulus = 1.7e9;                                     // Pa (hpm.oil_bulk_modulus_GPa)
  /// Port A normalized area: (φ in rad, a_d) points, linear between them, closed elsewhere in
  /// [0, π]; port B is port A shifted by π.
  std::vector<std::pair<double, double>> port_a_timing;
  double step = 0.01 * 3.14159265358979323846 / 180.0;  // rad, integration and sample step

  /// z = 9, geometry and timing as in the header comment; displacement and oil from `hpm`.
  static HpmExcitationParams from_hpm(const HpmParams& hpm);
  double piston_area() const;
  /// R from D = 2 z A R tan α_max.
  double pitch_radius() const;
  /// Samples per revolution (2π / step, rounded to a multiple of z).
  int samples_per_revolution() const;
  /// @throws InputError naming the field and the rule.
  void validate() const;
  /// Normalized discharge area of port A and port B at φ (any angle).
  double port_a(double phi) const;
  double port_b(double phi) const;
};

struct HpmOperatingPoint {
  double speed = 0.0;                  // rad/s, HPM shaft
  double high_pressure = 30e6;         // Pa (HPA)
  double low_pressure = 1e6;           // Pa (LPA)
  double displacement_fraction = 1.0;  // x in (0, 1]: tan α = x tan α_max
  HpmOperation operation = HpmOperation::Motor;
};

struct HpmTorque {
  std::vector<double> shaft_angle;       // rad, θ over one revolution
  std::vector<double> pressure;          // Pa, piston 0 (φ = θ)
  std::vector<double> discharge_area_a;  // normalized, port A at φ = θ (Fig. 4.4(a))
  std::vector<double> discharge_area_b;
  std::vector<double> torque;  // N·m, T_h
  double ideal_torque = 0.0;   // N·m, ± Δp x D / 2π (+ motor, − pump)
};

/// One revolution of the HPM torque at a steady operating point. @throws InputError.
HpmTorque hpm_torque(const HpmExcitationParams& params, const HpmOperatingPoint& op);

}  // namespace hhv::vibration
