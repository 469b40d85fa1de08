// Braking geometry of the truck: axle loads while braking and the ideal front/rear distribution
// (thesis §3.3.2, eq (3.7)–(3.11), Fig. 3.3). The regenerative-braking *strategy* built on these
// (OA/AB/BC segments, eq 3.12–3.15) is core/regen_braking.hpp.
//
//   F_zf = G (L_b + z H_g) / L,   F_zr = G (L_a − z H_g) / L                    (3.8)
//   z    = braking intensity, dV/dt = z g                                      (3.9)
//   I curve (front and rear lock together, z = φ):
//   F_bf = φ G (L_b + φ H_g) / L,  F_br = φ G (L_a − φ H_g) / L                (3.10)
//   eliminating φ:  F_br = ½[ G/H_g √(L_b² + 4 H_g L F_bf / G) − (G L_b/H_g + 2 F_bf) ]   (3.11)
//   rear-lock line at adhesion φ (eq 3.7–3.8 with F_b = F_bf + F_br = z G):
//   F_br,max(z) = φ G (L_a − z H_g) / L
//   β line: fixed mechanical front share, F_bf = β F_b,mech.
//
// The thesis gives L = 4.06 m (Table 2.1) but not L_a, L_b, H_g or β. They depend on the load, so
// the TOML section [braking] lists them at a few masses (the presets: no load 3300 kg, half load
// 7000 kg, full load 10700 kg) and braking_geometry() interpolates linearly in mass, holding the
// end values outside. The presets' values and their derivation are in data/vehicles/phhv.toml.
#pragma once

#include <vector>

namespace hhv {

/// TOML section [braking]: CG position and brake proportioning at several loads (equal-length lists).
struct BrakingParams {
  std::vector<double> load_points = {3300.0, 7000.0, 10700.0};    // braking.load_points_kg (increasing)
  std::vector<double> cg_to_front_axle = {1.71, 2.50, 2.74};      // braking.cg_to_front_axle_m (L_a)
  std::vector<double> cg_height = {0.80, 1.14, 1.25};             // braking.cg_height_m (H_g)
  std::vector<double> front_brake_share = {0.736, 0.609, 0.571};  // braking.front_brake_share (β)

  /// @throws InputError naming the key and the rule (list lengths, order, 0 < L_a < wheelbase, ...).
  void validate(double wheelbase) const;
  bool operator==(const BrakingParams&) const = default;
};

/// The geometry at one mass: everything eq (3.8)–(3.15) need.
struct BrakingGeometry {
  double mass = 0;       ///< kg
  double weight = 0;     ///< N, G = M g
  double wheelbase = 0;  ///< m, L
  double la = 0;         ///< m, CG to front axle
  double lb = 0;         ///< m, CG to rear axle (L − L_a)
  double hg = 0;         ///< m, CG height
  double beta = 0.5;     ///< front share of the mechanical braking force

  /// N, front and rear axle loads at braking intensity z, eq (3.8).
  double front_axle_load(double z) const { return weight * (lb + z * hg) / wheelbase; }
  double rear_axle_load(double z) const { return weight * (la - z * hg) / wheelbase; }
  /// N, the I curve parametrized by the adhesion φ (= z), eq (3.10).
  double ideal_front_force(double phi) const { return phi * front_axle_load(phi); }
  double ideal_rear_force(double phi) const { return phi * rear_axle_load(phi); }
  /// N, the I curve as F_br(F_bf), eq (3.11).
  double ideal_rear_force_for_front(double front_force) const;
  /// N, largest rear braking force without rear lock at adhesion phi and intensity z (eq 3.7–3.8).
  double rear_lock_force(double phi, double z) const { return phi * rear_axle_load(z); }
  /// Adhesion at which the β line crosses the I curve (synchronous adhesion), (β L − L_b)/H_g.
  double synchronous_adhesion() const { return (beta * wheelbase - lb) / hg; }
};

/// The geometry of `params` at `mass` (linear in mass between load points, held outside them).
BrakingGeometry braking_geometry(const BrakingParams& params, double wheelbase, double mass);

}  // namespace hhv
