#include "controllers/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "core/accumulator.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "core/vehicle.hpp"

namespace hhv::ctl {
namespace {

// J released by the LPA gas while the HPA's oil volume grows from 0 to v (∫ P_LPA dV).
double lpa_work(const LpaParams& l, double v) {
  if (l.model == LpaModel::Constant) return l.pressure_precharge * v;
  const double v0 = l.gas_volume, k = l.polytropic_index, p0 = l.pressure_precharge;
  if (std::abs(k - 1.0) < 1e-12) return p0 * v0 * std::log((v0 + v) / v0);
  return p0 * v0 / (k - 1.0) * (1.0 - std::pow(v0 / (v0 + v), k - 1.0));
}

std::string fmt(const char* f, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

Run simulate(const Plant& plant, Strategy& strategy, const SimOptions& opt) {
  const dp::VehicleProblem& pb = plant.problem();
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
                     fmt("initial HPA pressure %g MPa outside [%g, ", p / 1e6, plant.pressure_min() / 1e6) +
                         format_number(plant.pressure_max() / 1e6) + "] MPa");
  r.points.reserve(n);
  r.pressure.reserve(n + 1);
  r.pressure.push_back(p);
  r.extra.assign(n * ne, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const StepDemand d = plant.demand(k);
    const Control c = strategy.decide(plant, d, p);
    if (!(c.displacement >= -1.0 && c.displacement <= 1.0) || c.gear < 1 || c.gear > static_cast<int>(plant.gears()))
      throw InfeasibleError(pb.describe_step(k) + ": strategy " + strategy.name() +
                            fmt(" chose displacement %g, gear %g (out of range)", c.displacement, c.gear));
    const dp::OperatingPoint o = plant.point(k, p, c.displacement, c.gear);
    if (!o.feasible) {
      char at[64] = "";
      if (hyd) std::snprintf(at, sizeof at, " at %.2f MPa", p / 1e6);
      throw InfeasibleError(pb.describe_step(k) + ": strategy " + strategy.name() +
                            fmt(" chose displacement %.4f, gear %.0f", c.displacement, c.gear) + at + ": " + o.reason);
    }
    double pn = hyd ? o.pressure_next : 0.0;
    if (hyd) {
      const double tol = 1e-9 * plant.pressure_max();
      if (!(pn >= plant.pressure_min() - tol && pn <= plant.pressure_max() + tol))
        throw InfeasibleError(pb.describe_step(k) + ": strategy " + strategy.name() +
                              fmt(" takes the HPA to %.3f MPa, outside [%.3f, ", pn / 1e6, plant.pressure_min() / 1e6) +
                              format_number(plant.pressure_max() / 1e6) + "] MPa");
      pn = std::clamp(pn, plant.pressure_min(), plant.pressure_max());
    }
    strategy.observe(o);
    if (ne) strategy.signals(std::span<double>(r.extra.data() + k * ne, ne));
    r.points.push_back(o);
    r.pressure.push_back(pn);
    p = pn;
    if (opt.progress) opt.progress(k + 1, n);
  }
  return r;
}

Run run_from_dp(const Plant& plant, const dp::DpTrajectory& tr) {
  Run r;
  r.source = "dp";
  const bool hyd = plant.has_hydraulics();
  for (std::size_t k = 0; k < tr.steps; ++k) {
    const double p = hyd ? tr.x(k) : 0.0;
    r.points.push_back(plant.point(k, p, tr.u(k, 0), static_cast<int>(std::lround(tr.u(k, 1)))));
    r.pressure.push_back(p);
  }
  r.pressure.push_back(hyd ? tr.x(tr.steps) : 0.0);
  return r;
}

RunMetrics evaluate_run(const Plant& plant, const Run& run) {
  const dp::VehicleProblem& pb = plant.problem();
  const VehicleConfig& cfg = plant.vehicle();
  const DrivelineParams& dl = cfg.driveline;
  const bool hyd = plant.has_hydraulics();
  const double Rw = cfg.vehicle.wheel_radius;
  RunMetrics m;
  m.mode_share.assign(dp::kDriveModeCount, 0.0);
  m.gear_share.assign(plant.gears(), 0.0);
  EnergyBalance& b = m.balance;
  double t_total = 0, t_moving_engine = 0, eta_time = 0, t_eta075 = 0;
  const std::size_t n = run.points.size();
  const auto& steps = pb.steps();
  const double eta_h = hyd ? cfg.hpm.gear_efficiency * dl.final_drive_efficiency : 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const dp::OperatingPoint& o = run.points[k];
    const double dt = steps[k].dt_s;
    const double ww = o.speed / Rw, wd = dl.final_drive_ratio * ww;
    m.fuel += o.cost;
    m.distance += o.speed * dt;
    t_total += dt;
    m.mode_share[static_cast<std::size_t>(o.mode)] += dt;
    if (k > 0 && o.gear != run.points[k - 1].gear) ++m.shift_count;
    // energies
    const double pw = o.wheel_torque * ww * dt;
    b.wheel += pw;
    b.brakes += o.brake_torque * ww * dt;
    m.mechanical_brake_energy += o.brake_torque * ww * dt;
    if (o.engine_coupled) {
      const std::size_t g = static_cast<std::size_t>(o.gear - 1);
      const double w_in = wd * dl.gear_ratios[g], eta = dl.gear_efficiencies[g] * dl.final_drive_efficiency;
      const double te = o.engine_torque;
      b.engine += te * o.engine_speed * dt;
      if (te >= 0) {
        b.mesh_losses += te * w_in * (1.0 - eta) * dt;
        b.slip_losses += te * (o.engine_speed - w_in) * dt;
        m.engine_energy += te * o.engine_speed * dt;
      } else {
        b.mesh_losses += -te * w_in * (1.0 / eta - 1.0) * dt;
      }
      if (o.mode != dp::DriveMode::Standstill) {
        m.gear_share[g] += dt;
        t_moving_engine += dt;
      }
    }
    if (hyd && o.hpm_engaged) {
      const double th = o.hpm_torque, wh = o.hpm_speed;
      b.mesh_losses += (th >= 0 ? th * wh * (1.0 - eta_h) : -th * wh * (1.0 / eta_h - 1.0)) * dt;
      b.hydraulic += o.pressure_difference * o.hpm_flow * dt;
      const HpmPoint hp = pb.hpm().evaluate(o.hpm_displacement, o.pressure_difference, wh);
      b.hpm_losses += (hp.torque_loss * std::abs(wh) + std::abs(o.pressure_difference) * std::abs(hp.flow_loss)) * dt;
      if (o.hpm_displacement != 0.0 && o.hpm_efficiency > 0.0) {
        m.hpm_working_time += dt;
        eta_time += o.hpm_efficiency * dt;
        if (o.hpm_efficiency > 0.75) t_eta075 += dt;
      }
    }
    if (o.wheel_torque < 0.0 && o.mode != dp::DriveMode::Standstill) {
      m.braking_energy += -pw;
      // the HPM can brake here (its clutch can close: moving, below its maximum speed), whether or
      // not this run's control engaged it
      if (hyd && pb.hpm().clutch_engaged(o.hpm_speed)) m.braking_energy_hpm_range += -pw;
      if (hyd) m.recovered_energy += std::max(0.0, pb.hpa().energy(run.pressure[k + 1]) - pb.hpa().energy(run.pressure[k]));
    }
  }
  b.residual = b.engine + b.hydraulic - (b.wheel + b.brakes + b.mesh_losses + b.slip_losses + b.hpm_losses);
  b.scale = std::abs(b.engine) + std::abs(b.hydraulic) + std::abs(b.wheel) + b.brakes + b.mesh_losses + b.slip_losses +
            b.hpm_losses;
  m.capped_steps = static_cast<int>(pb.capped_steps().size());
  for (double& s : m.mode_share) s = t_total > 0 ? s / t_total : 0.0;
  for (double& s : m.gear_share) s = t_moving_engine > 0 ? s / t_moving_engine : 0.0;
  m.engine_mean_bsfc = m.engine_energy > 0 ? m.fuel / m.engine_energy : 0.0;
  if (hyd && !run.pressure.empty()) {
    m.p_initial = run.pressure.front();
    m.p_final = run.pressure.back();
    const Accumulator& hpa = pb.hpa();
    m.hpa_energy_change = hpa.energy(m.p_final) - hpa.energy(m.p_initial);
    b.stored_change = m.hpa_energy_change - (lpa_work(cfg.lpa, hpa.oil_volume(m.p_final)) -
                                             lpa_work(cfg.lpa, hpa.oil_volume(m.p_initial)));
    b.hpa_step_defect = -b.stored_change - b.hydraulic;
    m.hpm_mean_efficiency = m.hpm_working_time > 0 ? eta_time / m.hpm_working_time : 0.0;
    m.hpm_eff_above_075_share = m.hpm_working_time > 0 ? t_eta075 / m.hpm_working_time : 0.0;
    m.equivalent_fuel = equivalent_fuel(m.hpa_energy_change, m.hpm_mean_efficiency, m.engine_mean_bsfc);
    m.recovery_rate = m.braking_energy > 0 ? m.recovered_energy / m.braking_energy : 0.0;
    m.recovery_rate_hpm_range =
        m.braking_energy_hpm_range > 0 ? m.recovered_energy / m.braking_energy_hpm_range : 0.0;
  }
  m.fuel_corrected = m.fuel - m.equivalent_fuel;
  return m;
}

}  // namespace hhv::ctl
