// Engine transient torque, thesis §4.2.1, eq (4.17)–(4.18): four cylinders, each with the gas
// (indicated) torque of its cylinder pressure and the inertia torque of its reciprocating mass.
//
//   T_p = (π D_p²/4) r_c p_g sin ζ (1 + (r_c/L_r) cos ζ)                                 (4.17)
//   T_i = m_r r_c² ω_c² [ λ/4 sin ζ − ½ sin 2ζ − 3λ/4 sin 3ζ − λ²/4 sin 4ζ ],  λ = r_c/L_r   (4.18)
//
// (4.17) is p·A·dx/dζ for the piston travel to first order in λ, x(ζ) = r_c[(1 − cos ζ) + λ/2 sin² ζ],
// and (4.18) is −m_r ẍ dx/dζ for the same x. The cylinder volume is taken from this same x,
// V(ζ) = V_c + A x(ζ), so that ∮ T_p dζ = ∮ p dV exactly: the mean gas torque is the indicated
// work per cycle × cylinders / 4π (tests/vibration/engine_excitation_test.cpp checks it against the
// closed form below).
//
// The cylinder pressure p_g (the thesis's look-up table, Fig. 4.2(a), is not in the text) comes from
// a single-zone model, ζ = 0 at firing TDC:
//   intake    −360° … −180°: p = p_int (boost pressure)
//   closed    −180° … +180°: first law with one ratio of specific heats γ and no wall heat loss,
//             dp/dζ = −γ (p/V) dV/dζ + (γ − 1)/V · Q dx_b/dζ,
//             which is the polytropic p V^γ = const in compression and expansion, plus a Wiebe heat
//             release x_b(ζ) = 1 − exp(−a ((ζ − ζ_soc)/Δζ)^(m+1)) for ζ ≥ ζ_soc (RK4 on the sample grid)
//   exhaust   +180° … +360°: p = p_exh (blow-down at BDC, where sin ζ = 0, so the torque stays continuous)
// The p is affine in the heat released per cycle Q (the ODE is linear in p), so Q is solved exactly
// for a target mean indicated torque: the project engine's (core/engine.hpp) brake torque at the
// chosen load fraction plus its friction torque fmep·V_d/4π. Closed form of the cycle work per
// cylinder (first law over the closed part, U = pV/(γ−1), plus the gas-exchange loop):
//   W = Q x_b(180°) − (p_evo − p_int) V_max/(γ − 1) + (p_int − p_exh) V_d,1
//
// Geometry from the project's engine (bore 112, stroke 132 mm, r_c 17.5, 4 cylinders, 2.2 bar
// boost, γ 1.35). Our choices where the thesis gives no value (typical of 5 L four-cylinder truck
// diesels): con-rod 215 mm (λ = 0.307), reciprocating mass 2.4 kg per cylinder (piston, rings, pin
// ≈ 1.6 kg + one third of a 2.4 kg con-rod), exhaust back-pressure 2.0 bar, Wiebe a = 6.908
// (99.9 % burned), m = 1, start of combustion 5° BTDC, duration 60°. Equal firing intervals
// 720°/cylinders (order 1-3-4-2 for four).
#pragma once

#include <vector>

#include "core/engine.hpp"

namespace hhv::vibration {

struct EngineExcitationParams {
  int cylinders = 4;
  double bore = 0.112;               // m (engine.bore_mm)
  double stroke = 0.132;             // m (engine.stroke_mm), r_c = stroke / 2
  double compression_ratio = 17.5;   // (engine.compression_ratio)
  double gamma = 1.35;               // (engine.cycle_gamma)
  double intake_pressure = 0.22e6;   // Pa (engine.intake_pressure_kPa)
  double exhaust_pressure = 0.20e6;  // Pa, our choice (turbocharged: slightly below boost)
  double conrod_length = 0.215;      // m, our choice
  double reciprocating_mass = 2.4;   // kg per cylinder, our choice
  double wiebe_a = 6.908;            // x_b(Δζ) = 0.999
  double wiebe_m = 1.0;
  double combustion_start = -5.0 * 3.14159265358979323846 / 180.0;     // rad from firing TDC
  double combustion_duration = 60.0 * 3.14159265358979323846 / 180.0;  // rad
  int samples_per_cycle = 7200;                                        // 0.1° over 720°; a multiple of 2·cylinders

  /// Geometry, γ and boost of the project's engine; the rest as above.
  static EngineExcitationParams from_engine(const EngineParams& engine);
  double crank_radius() const { return 0.5 * stroke; }
  double piston_area() const;
  double swept_volume() const;  ///< one cylinder, m³
  /// @throws InputError naming the field and the rule.
  void validate() const;
};

/// One engine cycle (720°) sampled uniformly from ζ = −360° (cylinder 1's firing TDC at ζ = 0).
struct EngineTorque {
  double speed = 0.0;                  // rad/s
  double heat_per_cycle = 0.0;         // J per cylinder per cycle (Q)
  double indicated_work = 0.0;         // J per cylinder per cycle, closed form above
  double brake_torque = 0.0;           // N·m, the target (load × full-load torque of the engine map)
  double friction_torque = 0.0;        // N·m, fmep V_d / 4π of the engine map
  double peak_pressure = 0.0;          // Pa
  std::vector<double> crank_angle;     // rad, ζ of cylinder 1
  std::vector<double> pressure;        // Pa, cylinder 1
  std::vector<double> gas_torque;      // N·m, all cylinders, eq (4.17)
  std::vector<double> inertia_torque;  // N·m, all cylinders, eq (4.18)
  std::vector<double> torque;          // N·m, gas + inertia
};

/// Cylinder pressure of one cylinder over one cycle (samples from ζ = −360°) for heat Q (J).
std::vector<double> cylinder_pressure(const EngineExcitationParams& p, double heat_per_cycle);

/// The engine torque at speed `speed` (rad/s) delivering `load` × the full-load brake torque of
/// `engine` (load in [0, 1]; the friction torque of the map is added to get the indicated target).
/// @throws InputError for bad params, speed outside the map's [idle, max] or load outside [0, 1].
EngineTorque engine_torque(const EngineExcitationParams& p, const EngineModel& engine,
                           const EngineParams& engine_params, double speed, double load);

/// The same for a given heat release per cylinder and cycle (no engine map): used by tests.
EngineTorque engine_torque_for_heat(const EngineExcitationParams& p, double speed, double heat_per_cycle);

}  // namespace hhv::vibration
