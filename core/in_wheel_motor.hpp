// In-wheel electric motor (IEM) of the thesis's IEV (§7.5.2, Table 7.2): a Protean Pd18-class
// direct-drive outer-rotor permanent-magnet machine with its inverter, 1250 N·m / 80 kW peak,
// 650 N·m / 60 kW continuous, 1600 rpm, 36 kg. No measured map of it is public (PROVENANCE.md §3:
// none found), so its loss map is derived from the loss mechanisms of such a machine:
//
//   P_loss(ω, T) = k_cu·T²              copper (I²R): current ∝ torque below base speed
//                + k_inv·|T|            inverter conduction (V_CE0·I) and switching (∝ V_bus·I·f_sw
//                                       at fixed bus voltage and switching frequency): both ∝ I ∝ T
//                + k_h·ω                iron, hysteresis (∝ f)
//                + k_e·ω²               iron, eddy currents (∝ f²)
//                + T_f·ω                bearing and seal friction (windage of a 1600 rpm wheel is small)
//
// Coefficients and why (the TOML keys of [iem] hold the physical quantities, not the k's):
//  - k_cu = Q_cont / T_cont²: the continuous torque at standstill is what the cooling can reject
//    continuously, Q_cont = 6.5 kW (iem.heat_rejection_continuous_kW; ≈ 11 % of the 60 kW continuous
//    rating, the loss of a ≈ 90 %-efficient liquid-cooled machine at its continuous point);
//    k_cu = 6500 / 650² = 0.0154 W/(N·m)² — 24 kW at the 1250 N·m peak, a short-time rating.
//    A direct-drive machine needs this torque from copper at wheel speed: this term is what makes
//    the IEM poor at low speed and high torque (§7.5.4: "IEM has lower efficiency than CEM,
//    especially in low speed area").
//  - k_inv = 2.5 W/(N·m) (iem.inverter_loss_W_per_Nm): 1.6 kW at 650 N·m, 2.7 % of the 60 kW
//    continuous point, an IGBT inverter of 97–98 % efficiency at rated load.
//  - iron loss at the top speed 1600 rpm: 0.75 kW hysteresis (iem.iron_hysteresis_loss_kW) and
//    0.68 kW eddy (iem.iron_eddy_loss_kW): an outer rotor with many poles (Pd18: 32 pole pairs →
//    ≈ 850 Hz at 1600 rpm) has high electrical frequency at wheel speed; ≈ 1.4 kW = 1.8 % of the
//    80 kW peak, comparable with the copper and inverter losses at the peak-efficiency point.
//  - T_f = 1 N·m (iem.friction_torque_Nm): the motor's own bearing and seal drag.
// With these the best efficiency is 0.931 at the top speed and 325 N·m (tests/core/in_wheel_motor_test.cpp),
// the upper end of the 91–93 % Protean publishes for the Pd18; 200 rpm / 600 N·m gives 0.64, where
// the CEV's central motor (PM100 scaled to 147 kW, through 3.95) runs at 0.87 for the same wheel.
// Field weakening above the corner speed (more current per torque) is not modelled.
//
// Limits: T_max(ω) = min(T_peak, P_peak/|ω|) both motoring and generating (the same inverter
// current limit), up to speed_max; the corner speed is P_peak/T_peak = 64 rad/s (611 rpm).
#pragma once

#include "core/electric_machine.hpp"
#include "core/units.hpp"

namespace hhv {

/// Table 7.2 plus the loss model's physical quantities. TOML section [iem]; SI inside.
struct InWheelMotorParams {
  double torque_max = 1250.0;                                // iem.torque_max_Nm — Table 7.2
  double power_max = 80e3;                                   // iem.power_max_kW (W inside) — Table 7.2
  double torque_continuous = 650.0;                          // iem.torque_continuous_Nm — Table 7.2
  double power_continuous = 60e3;                            // iem.power_continuous_kW (W inside) — Table 7.2
  double speed_max = 1600.0 * units::kRpmToRadPerS;          // iem.speed_max_rpm (rad/s inside) — Table 7.2
  double mass = 36.0;                                        // iem.mass_kg — Table 7.2
  double heat_rejection_continuous = 6.5e3;                  // iem.heat_rejection_continuous_kW (W inside): sets k_cu
  double inverter_loss_per_torque = 2.5;                     // iem.inverter_loss_W_per_Nm: k_inv
  double iron_hysteresis_loss = 0.75e3;                      // iem.iron_hysteresis_loss_kW (W inside) at speed_max
  double iron_eddy_loss = 0.68e3;                            // iem.iron_eddy_loss_kW (W inside) at speed_max
  double friction_torque = 1.0;                              // iem.friction_torque_Nm: T_f
  int grid_speeds = 33;                                      // iem.grid_speeds: map points 0..speed_max
  int grid_torques = 51;                                     // iem.grid_torques: map points 0..torque_max

  /// @throws ParameterError naming the key, its value and the rule (e.g. continuous ≤ peak).
  void validate() const;
  bool operator==(const InWheelMotorParams&) const = default;

  /// W, the loss model of the header comment at (|ω|, |T|) (exact; the map interpolates it).
  double loss(double omega, double torque) const noexcept;
  /// W/(N·m)², Q_cont / T_cont².
  double copper_coefficient() const noexcept { return heat_rejection_continuous / (torque_continuous * torque_continuous); }
};

/// The derived map: speed 0..speed_max × torque 0..torque_max, loss_power_W from loss() at every
/// point, efficiency Tω/(Tω + P_loss) (at T = 0 or ω = 0, where it is undefined, the neighbouring
/// cell's value, flagged placeholder), limits min(T_max, P_max/ω) in both quadrants.
/// @throws InputError if p.validate() fails.
ElectricMachineData in_wheel_motor_data(const InWheelMotorParams& p);

}  // namespace hhv
