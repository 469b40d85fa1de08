// The torsional network of vibration/network.hpp in the time domain, with friction elements
// (thesis eq 5.1–5.7 for the reduced PHHV model, eq 6.1–6.8 for the gear-shift model).
//
// Every node of the network is its own degree of freedom (vibration::assemble with every clutch
// open), so the spring-dampers, their ratios and inertias are exactly the ones modal analysis uses:
// simulation and `hhv modal` cannot disagree about the plant. State: node speeds ω (each in its own
// coordinate) and shaft twists δ = g_a θ_a + g_b θ_b (δ̇ = g_a ω_a + g_b ω_b), so the state needs no
// angles and does not depend on which clutches are stuck.
//
// A friction element joins two nodes (a clutch; a synchronizer, across the selected gear ratio r)
// or a node and the ground (the engine's friction, the tyres' rolling resistance). Slipping, it
// transmits its kinetic capacity T_cap in the direction of the slip speed Δω = ω_a − r ω_b
// (eq 2.18: T = μ F_n r N sgn Δω): a gives −T, b receives +r T (the synchronizer's T_s on the input
// shaft and −T_s i_g on the gears, eq 6.3–6.4). Stuck, it is a constraint ω_a = r ω_b (ω_a = 0 to
// ground) whose torque λ follows from the equations of motion: with J diagonal, forces F and the
// stuck rows G (G ω = 0),
//     J ω̇ = F + Gᵀλ,   (G J⁻¹ Gᵀ) λ = −G J⁻¹ F,
// and the transmitted torque is −λ. A stuck element breaks away when |λ| exceeds its static
// capacity; a slipping one locks when Δω crosses zero and the torque it would then carry is within
// its static capacity, else it slips on in the other direction. Both are events of the hybrid
// system (hybrid_system.hpp); between events the equations are smooth, with no regularized sign.
#pragma once

#include <Eigen/Dense>
#include <span>
#include <string>
#include <vector>

#include "vibration/network.hpp"

namespace hhv::transient {

/// A friction element between nodes a and b (b = kGround for a node's friction to the ground).
struct FrictionElement {
  static constexpr int kGround = -1;
  std::string name;
  int a = 0;
  int b = kGround;
  double static_ratio = 1.0;  ///< static capacity / kinetic capacity (≥ 1)
  double ratio = 1.0;         ///< ω_a / ω_b when stuck
  bool gearbox_ratio = false; ///< ratio follows the selected gear (a synchronizer)
};

/// What the element is doing between events.
enum class Contact { kSlipping, kStuck };

/// Torques and powers of one evaluation (sized by Driveline; reused, no allocation per call).
struct DrivelineForces {
  std::vector<double> transmitted;  ///< N·m per friction element, torque b receives from a
  std::vector<double> slip;         ///< rad/s per friction element, Δω = ω_a − ω_b
  double damping_power = 0.0;       ///< W ≥ 0, Σ c δ̇²
  double input_power = 0.0;         ///< W, Σ node torque × node speed
  std::vector<double> friction_power;  ///< W ≥ 0 per element, T_cap |Δω| while slipping
};

class Driveline {
 public:
  /// The network in its current gear; its clutches (in file order) and then `ground_frictions`
  /// (node names) become the friction elements. @throws InputError for unknown nodes.
  Driveline(const vibration::Network& network, const std::vector<std::string>& ground_frictions,
            double static_ratio = 1.0);

  int nodes() const { return static_cast<int>(inertia_.size()); }
  int shafts() const { return static_cast<int>(shafts_.size()); }
  int frictions() const { return static_cast<int>(frictions_.size()); }
  /// States: ω[0..nodes), δ[nodes..nodes+shafts).
  int state_size() const { return nodes() + shafts(); }
  int node(const std::string& name) const;      ///< @throws InputError
  int friction(const std::string& name) const;  ///< @throws InputError
  const std::string& node_name(int i) const { return node_names_[i]; }
  const std::string& shaft_name(int e) const { return shafts_[e].name; }
  const FrictionElement& friction_element(int f) const { return frictions_[f]; }
  double inertia(int node) const { return inertia_[node]; }
  const vibration::Network& network() const { return network_; }

  Contact contact(int f) const { return contact_[f]; }
  /// +1 or −1 while slipping (the sign of Δω it slips with), 0 while stuck or never slipped.
  int slip_direction(int f) const { return direction_[f]; }
  /// Sets a contact state (scenarios start with clutches stuck or slipping; tests).
  void set_contact(int f, Contact c, int direction = 0);
  /// Selects the AMT gear: the shafts and synchronizers across the gearbox take its ratio. A stuck
  /// synchronizer must be released first. @throws InputError for a gear out of range.
  void set_gear(int gear);
  int gear() const { return network_.gear; }

  /// ẏ of the mechanical block and the forces, for node torques T (N·m, node coordinates) and
  /// kinetic capacities T_cap ≥ 0 (N·m) per friction element.
  void evaluate(std::span<const double> state, std::span<const double> node_torque,
                std::span<const double> capacity, std::span<double> state_dot, DrivelineForces& forces) const;
  DrivelineForces make_forces() const;

  /// Event function of element f: Δω while slipping (crossing towards −direction), static capacity
  /// − |transmitted| while stuck (falling through 0); a constant 1 while it cannot change.
  double event_function(int f, const DrivelineForces& forces, std::span<const double> capacity) const;
  int event_direction(int f) const;

  /// Re-decides the contact of every element at an event time: a slipping element whose slip speed
  /// is zero (its event fired, or |Δω| ≤ `slip_tolerance`) locks if the torque it must then carry is
  /// within its static capacity, and slips in the direction of that torque otherwise; a stuck
  /// element whose torque exceeds its static capacity (or whose event fired) breaks away. Locking
  /// makes the two speeds exactly equal (momentum kept). `fired` (empty, or one flag per element)
  /// marks the elements whose event function just crossed zero. Returns the changes
  /// ("engine_clutch locks"), for the event log.
  std::vector<std::string> settle(std::span<double> state, std::span<const double> node_torque,
                                  std::span<const double> capacity, std::span<const int> fired = {},
                                  double slip_tolerance = 1e-6);

  double kinetic_energy(std::span<const double> state) const;  ///< J, ½ Σ J ω²
  double spring_energy(std::span<const double> state) const;   ///< J, ½ Σ k δ²

 private:
  struct Shaft {
    std::string name;
    int a = -1, b = -1;  // node indices, −1 = ground
    double ga = 0.0, gb = 0.0, stiffness = 0.0, damping = 0.0;
  };
  void assemble_shafts();
  void solve_constraints(std::span<const double> force, std::span<double> lambda) const;
  double slip_speed(int f, std::span<const double> state) const;

  vibration::Network network_;
  std::vector<std::string> node_names_;
  std::vector<double> inertia_;
  std::vector<Shaft> shafts_;
  std::vector<FrictionElement> frictions_;
  std::vector<Contact> contact_;
  std::vector<int> direction_;
  std::vector<int> stuck_;  // indices of stuck elements, in element order
};

}  // namespace hhv::transient
