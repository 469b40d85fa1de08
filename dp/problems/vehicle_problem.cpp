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
  std::vector<double> engine(gear_count_ + 1);  // 0: declutched, g: coupled in gear g
  for (std::size_t g = 0; g <= gear_count_; ++g) engine[g] = static_cast<double>(g);
  if (hydraulics_) {
    grid_ = StateGrid({Axis::uniform(plant.pressure_min(), plant.pressure_max(), options_.pressure_points)});
    displacement_count_ = options_.displacement_points;
    // Standstill and an open HPM clutch allow x = 0 only: the grid must hold it.
    HHV_THROW_UNLESS(displacement_count_ % 2 == 1, "displacement_points = " + std::to_string(displacement_count_) +
                                                       " must be odd, so that the grid holds x = 0 (HPM valve closed)");
    // the displacement grid with the clutch closed, then x = 0 with the clutch open
    std::vector<double> hpm = Axis::uniform(-1.0, 1.0, displacement_count_).points();
    hpm.push_back(0.0);
    controls_ = ControlGrid({hpm, engine}, {"hpm_displacement", "engine_gear"});
  } else {
    grid_ = StateGrid({Axis::uniform(0.0, 1.0, 2)});  // dummy: the original vehicle has no state
    displacement_count_ = 0;                          // no HPM: x = 0 with no clutch to close
    controls_ = ControlGrid({{0.0}, engine}, {"hpm_displacement", "engine_gear"});
  }
  HHV_THROW_UNLESS(options_.allowed_modes.empty() || options_.allowed_modes.size() == plant.num_steps(),
                   "allowed_modes: " + std::to_string(options_.allowed_modes.size()) + " masks for " +
                       std::to_string(plant.num_steps()) + " steps");
  HHV_THROW_UNLESS(plant.num_modes() <= 32, "allowed_modes: more than 32 modes");
  mode_of_control_.resize(controls_.size());
  for (std::size_t c = 0; c < controls_.size(); ++c) mode_of_control_[c] = plant_.mode_index(mode_of_combination(c));
  const std::size_t ns = grid_.size();
  node_oil_volume_.resize(ns);
  node_pressure_difference_.resize(ns);
  plant_.accumulator_state(ns, grid_.node_coordinates(0), node_oil_volume_.data(), node_pressure_difference_.data());
}

void VehicleProblem::evaluate(std::size_t k, const StepCache& c, const SlabView& v) const {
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
  // one row per HPM control: nd displacements with the clutch closed, then the open clutch
  const std::size_t nd = displacement_count_, rows = controls_.count(0);
  for (std::size_t r = 0; r < rows; ++r) {
    const double x = xs[r];
    const bool clutch = r < nd;
    double* next = v.next[0] + r * v.stride;
    // x ≠ 0 needs the clutch closed; the clutch closes while moving below the HPM's speed limit
    const bool row_possible = clutch ? c.hpm_can_engage : x == 0.0;
    std::size_t outside = 0;
    if (!row_possible) {
    } else if (x == 0.0) {  // valve closed: declutched, or the isolated unit's drag (no flow)
      std::fill_n(hpm_wheel, S, clutch ? c.hpm_isolated_wheel_torque : 0.0);
      std::copy_n(P, S, next);
    } else {
      outside = plant_.hpm_row(c, x, S, coef, oil_volume, hpm_wheel, next);
    }
    if (outside == S || !row_possible) {  // the whole row is infeasible
      for (std::size_t e = 0; e <= gear_count_; ++e) std::fill_n(v.cost + (r + rows * e) * v.stride, S, kInf);
      continue;
    }
    plant_.declutched_fuel(c, clutch, S, hpm_wheel, v.cost + r * v.stride);
    for (std::size_t g = 0; g < gear_count_; ++g)
      plant_.coupled_fuel(c, g, clutch, S, hpm_wheel, v.cost + (r + rows * (g + 1)) * v.stride);
  }
  if (!options_.allowed_modes.empty()) {
    const std::uint32_t allowed = options_.allowed_modes[k];
    for (std::size_t u = 0; u < controls_.size(); ++u)
      if (!((allowed >> mode_of_control_[u]) & 1u)) std::fill_n(v.cost + u * v.stride, S, kInf);
  }
}

plant::Mode VehicleProblem::mode_of_combination(std::size_t c) const {
  return {static_cast<int>(controls_.index(1, c)), controls_.index(0, c) < displacement_count_};
}

void VehicleProblem::transition_costs(std::size_t /*k*/, const StepCache& c, std::span<double> t) const {
  const std::size_t M = num_modes();
  for (std::size_t a = 0; a < M; ++a)
    for (std::size_t b = 0; b < M; ++b) {
      const plant::Mode from = plant_.mode_at(a), to = plant_.mode_at(b);
      t[a * M + b] = plant_.transition(c, from, to).fuel + shift_penalty(from, to);
    }
}

double VehicleProblem::shift_penalty(plant::Mode from, plant::Mode to) const {
  return from.gear > 0 && to.gear > 0 && from.gear != to.gear ? options_.shift_penalty : 0.0;
}

std::vector<std::string> VehicleProblem::signal_names() const { return plant::signal_names(); }

void VehicleProblem::signals(std::size_t /*k*/, const StepCache& cache, std::span<const double> x, std::size_t control,
                             std::span<double> out) const {
  const double displacement = controls_.values(0)[controls_.index(0, control)];
  plant::signal_values(
      plant_.operating_point_in(cache, hydraulics_ ? x[0] : 0.0, displacement, mode_of_combination(control)), out);
}

double VehicleProblem::initial_state(double p0) const { return hydraulics_ ? p0 : 0.0; }

std::size_t VehicleProblem::initial_mode() const { return plant_.mode_index(plant::Mode{}); }

VehicleProblem::Window VehicleProblem::final_window(double p0) const {
  const Axis& ax = grid_.axis(0);
  const double snap = 1e-9 * ax.step();
  double hi = std::min(p0 + options_.final_tolerance, ax.hi());
  // the boundary line starts from the nodes inside the window: reach up to the first node ≥ p0
  const auto first = std::lower_bound(ax.points().begin(), ax.points().end(), p0 - snap);
  if (first != ax.points().end() && *first > hi + snap) hi = *first;
  // At the range's top the window keeps its width below p0: a window of no width at p_max is met
  // only by never using the HPA (no sampled displacement lands on the node exactly), which made
  // the DP from 40 MPa a DP without its hybrid, and the DP to a rule's end at 40 MPa infeasible.
  double lo = std::min(p0, hi);
  if (hi - lo < 0.5 * options_.final_tolerance) lo = std::max(ax.lo(), hi - options_.final_tolerance);
  return {lo, hi};
}

double VehicleProblem::fuel_of_stage(double stage_cost, std::size_t mode_before, std::size_t mode_after) const {
  return stage_cost - shift_penalty(plant_.mode_at(mode_before), plant_.mode_at(mode_after));
}

}  // namespace hhv::dp
