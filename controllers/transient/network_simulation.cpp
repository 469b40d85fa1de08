#include "controllers/transient/network_simulation.hpp"

#include <algorithm>

namespace hhv::transient {

NetworkSimulation::NetworkSimulation(Driveline driveline, DrivelineLoads loads)
    : driveline_(std::move(driveline)),
      loads_(std::move(loads)),
      forces_(driveline_.make_forces()),
      torque_(driveline_.nodes()),
      capacity_(driveline_.frictions()),
      dot_(driveline_.state_size()) {}

std::vector<double> NetworkSimulation::initial_state(std::span<const double> driveline_state) const {
  return {driveline_state.begin(), driveline_state.end()};
}

void NetworkSimulation::load(double t, std::span<const double> y) {
  const auto mech = y.first(driveline_.state_size());
  std::fill(torque_.begin(), torque_.end(), 0.0);
  std::fill(capacity_.begin(), capacity_.end(), 0.0);
  loads_(t, mech, torque_, capacity_);
}

void NetworkSimulation::derivatives(double t, std::span<const double> y, std::span<double> ydot) {
  load(t, y);
  const int m = driveline_.state_size();
  driveline_.evaluate(y.first(m), torque_, capacity_, ydot.first(m), forces_);
}

void NetworkSimulation::quadratures(double t, std::span<const double> y, std::span<double> qdot) {
  load(t, y);
  driveline_.evaluate(y, torque_, capacity_, dot_, forces_);
  qdot[kInputWork] = forces_.input_power;
  qdot[kDampingWork] = forces_.damping_power;
  for (int f = 0; f < driveline_.frictions(); ++f) qdot[kFrictionWork0 + f] = forces_.friction_power[f];
}

void NetworkSimulation::event_functions(double t, std::span<const double> y, std::span<double> g) {
  load(t, y);
  const int m = driveline_.state_size();
  driveline_.evaluate(y.first(m), torque_, capacity_, dot_, forces_);
  for (int f = 0; f < driveline_.frictions(); ++f) g[f] = driveline_.event_function(f, forces_, capacity_);
}

bool NetworkSimulation::handle_events(double, std::span<double>, std::span<const int> found) {
  fired_.assign(found.begin(), found.end());
  return true;
}

void NetworkSimulation::settle(double t, std::span<double> y) {
  load(t, y);
  for (auto& what : driveline_.settle(y.first(driveline_.state_size()), torque_, capacity_, fired_))
    events_.push_back({t, std::move(what)});
  fired_.clear();
}

std::vector<SignalInfo> NetworkSimulation::signals() const {
  std::vector<SignalInfo> s;
  for (int i = 0; i < driveline_.nodes(); ++i) s.push_back({"speed_" + driveline_.node_name(i), "rad/s"});
  for (int e = 0; e < driveline_.shafts(); ++e) s.push_back({"twist_" + driveline_.shaft_name(e), "rad"});
  for (int f = 0; f < driveline_.frictions(); ++f)
    s.push_back({"torque_" + driveline_.friction_element(f).name, "N*m"});
  return s;
}

void NetworkSimulation::sample(double t, std::span<const double> y, std::span<const double>, std::span<double> values) {
  load(t, y);
  const int m = driveline_.state_size();
  driveline_.evaluate(y.first(m), torque_, capacity_, dot_, forces_);
  std::copy(y.begin(), y.begin() + m, values.begin());
  std::copy(forces_.transmitted.begin(), forces_.transmitted.end(), values.begin() + m);
}

}  // namespace hhv::transient
