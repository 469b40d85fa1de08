#include "controllers/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::ctl {
namespace {

std::string fmt(const char* f, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

Run simulate(const VehiclePlant& plant, Strategy& strategy, const SimOptions& opt) {
  const bool hyd = plant.has_hydraulics();
  Run r;
  r.source = strategy.name();
  strategy.reset(plant);
  r.extra_names = strategy.signal_names();
  r.extra_units = strategy.signal_units();
  const std::size_t ne = r.extra_names.size(), n = plant.num_steps();
  double p = hyd ? opt.initial_pressure.value_or(plant.vehicle().hpa.pressure_initial) : 0.0;
  if (hyd)
    HHV_THROW_UNLESS(p >= plant.pressure_min() && p <= plant.pressure_max(),
                     fmt("initial_pressure = %g MPa lies outside [%g, ", p / 1e6, plant.pressure_min() / 1e6) +
                         format_number(plant.pressure_max() / 1e6) + "] MPa");
  r.points.reserve(n);
  r.pressure.reserve(n + 1);
  r.pressure.push_back(p);
  r.extra.assign(n * ne, 0.0);
  const auto stop = [&](std::size_t k, const std::string& why) {
    r.status = RunStatus::kInfeasible;
    r.infeasible_step = k;
    r.message = plant.describe_step(k) + ": strategy " + strategy.name() + why;
    r.extra.resize(k * ne);
    return r;
  };
  StepPhysics d;
  Mode mode;  // the engine declutched, the HPM clutch open
  for (std::size_t k = 0; k < n; ++k) {
    plant.step(k, d, false);  // the strategies and the plant step through scalar operating points
    const Control c = strategy.decide(plant, d, p);
    const int gears = static_cast<int>(plant.gears());
    if (!(c.displacement >= -1.0 && c.displacement <= 1.0) || c.gear < 1 || c.gear > gears ||
        (c.mode && (c.mode->gear < 0 || c.mode->gear > gears)))
      return stop(
          k, fmt(" chose displacement %g, gear %g (out of range)", c.displacement, c.mode ? c.mode->gear : c.gear));
    const OperatingPoint o = c.mode ? plant.operating_point_in(d, p, c.displacement, *c.mode, mode)
                                    : plant.operating_point(d, p, c.displacement, c.gear, mode);
    if (!o.feasible) {
      char at[64] = "";
      if (hyd) std::snprintf(at, sizeof at, " at %.2f MPa", p / 1e6);
      return stop(k, fmt(" chose displacement %.4f, gear %.0f", c.displacement, c.gear) + at + ": " + o.reason);
    }
    double pn = hyd ? o.pressure_next : 0.0;
    if (hyd) {
      const double tol = 1e-9 * plant.pressure_max();
      if (!(pn >= plant.pressure_min() - tol && pn <= plant.pressure_max() + tol))
        return stop(k, fmt(" takes the HPA to %.3f MPa, outside [%.3f, ", pn / 1e6, plant.pressure_min() / 1e6) +
                           format_number(plant.pressure_max() / 1e6) + "] MPa");
      pn = std::clamp(pn, plant.pressure_min(), plant.pressure_max());
    }
    strategy.observe(o);
    if (ne) strategy.signals(std::span<double>(r.extra.data() + k * ne, ne));
    r.points.push_back(o);
    r.pressure.push_back(pn);
    p = pn;
    mode = VehiclePlant::mode_of(o);
    if (opt.progress) opt.progress(k + 1, n);
  }
  return r;
}

Run run_from_dp(const VehiclePlant& plant, const dp::DpTrajectory& tr, std::span<const double> stage_fuel) {
  Run r;
  r.source = "dp";
  const bool hyd = plant.has_hydraulics();
  StepPhysics d;
  int gear = 1;  // reported while declutched: the last coupled gear (the AMT preselects it)
  for (std::size_t k = 0; k < tr.steps; ++k) {
    plant.step(k, d, false);
    const double p = hyd ? tr.x(k) : 0.0;
    const Mode before = plant.mode_at(tr.mode[k]), during = plant.mode_at(tr.mode[k + 1]);
    if (during.gear > 0) gear = during.gear;
    r.points.push_back(plant.operating_point_in(d, p, tr.u(k, 0), during, before));
    r.points.back().gear = gear;
    r.points.back().cost = stage_fuel[k];
    r.pressure.push_back(p);
  }
  r.pressure.push_back(hyd ? tr.x(tr.steps) : 0.0);
  return r;
}

}  // namespace hhv::ctl
