#include "dp/problems/vehicle_problem.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/plant/batch.hpp"
#include "core/plant/signals.hpp"

namespace hhv::dp {

void VehicleProblemOptions::validate() const {
  HHV_THROW_UNLESS(pressure_points >= 2, "pressure_points = " + std::to_string(pressure_points) + " must be >= 2");
  HHV_THROW_UNLESS(displacement_points >= 2,
                   "displacement_points = " + std::to_string(displacement_points) + " must be >= 2");
  HHV_THROW_UNLESS(std::isfinite(shift_penalty) && shift_penalty >= 0,
                   "shift_penalty = " + format_number(shift_penalty * 1e3) + " g must be finite and >= 0");
  HHV_THROW_UNLESS(std::isfinite(final_tolerance) && final_tolerance > 0,
                   "final_tolerance = " + format_number(final_tolerance / 1e6) + " MPa must be > 0");
}

VehicleProblem::VehicleProblem(const plant::VehiclePlant& plant, VehicleProblemOptions options)
    : plant_(plant), options_(options), hydraulics_(plant.has_hydraulics()) {
  options_.validate();
  gear_count_ = plant.gears();
  std::vector<double> gears(gear_count_);
  for (std::size_t g = 0; g < gear_count_; ++g) gears[g] = static_cast<double>(g + 1);
  HHV_THROW_UNLESS(!(options_.gear_state && hydraulics_),
                   "gear_state is for a vehicle without hydraulics (the original); the PHHV's gear is a control");
  if (hydraulics_) {
    grid_ = StateGrid({Axis::uniform(plant.pressure_min(), plant.pressure_max(), options_.pressure_points)});
    displacement_count_ = options_.displacement_points;
    // Standstill and an open HPM clutch allow x = 0 only: the grid must hold it.
    HHV_THROW_UNLESS(displacement_count_ % 2 == 1, "displacement_points = " + std::to_string(displacement_count_) +
                                                       " must be odd, so that the grid holds x = 0 (HPM valve closed)");
    controls_ =
        ControlGrid({Axis::uniform(-1.0, 1.0, displacement_count_).points(), gears}, {"hpm_displacement", "gear"});
  } else if (options_.gear_state) {
    HHV_THROW_UNLESS(gear_count_ >= 2, "gear_state needs at least 2 gears");
    grid_ = StateGrid({Axis::uniform(1.0, static_cast<double>(gear_count_), gear_count_)});  // node g-1 = gear g
    displacement_count_ = 1;
    controls_ = ControlGrid({{0.0}, gears}, {"hpm_displacement", "gear"});
  } else {
    grid_ = StateGrid({Axis::uniform(0.0, 1.0, 2)});  // dummy: the original vehicle has no state
    displacement_count_ = 1;
    controls_ = ControlGrid({{0.0}, gears}, {"hpm_displacement", "gear"});
  }
  const std::size_t ns = grid_.size();
  node_oil_volume_.resize(ns);
  node_pressure_difference_.resize(ns);
  plant_.accumulator_state(ns, grid_.node_coordinates(0), node_oil_volume_.data(), node_pressure_difference_.data());
}

void VehicleProblem::evaluate(std::size_t /*k*/, const StepCache& c, const SlabView& v) const {
  const std::size_t S = v.num_states;
  const double* P = v.x[0];
  double* scratch = v.scratch.data();
  const plant::HpmLinear coef(scratch, S);
  double* hpm_wheel = scratch + plant::HpmLinear::kDoublesPerState * S;
  const double* oil_volume;
  if (v.on_grid) {
    oil_volume = node_oil_volume_.data() + v.first_node;
    if (c.hpm_can_engage)
      plant_.hpm_linear_coefficients(c, S, oil_volume, node_pressure_difference_.data() + v.first_node, coef);
  } else {
    double* oil = hpm_wheel + S;
    double* dp = oil + S;
    plant_.accumulator_state(S, P, oil, dp);
    oil_volume = oil;
    if (c.hpm_can_engage) plant_.hpm_linear_coefficients(c, S, oil, dp, coef);
  }
  const double* xs = controls_.values(0).data();
  const std::size_t nd = displacement_count_;
  for (std::size_t i = 0; i < nd; ++i) {
    const double x = xs[i];
    double* next = v.next[0] + i * v.stride;
    const bool row_possible = x == 0.0 || c.hpm_can_engage;
    std::size_t outside = 0;
    if (options_.gear_state) {  // next state = the gear of the combination (rows not shared)
      for (std::size_t g = 0; g < gear_count_; ++g)
        std::fill_n(v.next[0] + (i + nd * g) * v.stride, S, static_cast<double>(g + 1));
      std::fill_n(hpm_wheel, S, 0.0);
    } else if (!hydraulics_ || !c.hpm_can_engage || x == 0.0) {  // HPM declutched, valve closed
      std::fill_n(hpm_wheel, S, 0.0);
      std::copy_n(P, S, next);
    } else {
      outside = plant_.hpm_row(c, x, S, coef, oil_volume, hpm_wheel, next);
    }
    if (outside == S) {  // every next state leaves the grid: the whole row is infeasible
      for (std::size_t g = 0; g < gear_count_; ++g) std::fill_n(v.cost + (i + nd * g) * v.stride, S, kInf);
      continue;
    }
    for (std::size_t g = 0; g < gear_count_; ++g) {
      double* cost = v.cost + (i + nd * g) * v.stride;
      if (!row_possible) {
        std::fill_n(cost, S, kInf);
        continue;
      }
      plant_.engine_fuel(c, g, x != 0.0, S, hpm_wheel, cost);
      if (options_.gear_state) {  // P[s] is the gear engaged before the step
        const double penalty = options_.shift_penalty;
        for (std::size_t s = 0; s < S; ++s) cost[s] += P[s] == static_cast<double>(g + 1) ? 0.0 : penalty;
      }
    }
  }
}

std::vector<std::string> VehicleProblem::signal_names() const { return plant::signal_names(); }

void VehicleProblem::signals(std::size_t /*k*/, const StepCache& cache, std::span<const double> x, std::size_t control,
                             std::span<double> out) const {
  const double displacement = controls_.values(0)[controls_.index(0, control)];
  const int gear = static_cast<int>(controls_.index(1, control)) + 1;
  plant::signal_values(plant_.operating_point(cache, hydraulics_ ? x[0] : 0.0, displacement, gear), out);
}

double VehicleProblem::initial_state(double p0) const {
  if (hydraulics_) return p0;
  return options_.gear_state ? 1.0 : 0.0;  // a launch in 1st; the dummy state at 0
}

VehicleProblem::Window VehicleProblem::final_window(double p0) const {
  const Axis& ax = grid_.axis(0);
  const double snap = 1e-9 * ax.step();
  double hi = std::min(p0 + options_.final_tolerance, ax.hi());
  // the boundary line starts from the nodes inside the window: reach up to the first node ≥ p0
  const auto first = std::lower_bound(ax.points().begin(), ax.points().end(), p0 - snap);
  if (first != ax.points().end() && *first > hi + snap) hi = *first;
  return {std::min(p0, hi), hi};
}

double VehicleProblem::fuel_of_stage(double stage_cost, double before, double after) const {
  return stage_cost - (options_.gear_state && after != before ? options_.shift_penalty : 0.0);
}

}  // namespace hhv::dp
