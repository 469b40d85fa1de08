// A driveline alone as a hybrid system: node torques and friction capacities are given functions of
// time and state (a test rig, a free response, a clutch engagement at constant torque). Besides the
// driveline's states it integrates the energy terms, so a run's balance
//     ∫ input power = Δ(kinetic + spring energy) + damping losses + Σ friction work
// is checked from independent quantities: the energies from the final state, the losses from their
// own integrals.
#pragma once

#include <functional>

#include "controllers/transient/driveline.hpp"
#include "controllers/transient/hybrid_system.hpp"

namespace hhv::transient {

/// Node torques (N·m) and kinetic friction capacities (N·m) at (t, driveline state).
using DrivelineLoads = std::function<void(double t, std::span<const double> state, std::span<double> node_torque,
                                          std::span<double> capacity)>;

class NetworkSimulation final : public HybridSystem {
 public:
  NetworkSimulation(Driveline driveline, DrivelineLoads loads);

  const Driveline& driveline() const { return driveline_; }
  Driveline& driveline() { return driveline_; }
  /// The quadratures: input work, damping work, then one friction work per element (J).
  enum Energy { kInputWork, kDampingWork, kFrictionWork0 };
  /// Initial state: the given driveline state.
  std::vector<double> initial_state(std::span<const double> driveline_state) const;

  int size() const override { return driveline_.state_size(); }
  void derivatives(double t, std::span<const double> y, std::span<double> ydot) override;
  int quadrature_count() const override { return 2 + driveline_.frictions(); }
  void quadratures(double t, std::span<const double> y, std::span<double> qdot) override;
  int event_count() const override { return driveline_.frictions(); }
  void event_functions(double t, std::span<const double> y, std::span<double> g) override;
  int event_direction(int i) const override { return driveline_.event_direction(i); }
  bool handle_events(double t, std::span<double> y, std::span<const int> found) override;
  void settle(double t, std::span<double> y) override;
  std::vector<SignalInfo> signals() const override;
  void sample(double t, std::span<const double> y, std::span<const double> q, std::span<double> values) override;

  /// Events as they happened: time and what changed ("clutch locks").
  const std::vector<EventRecord>& events() const { return events_; }

 private:
  void load(double t, std::span<const double> y);

  Driveline driveline_;
  DrivelineLoads loads_;
  DrivelineForces forces_;
  std::vector<double> torque_, capacity_, dot_;
  std::vector<EventRecord> events_;
  std::vector<int> fired_;  // the elements whose event fired, until settle() decides them
};

}  // namespace hhv::transient
