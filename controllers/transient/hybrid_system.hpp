// A hybrid system integrated by SUNDIALS CVODE with its root finding: continuous states between
// events, discrete state (clutch stuck or slipping, controller phase) changed at events.
//
// The model supplies derivatives, a fixed number of event functions g_i(t, y) whose zero crossings
// are events (an inactive one returns a constant), and what happens at an event: its discrete
// state changes and it may reset continuous states (a clutch locking merges two speeds). After
// every event the integrator restarts CVODE from the event time (CVodeReInit), so no step ever
// straddles a change of the equations. Output is dense: CVODE's interpolant at every sample time.
// Integrals that nothing depends on (energies, fuel) are quadratures (CVODES): they are integrated
// along, under the same error control, but stay out of the Newton system, whose dense LU is the
// integrator's main cost.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace hhv::transient {

/// One recorded signal (name and unit, as HDF5 /series writes them).
struct SignalInfo {
  std::string name;
  std::string unit;
};

/// What the integrator needs of a model. Called from one thread; no allocation in derivatives().
class HybridSystem {
 public:
  virtual ~HybridSystem() = default;
  /// Number of continuous states.
  virtual int size() const = 0;
  /// Number of quadratures q̇ = h(t, y) (integrals nothing depends on).
  virtual int quadrature_count() const { return 0; }
  virtual void quadratures(double, std::span<const double>, std::span<double>) {}
  /// ẏ = f(t, y) in the current discrete state.
  virtual void derivatives(double t, std::span<const double> y, std::span<double> ydot) = 0;
  /// Number of event functions (fixed for the whole run).
  virtual int event_count() const = 0;
  /// g_i(t, y); an event is a zero crossing of g_i in the direction event_direction(i) gives.
  virtual void event_functions(double t, std::span<const double> y, std::span<double> g) = 0;
  /// +1: only rising crossings, −1: only falling, 0: both. Read after every event.
  virtual int event_direction(int i) const = 0;
  /// Event i (those with found[i] != 0) happened at t: change the discrete state, possibly reset y.
  /// Returns false to end the run (the scenario is over or cannot continue).
  virtual bool handle_events(double t, std::span<double> y, std::span<const int> found) = 0;
  /// Called at the start and after every event, with the states the run continues from: settle the
  /// discrete state that depends on them (e.g. whether a clutch at equal speeds sticks).
  virtual void settle(double t, std::span<double> y) = 0;
  /// After handle_events() and settle(): true if the event changed no more than the value of the
  /// right-hand side (a sampled controller input; no contact, gear or phase change), so that the
  /// Newton matrix's Jacobian from before it serves after the restart too.
  virtual bool last_event_kept_jacobian() const { return false; }
  /// The recorded signals and their values at (t, y).
  virtual std::vector<SignalInfo> signals() const = 0;
  virtual void sample(double t, std::span<const double> y, std::span<const double> q, std::span<double> values) = 0;
};

/// Integration options. Tolerances are CVODE's (relative, and absolute per state from the model's
/// scale if given).
struct IntegratorOptions {
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;    ///< used for every state without its own value
  double quadrature_absolute_tolerance = 1e-6;  ///< for every quadrature (J, kg: their own units)
  std::vector<double> absolute_tolerances;  ///< per state, optional (size() entries)
  double output_rate = 1000.0;         ///< Hz, dense output samples (the thesis's plots need ≥ 1 kHz)
  double max_step = 0.0;               ///< s, 0 = CVODE's choice
  /// BDF order limit, 1–5. BDF orders above 2 are not A-stable: near the imaginary axis (the lightly
  /// damped driveline modes) orders 4–5 need more steps than 3 (the default scenario: 13.7 k steps
  /// at order 5, 8.6 k at 3).
  int max_order = 3;
  /// The Newton matrix's Jacobian by grouped difference quotients (columns with no common nonzero
  /// row perturbed together; the nonzeros from CVODE's full difference quotients since the last
  /// restart): 6–9 right-hand sides instead of n + 1. Off by default: a nonzero that the full
  /// quotients have not shown yet is missed, which changes the Newton iterates, and with them a
  /// run's grazing events (the mode switch's HPM break-away at the start: 4.36 s instead of 0.125 s).
  bool grouped_jacobian = false;
  long max_steps_between_outputs = 100000;
  int max_events = 100000;             ///< a run with more is reported as chattering
  void validate() const;
};

/// One event as the run log records it.
struct EventRecord {
  double time = 0.0;  ///< s
  std::string what;
};

/// Integrator statistics (for benchmarks and reports).
struct IntegratorStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long linear_setups = 0;        ///< Jacobian updates and LU factorizations of the Newton matrix
  long jacobian_rhs_evaluations = 0;  ///< right-hand sides spent on difference-quotient Jacobians
  long root_evaluations = 0;     ///< event-function evaluations
  long restarts = 0;             ///< CVodeReInit calls (events that change the equations)
  int events = 0;
};

/// The trajectory: sample times, one row of signal values per sample, and the events.
struct Trajectory {
  std::vector<SignalInfo> signals;
  std::vector<double> time;           ///< s
  std::vector<double> values;         ///< row-major: time.size() × signals.size()
  std::vector<double> final_state;
  std::vector<double> final_quadratures;
  double end_time = 0.0;              ///< s, where the run ended (t_end or a model's stop)
  IntegratorStats stats;

  int signal_index(const std::string& name) const;  ///< @throws std::out_of_range
  double at(std::size_t sample, int signal) const { return values[sample * signals.size() + signal]; }
  std::vector<double> column(const std::string& name) const;
};

/// Integrates `system` from (t0, y0) to t_end. Events: the model's handle_events() is called at each
/// zero crossing located by CVODE. @throws std::runtime_error if CVODE fails (with its message), or
/// if more than options.max_events events occur (chattering).
Trajectory integrate(HybridSystem& system, std::vector<double> y0, double t0, double t_end,
                     const IntegratorOptions& options = {});

}  // namespace hhv::transient
