// The problem interface of the DP engine: the per-step model of thesis eq (3.2), X(n+1) = f(X(n),
// U(n)), and the stage cost L(X(n), U(n)) of eq (3.1), evaluated over a whole slab of
// (state points × control combinations) at once.
//
// A problem is a plain type checked by the DpProblem concept (static polymorphism: no virtual call
// per state-control point). It owns its exogenous per-stage inputs (the cycle's speed and
// acceleration, DPM's W) and indexes them by the step k.
//
//   struct MyProblem {
//     struct StepCache { double wheel_torque; ... };      // per-step invariants
//     std::size_t num_steps() const;
//     const hhv::dp::StateGrid& state_grid() const;
//     const hhv::dp::ControlGrid& control_grid() const;
//     void prepare_step(std::size_t k, StepCache& cache) const;   // once per step, serial
//     void evaluate(std::size_t k, const StepCache& cache, const hhv::dp::SlabView& slab) const;
//     // optional: std::size_t scratch_size(std::size_t slab_states) const;  (doubles per thread)
//     // optional: std::size_t next_state_controls() const;  the next state depends on the first
//     //           j control variables only (e.g. pressure on displacement, not on gear): the
//     //           engine then reads next rows c < M = count(0)···count(j-1) only, uses row c % M
//     //           for combination c, and interpolates J once per M rows instead of per row.
//     // optional: a discrete mode besides the state (dp/solver.hpp: "Modes"):
//     //           std::size_t num_modes() const;                   M >= 1
//     //           std::size_t mode_of_control(std::size_t c) const; the mode combination c enters
//     //           void transition_costs(std::size_t k, const StepCache&, std::span<double> t) const;
//     //             t[a*M + b]: finite cost of entering mode b at step k from mode a
//     // optional: void prepare_forward_step(std::size_t k, StepCache& cache) const;  the forward
//     //           pass's preparation instead of prepare_step: it evaluates off-grid points only
//     //           (slab.on_grid false), so a problem that tabulates a step over the grid nodes
//     //           (python/: the model's table) can skip that table there.
//     // optional: std::vector<std::string> signal_names() const;
//     //           void signals(std::size_t k, const StepCache&, std::span<const double> x,
//     //                        std::size_t control, std::span<double> out) const;
//   };
//
// evaluate() is called concurrently from several threads with the same cache: it must be const
// and thread-safe, must not allocate, and must write, for every control combination c in
// [0, num_controls) and state s in [0, num_states): cost[c*stride + s] (stage cost; +inf, or NaN,
// means infeasible) and next[d][c*stride + s] for every state dimension d (ignored where the cost
// is +inf; may be left unwritten there). Points whose next state leaves the state grid are
// infeasible by the engine's rule; the problem does not need to check that.
#pragma once

#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "dp/grid.hpp"

namespace hhv::dp {

/// A block of state points × all control combinations, structure of arrays, contiguous.
struct SlabView {
  std::size_t num_states = 0;    ///< S: points in this slab (contiguous flat nodes, or one off-grid point)
  std::size_t num_controls = 0;  ///< C: control combinations (ControlGrid::size())
  std::size_t stride = 0;        ///< distance between rows of two successive controls (>= num_states)
  std::size_t first_node = 0;    ///< flat index of the first node (backward pass); 0 for an off-grid point
  bool on_grid = false;          ///< true in the backward pass (points are grid nodes)
  std::array<const double*, kMaxStateDims> x{};  ///< x[d][s]: coordinate d of point s
  std::array<double*, kMaxStateDims> next{};     ///< next[d][c*stride + s]
  double* cost = nullptr;                        ///< cost[c*stride + s]
  std::span<double> scratch;                     ///< per-thread scratch, scratch_size() doubles

  double* next_row(std::size_t d, std::size_t c) const { return next[d] + c * stride; }
  double* cost_row(std::size_t c) const { return cost + c * stride; }
};

template <class P>
concept DpProblem = requires(const P& p, std::size_t k, typename P::StepCache& cache, const SlabView& slab) {
  typename P::StepCache;
  requires std::default_initializable<typename P::StepCache>;
  { p.num_steps() } -> std::convertible_to<std::size_t>;
  { p.state_grid() } -> std::convertible_to<const StateGrid&>;
  { p.control_grid() } -> std::convertible_to<const ControlGrid&>;
  p.prepare_step(k, cache);
  p.evaluate(k, static_cast<const typename P::StepCache&>(cache), slab);
};

template <class P>
concept HasScratch = requires(const P& p, std::size_t n) {
  { p.scratch_size(n) } -> std::convertible_to<std::size_t>;
};

template <class P>
concept HasNextStateControls = requires(const P& p) {
  { p.next_state_controls() } -> std::convertible_to<std::size_t>;
};

template <class P>
concept HasModes = requires(const P& p, std::size_t k, const typename P::StepCache& cache, std::span<double> t) {
  { p.num_modes() } -> std::convertible_to<std::size_t>;
  { p.mode_of_control(k) } -> std::convertible_to<std::size_t>;
  p.transition_costs(k, cache, t);
};

template <class P>
concept HasForwardPreparation = requires(const P& p, std::size_t k, typename P::StepCache& cache) {
  p.prepare_forward_step(k, cache);
};

template <class P>
concept HasSignals = requires(const P& p, std::size_t k, const typename P::StepCache& cache, std::span<const double> x,
                              std::span<double> out) {
  { p.signal_names() } -> std::convertible_to<std::vector<std::string>>;
  p.signals(k, cache, x, k, out);
};

}  // namespace hhv::dp
