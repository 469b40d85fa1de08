// Receding-horizon DP (controllers/mpc.hpp).
#include "controllers/mpc.hpp"

#include <algorithm>
#include <cmath>

#include "controllers/ecms.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/units.hpp"

namespace hhv::ctl {
namespace {

// F(U) = ∫_0^U clamp(1 + k u, 0, r) du, r = kMaxEquivalenceRatio (the header's valuation).
double integrated_factor(double U, double k) {
  if (k == 0.0) return U;
  const double r = kMaxEquivalenceRatio, lo = -1.0 / k, hi = (r - 1.0) / k;
  const double u = std::clamp(U, lo, hi);
  return u + 0.5 * k * u * u + (U > hi ? r * (U - hi) : 0.0);
}

}  // namespace

void MpcOptions::validate() const {
  HHV_THROW_UNLESS(std::isfinite(horizon_s) && horizon_s > 0.0,
                   "horizon_s = " + format_number(horizon_s) + " must be > 0");
  HHV_THROW_UNLESS(horizon_pressure_points >= 2,
                   "horizon_pressure_points = " + std::to_string(horizon_pressure_points) + " must be >= 2");
  HHV_THROW_UNLESS(horizon_displacement_points >= 3 && horizon_displacement_points % 2 == 1,
                   "horizon_displacement_points = " + std::to_string(horizon_displacement_points) +
                       " must be odd and >= 3");
  HHV_THROW_UNLESS(std::isfinite(terminal_factor) && terminal_factor >= 0.0,
                   "terminal_factor = " + format_number(terminal_factor / units::kGramPerKWhToKgPerJ) +
                       " g/kWh must be >= 0");
  HHV_THROW_UNLESS(std::isfinite(terminal_gain) && terminal_gain >= 0.0,
                   "terminal_gain = " + format_number(terminal_gain) + " must be >= 0");
  HHV_THROW_UNLESS(regen_efficiency >= 0.0 && regen_efficiency <= 1.0,
                   "regen_efficiency = " + format_number(regen_efficiency) + " must be in [0, 1]");
}

MpcStrategy::MpcStrategy(const MpcOptions& options, const dp::VehicleProblemOptions& problem, int threads)
    : opt_(options), problem_options_(problem), threads_(threads) {
  opt_.validate();
  problem_options_.pressure_points = opt_.horizon_pressure_points;
  problem_options_.displacement_points = opt_.horizon_displacement_points;
  problem_options_.validate();
}

MpcStrategy::~MpcStrategy() = default;

void MpcStrategy::reset(const VehiclePlant& plant) {
  hydraulics_ = plant.has_hydraulics();
  mode_ = Mode{};
  gear_ = 1;
  mass_ = plant.vehicle().vehicle.mass;
  if (hydraulics_) {
    s0_ = opt_.terminal_factor > 0.0 ? opt_.terminal_factor : reference_equivalence_factor(plant);
    e_min_ = plant.hpa().energy(plant.pressure_min());
    e_max_ = plant.hpa().energy(plant.pressure_max());
  }
  const std::size_t n = plant.num_steps();
  const CycleStep& last = plant.steps().back();
  const double mean_dt = (last.t_s + last.dt_s - plant.steps().front().t_s) / static_cast<double>(n);
  horizon_ = static_cast<std::size_t>(std::max(1.0, std::round(opt_.horizon_s / mean_dt)));
  solver_.reset();
  window_.reset();
  problem_ = std::make_unique<dp::VehicleProblem>(plant, problem_options_);
  if (horizon_ < n) {
    window_ = std::make_unique<Window>(*problem_, horizon_);
    solver_ = std::make_unique<dp::DpSolver<Window>>(*window_, valuation_options());
  }
}

double MpcStrategy::valuation(double p) const {
  const double de = e_max_ - e_min_;
  return s0_ * de * integrated_factor((target_ - problem_->plant().hpa().energy(p)) / de, opt_.terminal_gain);
}

dp::DpOptions MpcStrategy::valuation_options() const {
  dp::DpOptions o;
  o.threads = threads_;
  if (hydraulics_) o.final_state.cost = [this](std::span<const double> x) { return valuation(x[0]); };
  return o;
}

Control MpcStrategy::first_control(const VehiclePlant& plant, const dp::DpResult& r, bool& ok) {
  ok = r.ok();
  if (!ok) return {0.0, gear_};
  const dp::DpTrajectory& tr = r.trajectory;
  const Mode m = plant.mode_at(tr.mode[1]);
  planned_end_ = hydraulics_ ? tr.x(tr.steps) : 0.0;
  horizon_steps_used_ = static_cast<double>(tr.steps);
  return {tr.u(0, 0), m.gear > 0 ? m.gear : gear_, m};
}

Control MpcStrategy::decide(const VehiclePlant& plant, const StepPhysics& d, double p) {
  const std::size_t k = d.k, n = plant.num_steps(), end = std::min(k + horizon_, n);
  if (k == 0 && hydraulics_) {
    p_ref_ = p;
    e_ref_ = plant.hpa().energy(p);
  }
  const std::vector<double> x0{problem_->initial_state(p)};
  const std::size_t m0 = plant.mode_index(mode_);
  // the valuation's target at the speed at the horizon's end
  const auto set_target = [&](double v) { target_ = std::clamp(e_ref_ - opt_.regen_efficiency * 0.5 * mass_ * v * v, e_min_, e_max_); };
  bool ok = false;
  if (end < n) {
    set_target(plant.steps()[end].v0_mps);
    window_->set_first_step(k);
    end_window_ = 0;
    return first_control(plant, solver_->solve(x0, m0), ok);
  }
  Window tail(*problem_, n - k);
  tail.set_first_step(k);
  if (hydraulics_) {  // the full DP's end window
    dp::DpOptions o;
    o.threads = threads_;
    const dp::VehicleProblem::Window w = problem_->final_window(p_ref_);
    o.boundary = dp::BoundaryMethod::kLine;
    o.final_state.window_lo = {w.lo};
    o.final_state.window_hi = {w.hi};
    dp::DpSolver<Window> s(tail, o);
    end_window_ = 1;
    const Control c = first_control(plant, s.solve(x0, m0), ok);
    if (ok) return c;
  }
  set_target(plant.steps().back().v1_mps);
  end_window_ = 0;
  dp::DpSolver<Window> s(tail, valuation_options());
  return first_control(plant, s.solve(x0, m0), ok);
}

void MpcStrategy::observe(const OperatingPoint& o) {
  mode_ = VehiclePlant::mode_of(o);
  if (o.engine_coupled) gear_ = o.gear;
}

void MpcStrategy::signals(std::span<double> out) const {
  out[0] = horizon_steps_used_;
  out[1] = planned_end_;
  out[2] = end_window_;
}

}  // namespace hhv::ctl
