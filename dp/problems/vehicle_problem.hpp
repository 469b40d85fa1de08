// The DP problems of thesis §3.2 for the PHHV and for the original truck it was refitted from,
// eq (3.1)–(3.5), Fig. 3.1–3.2: minimum fuel over a drive cycle, as a thin adapter of the vehicle
// plant (core/plant/vehicle_plant.hpp, which holds all the physics) to the DP engine.
//
// PHHV: state HPA pressure P on a uniform grid over the plant's [pressure_min, pressure_max]
// (eq 3.5); controls the HPM's: displacement fraction x on a uniform grid over [−1, 1] (odd, so that
// x = 0, the closed valve, is a node) with the HPM clutch closed (held at x = 0), then x = 0 with it
// open; and the engine's clutch and gear e ∈ {0 (declutched), 1…n}; stage cost the plant's fuel (eq
// 3.1), +inf where it cannot follow; next state the plant's pressure after the step (it depends on
// the HPM control only). The plant's Mode (gear e, HPM clutch) is the engine's discrete mode (dp/solver.hpp),
// so that every clutch and gear transition pays its rotating energy (VehiclePlant::transition()),
// and a gear change between coupled gears shift_penalty besides.
// Original vehicle: control e only (x ≡ 0) and a dummy 2-node state that never moves, so both
// vehicles run through the same plant and code.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/plant/vehicle_plant.hpp"
#include "dp/grid.hpp"
#include "dp/problem.hpp"

namespace hhv::dp {

struct VehicleProblemOptions {
  std::size_t pressure_points = 231;      ///< state grid (PHHV); >= 2
  std::size_t displacement_points = 101;  ///< displacement grid on [−1, 1] (PHHV); odd, >= 3
  /// kg of fuel-equivalent per change between two coupled gears, on top of the plant's transition
  /// (it stands for the shift's torque interruption and wear, which the quasi-static model does
  /// not see); default 0: the physics alone.
  double shift_penalty = 0.0;
  /// Pa: the final pressure window is [p0, p0 + final_tolerance] (final_window()).
  double final_tolerance = 0.2e6;
  /// Per step, a bit mask of the plant's modes (bit VehiclePlant::mode_index) the DP may run in;
  /// empty (default): every mode. The gap decomposition restricts the DP to a strategy's gears or
  /// modes with it (controllers/gap_decomposition.hpp).
  std::vector<std::uint32_t> allowed_modes;
  /// @throws InputError naming the option and the rule.
  void validate() const;
};

class VehicleProblem {
 public:
  using StepCache = plant::StepPhysics;

  /// Keeps a reference: `plant` must outlive the problem.
  /// @throws InputError for invalid options or options that do not fit the vehicle.
  VehicleProblem(const plant::VehiclePlant& plant, VehicleProblemOptions options = {});

  const plant::VehiclePlant& plant() const { return plant_; }
  const VehicleProblemOptions& options() const { return options_; }
  std::size_t num_steps() const { return plant_.num_steps(); }
  const StateGrid& state_grid() const { return grid_; }
  const ControlGrid& control_grid() const { return controls_; }
  void prepare_step(std::size_t k, StepCache& cache) const { plant_.step(k, cache); }
  void evaluate(std::size_t k, const StepCache& cache, const SlabView& slab) const;
  std::size_t scratch_size(std::size_t slab_states) const {
    return (plant::HpmLinear::kDoublesPerState + 3) * slab_states;
  }
  /// The pressure moves with the HPM control only.
  std::size_t next_state_controls() const { return 1; }
  /// The plant's Mode during a step under control combination c.
  plant::Mode mode_of_combination(std::size_t c) const;
  /// Modes: the plant's.
  std::size_t num_modes() const { return plant_.num_modes(); }
  std::size_t mode_of_control(std::size_t c) const { return mode_of_control_[c]; }
  void transition_costs(std::size_t k, const StepCache& cache, std::span<double> t) const;
  /// plant::signal_names(): the signals of the plant's operating point at each step.
  std::vector<std::string> signal_names() const;
  void signals(std::size_t k, const StepCache& cache, std::span<const double> x, std::size_t control,
               std::span<double> out) const;

  /// The initial state for an initial pressure (PHHV) or the dummy 0.
  double initial_state(double p0) const;
  /// The initial mode: the engine declutched, the HPM clutch open.
  std::size_t initial_mode() const;
  /// The final window of the PHHV: [p0, p0 + final_tolerance] inside the grid, its top raised to
  /// the first node at or above p0 when it holds none (a grid coarser than the tolerance); where
  /// the grid's top cuts it to less than half the tolerance, [top − final_tolerance, top].
  struct Window {
    double lo = 0, hi = 0;
  };
  Window final_window(double p0) const;
  /// The stage cost less the shift penalty it includes (modes of the trajectory before and after).
  double fuel_of_stage(double stage_cost, std::size_t mode_before, std::size_t mode_after) const;

 private:
  const plant::VehiclePlant& plant_;
  VehicleProblemOptions options_;
  bool hydraulics_ = true;
  StateGrid grid_;
  ControlGrid controls_;
  std::size_t gear_count_ = 0, displacement_count_ = 0;
  std::vector<double> node_oil_volume_, node_pressure_difference_;  // per state node
  std::vector<std::size_t> mode_of_control_;
  double shift_penalty(plant::Mode from, plant::Mode to) const;
};

}  // namespace hhv::dp
