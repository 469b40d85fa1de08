// A window of a DP problem: steps [first, first + steps) of a longer problem P, as a problem of its
// own with step j standing for P's step first + j. The receding-horizon controller
// (controllers/mpc.hpp) solves one per cycle step on the full problem's grids and step physics,
// which P has tabulated once, instead of building a problem per step.
//
// The window's length is fixed (the DP engine sizes its buffers by num_steps() when it is built);
// its start moves between solves with set_first_step(). It forwards P's optional hooks of
// dp/problem.hpp (scratch, next-state controls, modes) but not its signals: the controller needs
// the first control only, not the trajectory's signals.
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>

#include "dp/problem.hpp"

namespace hhv::dp {

template <DpProblem P>
class HorizonProblem {
 public:
  using StepCache = typename P::StepCache;

  /// Keeps a reference: `full` must outlive the window. 1 <= steps <= full.num_steps().
  HorizonProblem(const P& full, std::size_t steps) : full_(full), steps_(steps) {
    if (steps < 1 || steps > full.num_steps())
      throw std::invalid_argument("HorizonProblem: " + std::to_string(steps) + " steps do not fit a problem of " +
                                  std::to_string(full.num_steps()));
  }

  /// Moves the window to start at the full problem's step `first` (first + steps <= its steps).
  void set_first_step(std::size_t first) {
    if (first + steps_ > full_.num_steps())
      throw std::invalid_argument("HorizonProblem: window [" + std::to_string(first) + ", " +
                                  std::to_string(first + steps_) + ") beyond the problem's " +
                                  std::to_string(full_.num_steps()) + " steps");
    first_ = first;
  }
  std::size_t first_step() const { return first_; }
  const P& full() const { return full_; }

  std::size_t num_steps() const { return steps_; }
  const StateGrid& state_grid() const { return full_.state_grid(); }
  const ControlGrid& control_grid() const { return full_.control_grid(); }
  void prepare_step(std::size_t k, StepCache& cache) const { full_.prepare_step(first_ + k, cache); }
  void evaluate(std::size_t k, const StepCache& cache, const SlabView& slab) const {
    full_.evaluate(first_ + k, cache, slab);
  }
  std::size_t scratch_size(std::size_t slab_states) const
    requires HasScratch<P>
  {
    return full_.scratch_size(slab_states);
  }
  std::size_t next_state_controls() const
    requires HasNextStateControls<P>
  {
    return full_.next_state_controls();
  }
  std::size_t num_modes() const
    requires HasModes<P>
  {
    return full_.num_modes();
  }
  std::size_t mode_of_control(std::size_t c) const
    requires HasModes<P>
  {
    return full_.mode_of_control(c);
  }
  void transition_costs(std::size_t k, const StepCache& cache, std::span<double> t) const
    requires HasModes<P>
  {
    full_.transition_costs(first_ + k, cache, t);
  }

 private:
  const P& full_;
  std::size_t steps_;
  std::size_t first_ = 0;
};

}  // namespace hhv::dp
