// Vehicle longitudinal dynamics and the mechanical driveline of the PHHV (thesis §2.2.1).
//
//   δ M a = (T_e i_g i_f η_e + T_h i_h i_f η_h − T_L − T_bm) / R_w            (2.1)
//   T_L   = (M g sin φ + ½ ρ_air A_f C_D V² + M g f_r cos φ) R_w                (2.2)
//   T_cl  = F_c N_c μ_c R_c sgn(ω_c1 − ω_c2)   (slipping engine clutch)         (2.18)
//
// Rotational inertia factor. The thesis does not state its δ; we compute it from the rotating
// inertias instead of a textbook fit (δ = 1 + δ1 + δ2 i_g²), so that it follows gear, clutch states
// and the added HPM:
//   δ = 1 + [J_wheels + (J_o + J_f + J_h i_h²) i_f² + (J_e + J_c + J_i) i_g² i_f²] / (M R_w²),
// with J_e + J_c + J_i counted only while the engine clutch is engaged (the AMT sits in neutral while
// it is open, so its input shaft stands) and J_h only while the HPM clutch is engaged. The inertias are those of
// Table 4.4 (J_o, J_f at driveshaft speed, J_h at HPM speed, J_e, J_c, J_i at engine speed); at 7000 kg this gives δ
// ≈ 1.63 in 1st and 1.06 in 5th gear, in the range textbooks quote for trucks.
//
// Efficiency convention: power flowing from a machine to the wheels loses (1 − η); power flowing
// back (engine braking, HPM pumping) is divided by η, so the machine sees more torque than the
// wheel delivers.
#pragma once

#include <cstddef>
#include <vector>

#include "core/units.hpp"

namespace hhv {

/// Body and tyres: Table 2.1. TOML section [vehicle].
struct VehicleParams {
  double mass = 7000.0;               // vehicle.mass_kg — half load, the design point (§2.3.1)
  double rolling_resistance = 0.018;  // vehicle.rolling_resistance (f_r, Table 2.1)
  double frontal_area = 5.63;         // vehicle.frontal_area_m2 (A_f, Table 2.1)
  double drag_coefficient = 0.7;      // vehicle.drag_coefficient (C_D, Table 2.1)
  double air_density = 1.2255;        // vehicle.air_density_kg_per_m3 (ρ_air, Table 2.1)
  double wheel_radius = 0.439;        // vehicle.wheel_radius_m (R_w, Table 2.1)
  double wheelbase = 4.06;            // vehicle.wheelbase_m (L, Table 2.1)
  // Six wheels with 7.50R16-class tyres, about 6.5 kg·m² each (wheel + tyre ≈ 60 kg at 0.44 m,
  // radius of gyration ≈ 0.75 R): our choice; the thesis gives no wheel inertia.
  double wheels_inertia = 39.0;  // vehicle.wheels_inertia_kgm2
  bool operator==(const VehicleParams&) const = default;
};

/// Gearbox, final drive and the rotating inertias that enter δ. TOML section [driveline].
struct DrivelineParams {
  std::vector<double> gear_ratios{6.62, 4.1, 2.36, 1.53, 1.0, 0.72};  // driveline.gear_ratios (Table 2.1)
  double final_drive_ratio = 4.55;                                    // driveline.final_drive_ratio (i_f, Table 2.1)
  // Mechanical efficiencies (not in the thesis): a manual/AMT gear mesh pair ≈ 0.98, an indirect
  // gear has two meshes plus bearings and churning ≈ 0.96, the direct gear ≈ 0.98; a hypoid final
  // drive ≈ 0.96 (Gillespie, Fundamentals of Vehicle Dynamics, §2; Naunheimer et al., Automotive
  // Transmissions, Table 3.3 ranges). Per gear so that the direct 5th gear is better.
  std::vector<double> gear_efficiencies{0.96, 0.96, 0.96, 0.96, 0.98, 0.96};  // driveline.gear_efficiencies
  double final_drive_efficiency = 0.96;                                       // driveline.final_drive_efficiency
  // Inertias of Table 4.4 (kg·m²).
  double engine_inertia = 0.7927;          // driveline.engine_inertia_kgm2 (J_e, crankshaft + flywheel)
  double clutch_inertia = 0.03;            // driveline.clutch_inertia_kgm2 (J_c)
  double gearbox_input_inertia = 0.03567;  // driveline.gearbox_input_inertia_kgm2 (J_i)
  double driveshaft_inertia = 0.4959;      // driveline.driveshaft_inertia_kgm2 (J_o, AMT output + driveshaft)
  double final_drive_inertia = 0.2203;     // driveline.final_drive_inertia_kgm2 (J_f)
  double hpm_inertia = 0.126;              // driveline.hpm_inertia_kgm2 (J_h)

  std::size_t gear_count() const { return gear_ratios.size(); }
  bool operator==(const DrivelineParams&) const = default;
};

/// Dry engine clutch, eq (2.18). TOML section [clutch]. Values: a 350 mm medium-duty single-plate
/// clutch (two friction faces, organic facing μ ≈ 0.3, mean radius 0.14 m); the clamp force is
/// chosen so the clutch holds ≈ 1.5 × the default engine's 766 N·m peak, the usual design margin.
struct ClutchParams {
  double friction_surfaces = 2;       // clutch.friction_surfaces (N_c)
  double friction_coefficient = 0.3;  // clutch.friction_coefficient (μ_c)
  double mean_radius = 0.14;          // clutch.mean_radius_m (R_c)
  double max_normal_force = 13500.0;  // clutch.max_normal_force_N (F_c at full engagement): 1134 N·m
  bool operator==(const ClutchParams&) const = default;
};

/// Road-load force (N) at speed v (m/s) on slope φ (rad): eq (2.2) divided by R_w.
double road_load_force(const VehicleParams& v, double mass, double speed, double slope = 0.0);

/// kg·m² at wheel speed of the inertias that always turn with the wheels: J_wheels + (J_o + J_f) i_f²
/// (the first group of δ).
double wheel_side_inertia(const VehicleParams& v, const DrivelineParams& d);

/// kg·m² at engine speed of the engine group J_e + J_c + J_i (the group δ counts while the engine clutch
/// is engaged).
inline double engine_group_inertia(const DrivelineParams& d) {
  return d.engine_inertia + d.clutch_inertia + d.gearbox_input_inertia;
}

/// Rotational inertia factor δ (formula in the file comment). `hpm_gear_ratio` is i_h while the
/// HPM clutch is engaged, 0 when it is open or the vehicle has no HPM.
double rotational_inertia_factor(const VehicleParams& v, const DrivelineParams& d, double mass, std::size_t gear,
                                 bool engine_engaged, double hpm_gear_ratio);

/// Wheel torque demand (N·m), eq (2.1)–(2.2): T_w = (δ M a + F_L) R_w, with δ of
/// rotational_inertia_factor() for the gear and clutch states and F_L = road_load_force() at the
/// step's speed (passed in: one per step, shared by the gears and clutch states).
double wheel_torque_demand(const VehicleParams& v, const DrivelineParams& d, double mass, std::size_t gear,
                           bool engine_engaged, double hpm_gear_ratio, double accel, double road_load);

/// Torque that a slipping clutch transmits, eq (2.18): sign follows the slip speed (driving →
/// driven); zero slip transmits no friction torque (the engaged clutch is a rigid link instead).
double clutch_friction_torque(const ClutchParams& c, double normal_force, double slip_speed);

/// Wheel torque delivered by a machine torque through a ratio with efficiency η (see the file's
/// efficiency convention): T·i·η when driving, T·i/η when the wheel drives the machine.
inline double machine_to_wheel_torque(double machine_torque, double ratio, double efficiency) {
  return machine_torque >= 0.0 ? machine_torque * ratio * efficiency : machine_torque * ratio / efficiency;
}

/// The machine torque that produces a given wheel torque (inverse of machine_to_wheel_torque).
inline double wheel_to_machine_torque(double wheel_torque, double ratio, double efficiency) {
  return wheel_torque >= 0.0 ? wheel_torque / (ratio * efficiency) : wheel_torque * efficiency / ratio;
}

}  // namespace hhv
