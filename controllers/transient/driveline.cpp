#include "controllers/transient/driveline.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::transient {

namespace {

constexpr int kMaxStuck = 8;  // constraints solved on the stack; networks here have ≤ 4 elements
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStuck, kMaxStuck>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStuck, 1>;

int sign(double x) { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }

}  // namespace

Driveline::Driveline(const vibration::Network& network, const std::vector<std::string>& ground_frictions,
                     double static_ratio)
    : network_(network) {
  HHV_THROW_UNLESS(static_ratio >= 1.0, format_printf("static_ratio = %g must be >= 1 (static friction ≥ kinetic)", static_ratio));
  assemble_shafts();
  for (const auto& c : network.clutches) {
    const double r = c.gearbox_ratio ? network.gear_ratios.at(network.gear - 1) : c.ratio;
    frictions_.push_back({c.name, node(c.from), node(c.to), static_ratio, r, c.gearbox_ratio});
  }
  for (const auto& n : ground_frictions)
    frictions_.push_back({n + "_friction", node(n), FrictionElement::kGround, static_ratio, 1.0, false});
  HHV_THROW_UNLESS(frictions() <= kMaxStuck, format_printf("%d friction elements: at most %d", frictions(), kMaxStuck));
  contact_.assign(frictions(), Contact::kSlipping);
  direction_.assign(frictions(), 0);
}

// Every node its own DOF with scale 1 (every clutch open, no rigid connection), in the current gear.
void Driveline::assemble_shafts() {
  vibration::Network open = network_;
  for (auto& c : open.clutches) c.engaged = false;
  const vibration::System sys = vibration::assemble(open);
  node_names_.clear();
  inertia_.clear();
  shafts_.clear();
  for (int d = 0; d < sys.size(); ++d) {
    HHV_THROW_UNLESS(sys.members[d].size() == 1, "network '" + network_.name + "': node group '" + sys.dof_names[d] +
                                                     "' is rigid; give it as one inertia for the time domain");
    node_names_.push_back(sys.members[d][0]);
    inertia_.push_back(sys.J(d, d));
  }
  for (const auto& e : sys.elements) shafts_.push_back({e.name, e.a, e.b, e.ga, e.gb, e.stiffness, e.damping});
}

void Driveline::set_gear(int gear) {
  for (int f = 0; f < frictions(); ++f)
    HHV_THROW_UNLESS(!(frictions_[f].gearbox_ratio && contact_[f] == Contact::kStuck),
                     "set_gear: synchronizer '" + frictions_[f].name + "' is engaged; release it first");
  vibration::set_gear(network_, gear);
  assemble_shafts();
  for (auto& e : frictions_)
    if (e.gearbox_ratio) e.ratio = network_.gear_ratios.at(gear - 1);
}

int Driveline::node(const std::string& name) const {
  for (int i = 0; i < nodes(); ++i)
    if (node_names_[i] == name) return i;
  throw InputError("network '" + network_.name + "': no node '" + name + "'");
}

int Driveline::friction(const std::string& name) const {
  for (int f = 0; f < frictions(); ++f)
    if (frictions_[f].name == name) return f;
  throw InputError("network '" + network_.name + "': no friction element '" + name + "'");
}

void Driveline::set_contact(int f, Contact c, int direction) {
  contact_[f] = c;
  direction_[f] = c == Contact::kStuck ? 0 : direction;
  stuck_.clear();
  for (int g = 0; g < frictions(); ++g)
    if (contact_[g] == Contact::kStuck) stuck_.push_back(g);
}

DrivelineForces Driveline::make_forces() const {
  DrivelineForces f;
  f.transmitted.assign(frictions(), 0.0);
  f.slip.assign(frictions(), 0.0);
  f.friction_power.assign(frictions(), 0.0);
  return f;
}

double Driveline::slip_speed(int f, std::span<const double> state) const {
  const auto& e = frictions_[f];
  return state[e.a] - (e.b == FrictionElement::kGround ? 0.0 : e.ratio * state[e.b]);
}

void Driveline::solve_constraints(std::span<const double> force, std::span<double> lambda) const {
  const int m = static_cast<int>(stuck_.size());
  if (m == 0) return;
  SmallMatrix M = SmallMatrix::Zero(m, m);
  SmallVector rhs(m);
  // Row i of G: +1 at a, −r at b. (G J⁻¹ Gᵀ)_ij = Σ_n G_in G_jn / J_n.
  auto g = [&](int row, int n) {
    const auto& e = frictions_[stuck_[row]];
    return (n == e.a ? 1.0 : 0.0) - (n == e.b ? e.ratio : 0.0);
  };
  for (int i = 0; i < m; ++i) {
    const auto& ei = frictions_[stuck_[i]];
    double r = force[ei.a] / inertia_[ei.a];
    if (ei.b != FrictionElement::kGround) r -= ei.ratio * force[ei.b] / inertia_[ei.b];
    rhs(i) = -r;
    for (int j = 0; j < m; ++j) {
      double s = 0.0;
      for (int n : {ei.a, ei.b})
        if (n != FrictionElement::kGround) s += g(i, n) * g(j, n) / inertia_[n];
      M(i, j) = s;
    }
  }
  const SmallVector l = M.ldlt().solve(rhs);
  for (int i = 0; i < m; ++i) lambda[i] = l(i);
}

void Driveline::evaluate(std::span<const double> state, std::span<const double> node_torque,
                         std::span<const double> capacity, std::span<double> state_dot,
                         DrivelineForces& forces) const {
  const int n = nodes();
  double force[64];
  HHV_ASSERT(n <= 64);
  forces.damping_power = 0.0;
  forces.input_power = 0.0;
  for (int i = 0; i < n; ++i) {
    force[i] = node_torque[i];
    forces.input_power += node_torque[i] * state[i];
  }
  for (int s = 0; s < shafts(); ++s) {
    const auto& e = shafts_[s];
    double rate = 0.0;
    if (e.a >= 0) rate += e.ga * state[e.a];
    if (e.b >= 0) rate += e.gb * state[e.b];
    state_dot[n + s] = rate;
    const double torque = e.stiffness * state[n + s] + e.damping * rate;
    forces.damping_power += e.damping * rate * rate;
    if (e.a >= 0) force[e.a] -= e.ga * torque;
    if (e.b >= 0) force[e.b] -= e.gb * torque;
  }
  for (int f = 0; f < frictions(); ++f) {
    const auto& e = frictions_[f];
    forces.slip[f] = slip_speed(f, state);
    forces.friction_power[f] = 0.0;
    if (contact_[f] == Contact::kStuck) continue;
    const double t = capacity[f] * direction_[f];
    forces.transmitted[f] = t;
    forces.friction_power[f] = t * forces.slip[f];
    force[e.a] -= t;
    if (e.b != FrictionElement::kGround) force[e.b] += e.ratio * t;
  }
  double lambda[kMaxStuck];
  solve_constraints({force, static_cast<std::size_t>(n)}, lambda);
  for (std::size_t i = 0; i < stuck_.size(); ++i) {
    const auto& e = frictions_[stuck_[i]];
    forces.transmitted[stuck_[i]] = -lambda[i];
    force[e.a] += lambda[i];
    if (e.b != FrictionElement::kGround) force[e.b] -= e.ratio * lambda[i];
  }
  for (int i = 0; i < n; ++i) state_dot[i] = force[i] / inertia_[i];
}

double Driveline::event_function(int f, const DrivelineForces& forces, std::span<const double> capacity) const {
  if (contact_[f] == Contact::kStuck) return frictions_[f].static_ratio * capacity[f] - std::abs(forces.transmitted[f]);
  if (direction_[f] == 0) return 1.0;
  return forces.slip[f];
}

int Driveline::event_direction(int f) const {
  if (contact_[f] == Contact::kStuck) return -1;
  return -direction_[f];
}

std::vector<std::string> Driveline::settle(std::span<double> state, std::span<const double> node_torque,
                                           std::span<const double> capacity, std::span<const int> fired_events,
                                           double slip_tolerance) {
  std::vector<int> fired(frictions(), 0);
  for (std::size_t f = 0; f < fired_events.size() && f < fired.size(); ++f) fired[f] = fired_events[f] != 0;
  std::vector<int> broke(frictions(), 0);
  std::vector<std::string> changes;
  std::vector<double> dot(state_size());
  DrivelineForces forces = make_forces();
  // Each pass changes at most one element, then re-evaluates; a change of one can change another.
  for (int pass = 0; pass <= 2 * frictions(); ++pass) {
    bool changed = false;
    for (int f = 0; f < frictions() && !changed; ++f) {
      const auto& e = frictions_[f];
      const double cap = frictions_[f].static_ratio * capacity[f];
      if (contact_[f] == Contact::kStuck) {
        evaluate(state, node_torque, capacity, dot, forces);
        if (fired[f] || std::abs(forces.transmitted[f]) > cap) {
          fired[f] = 0;
          set_contact(f, Contact::kSlipping, sign(forces.transmitted[f]));
          broke[f] = 1;  // it slips until its slip speed crosses zero, not back at once
          changes.push_back(e.name + " breaks away");
          changed = true;
        }
        continue;
      }
      const double slip = slip_speed(f, state);
      if (broke[f]) continue;
      if (!fired[f] && std::abs(slip) > slip_tolerance) {
        if (direction_[f] != sign(slip)) {
          direction_[f] = sign(slip);
          changed = true;
        }
        continue;
      }
      fired[f] = 0;
      if (capacity[f] <= 0.0) continue;  // an open clutch at equal speeds transmits nothing
      const std::vector<double> saved(state.begin(), state.end());
      // Lock: ω_a = r ω_b by the impulse P that a gives b (a loses P/J_a, b gains r P/J_b).
      if (e.b == FrictionElement::kGround) {
        state[e.a] = 0.0;
      } else {
        const double p = slip / (1.0 / inertia_[e.a] + e.ratio * e.ratio / inertia_[e.b]);
        state[e.a] -= p / inertia_[e.a];
        state[e.b] += e.ratio * p / inertia_[e.b];
      }
      const int old_direction = direction_[f];
      set_contact(f, Contact::kStuck);
      evaluate(state, node_torque, capacity, dot, forces);
      if (std::abs(forces.transmitted[f]) <= cap) {
        changes.push_back(e.name + " locks");
        changed = true;
        continue;
      }
      const int direction = sign(forces.transmitted[f]);
      std::copy(saved.begin(), saved.end(), state.begin());
      set_contact(f, Contact::kSlipping, direction);
      if (direction != old_direction) {
        changes.push_back(e.name + (old_direction == 0 ? " starts slipping" : " slips back"));
        changed = true;
      }
    }
    if (!changed) return changes;
  }
  return changes;
}

double Driveline::kinetic_energy(std::span<const double> state) const {
  double e = 0.0;
  for (int i = 0; i < nodes(); ++i) e += 0.5 * inertia_[i] * state[i] * state[i];
  return e;
}

double Driveline::spring_energy(std::span<const double> state) const {
  double e = 0.0;
  for (int s = 0; s < shafts(); ++s) e += 0.5 * shafts_[s].stiffness * state[nodes() + s] * state[nodes() + s];
  return e;
}

}  // namespace hhv::transient
