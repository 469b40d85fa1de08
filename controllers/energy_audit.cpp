#include "controllers/energy_audit.hpp"

#include <cmath>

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

}  // namespace

StepDissipation step_dissipation(const VehiclePlant& plant, const OperatingPoint& o, double dt) {
  const VehicleConfig& cfg = plant.vehicle();
  const DrivelineParams& dl = cfg.driveline;
  const double ww = o.speed / cfg.vehicle.wheel_radius, wd = dl.final_drive_ratio * ww;
  StepDissipation s;
  s.brakes = o.brake_torque * ww * dt;
  if (o.engine_coupled) {
    const std::size_t g = static_cast<std::size_t>(o.gear - 1);
    const double w_in = wd * dl.gear_ratios[g], eta = dl.gear_efficiencies[g] * dl.final_drive_efficiency;
    const double te = o.engine_torque;
    s.engine = te * o.engine_speed * dt;
    if (te >= 0) {
      s.mesh_losses += te * w_in * (1.0 - eta) * dt;
      s.slip_losses = te * (o.engine_speed - w_in) * dt;
    } else {
      s.mesh_losses += -te * w_in * (1.0 / eta - 1.0) * dt;
    }
  }
  if (plant.has_hydraulics() && o.hpm_engaged) {
    const double eta_h = cfg.hpm.gear_efficiency * dl.final_drive_efficiency;
    const double th = o.hpm_torque, wh = o.hpm_speed;
    s.mesh_losses += (th >= 0 ? th * wh * (1.0 - eta_h) : -th * wh * (1.0 / eta_h - 1.0)) * dt;
    const HpmPoint hp = plant.hpm().evaluate(o.hpm_displacement, o.pressure_difference, wh);
    s.hpm_losses = (hp.torque_loss * std::abs(wh) + std::abs(o.pressure_difference) * std::abs(hp.flow_loss)) * dt;
  }
  return s;
}

double accumulator_stored_energy(const VehiclePlant& plant, double p) {
  const Accumulator& hpa = plant.hpa();
  return hpa.energy(p) - lpa_work(plant.vehicle().lpa, hpa.oil_volume(p));
}

BookkeepingBalance bookkeeping_balance(const VehiclePlant& plant, const Run& run) {
  BookkeepingBalance b;
  const double Rw = plant.vehicle().vehicle.wheel_radius;
  const auto& steps = plant.steps();
  for (std::size_t k = 0; k < run.points.size(); ++k) {
    const OperatingPoint& o = run.points[k];
    const double dt = steps[k].dt_s;
    const StepDissipation s = step_dissipation(plant, o, dt);
    b.engine += s.engine;
    const double ww = o.speed / Rw;
    b.wheel += o.wheel_torque * ww * dt;
    b.brakes += s.brakes;
    b.mesh_losses += s.mesh_losses;
    b.slip_losses += s.slip_losses;
    b.hpm_losses += s.hpm_losses;
    if (plant.has_hydraulics() && o.hpm_engaged) b.hydraulic += o.pressure_difference * o.hpm_flow * dt;
  }
  b.residual = b.engine + b.hydraulic - (b.wheel + b.brakes + b.mesh_losses + b.slip_losses + b.hpm_losses);
  b.scale = std::abs(b.engine) + std::abs(b.hydraulic) + std::abs(b.wheel) + b.brakes + b.mesh_losses + b.slip_losses +
            b.hpm_losses;
  if (plant.has_hydraulics() && !run.pressure.empty()) {
    b.stored_change =
        accumulator_stored_energy(plant, run.pressure.back()) - accumulator_stored_energy(plant, run.pressure.front());
    b.hpa_step_defect = -b.stored_change - b.hydraulic;
  }
  return b;
}

EnergyAudit energy_audit(const VehiclePlant& plant, const Run& run) {
  EnergyAudit a;
  const std::size_t n = run.points.size();
  if (n == 0) return a;
  const VehicleConfig& cfg = plant.vehicle();
  const double M = cfg.vehicle.mass, Rw = cfg.vehicle.wheel_radius;
  const double M_eq = M + wheel_side_inertia(cfg.vehicle, cfg.driveline) / (Rw * Rw);
  const auto& steps = plant.steps();
  const double idle = plant.engine().idle_speed();
  for (std::size_t k = 0; k < n; ++k) {
    const OperatingPoint& o = run.points[k];
    const CycleStep& st = steps[k];
    const double dt = st.dt_s, v = st.mean_speed_mps;
    const StepDissipation s = step_dissipation(plant, o, dt);
    a.engine_shaft_work += s.engine;
    a.transition_work += o.transition_work;
    a.capped_kinetic_shortfall += M_eq * (st.accel_mps2 - plant.accel(k)) * v * dt;
    if (k > 0) {  // where a capped step breaks the followed trace, the switched inertias jump with it
      const Mode m = VehiclePlant::mode_of(run.points[k - 1]);
      const double v_end_before = steps[k - 1].mean_speed_mps + 0.5 * plant.accel(k - 1) * steps[k - 1].dt_s;
      const double v_start = v - 0.5 * plant.accel(k) * dt;
      if (v_start != v_end_before)
        a.capped_rotating_shortfall +=
            plant.switched_rotating_energy(m, v_end_before) - plant.switched_rotating_energy(m, v_start);
    }
    a.road_load_work += road_load_force(cfg.vehicle, M, v) * v * dt;
    a.mechanical_brake_work += s.brakes;
    a.mesh_losses += s.mesh_losses;
    a.slip_losses += s.slip_losses;
    a.hpm_losses += s.hpm_losses;
    a.transition_loss += o.transition_loss;
    if (o.engine_coupled && o.fuel_rate == 0.0 && o.engine_speed > idle)
      a.engine_motoring_deficit += (o.engine_torque - plant.engine().drag_torque(o.engine_speed)) * o.engine_speed * dt;
  }
  const double v_start = steps.front().v0_mps, v_end = steps[n - 1].v1_mps;
  a.kinetic_energy_change = 0.5 * M_eq * (v_end * v_end - v_start * v_start) - a.capped_kinetic_shortfall;
  const double v_first = steps.front().mean_speed_mps - 0.5 * plant.accel(0) * steps.front().dt_s;
  const double v_last = steps[n - 1].mean_speed_mps + 0.5 * plant.accel(n - 1) * steps[n - 1].dt_s;
  a.rotating_energy_change = plant.switched_rotating_energy(VehiclePlant::mode_of(run.points[n - 1]), v_last) -
                             plant.switched_rotating_energy(VehiclePlant::mode_of(run.points[0]), v_first) +
                             a.capped_rotating_shortfall;
  if (plant.has_hydraulics() && run.pressure.size() > n)
    a.accumulator_release =
        accumulator_stored_energy(plant, run.pressure.front()) - accumulator_stored_energy(plant, run.pressure[n]);
  a.sources = a.engine_shaft_work + a.transition_work + a.accumulator_release;
  a.sinks = a.kinetic_energy_change + a.rotating_energy_change + a.road_load_work + a.mechanical_brake_work +
            a.mesh_losses + a.slip_losses + a.hpm_losses + a.transition_loss;
  a.residual = a.sources - a.sinks;
  a.energy_cycled =
      0.5 * (std::abs(a.engine_shaft_work) + std::abs(a.transition_work) + std::abs(a.accumulator_release) +
             std::abs(a.kinetic_energy_change) + std::abs(a.rotating_energy_change) + std::abs(a.road_load_work) +
             a.mechanical_brake_work + a.mesh_losses + a.slip_losses + a.hpm_losses + std::abs(a.transition_loss));
  a.residual_relative = a.energy_cycled > 0 ? a.residual / a.energy_cycled : 0.0;
  return a;
}

NamedValues bookkeeping_values(const BookkeepingBalance& b) {
  const auto kWh = [](double J) { return units::J_to_kWh(J); };
  return {{"engine", kWh(b.engine)},
          {"hydraulic", kWh(b.hydraulic)},
          {"wheel", kWh(b.wheel)},
          {"brakes", kWh(b.brakes)},
          {"mesh_losses", kWh(b.mesh_losses)},
          {"slip_losses", kWh(b.slip_losses)},
          {"hpm_losses", kWh(b.hpm_losses)},
          {"residual", kWh(b.residual)},
          {"stored_change", kWh(b.stored_change)},
          {"hpa_step_defect", kWh(b.hpa_step_defect)}};
}

NamedValues energy_audit_values(const EnergyAudit& a) {
  const auto kWh = [](double J) { return units::J_to_kWh(J); };
  return {{"engine_shaft_work_kWh", kWh(a.engine_shaft_work)},
          {"transition_work_kWh", kWh(a.transition_work)},
          {"accumulator_release_kWh", kWh(a.accumulator_release)},
          {"kinetic_energy_change_kWh", kWh(a.kinetic_energy_change)},
          {"capped_kinetic_shortfall_kWh", kWh(a.capped_kinetic_shortfall)},
          {"capped_rotating_shortfall_kWh", kWh(a.capped_rotating_shortfall)},
          {"rotating_energy_change_kWh", kWh(a.rotating_energy_change)},
          {"road_load_work_kWh", kWh(a.road_load_work)},
          {"mechanical_brake_work_kWh", kWh(a.mechanical_brake_work)},
          {"mesh_losses_kWh", kWh(a.mesh_losses)},
          {"slip_losses_kWh", kWh(a.slip_losses)},
          {"hpm_losses_kWh", kWh(a.hpm_losses)},
          {"transition_loss_kWh", kWh(a.transition_loss)},
          {"sources_kWh", kWh(a.sources)},
          {"sinks_kWh", kWh(a.sinks)},
          {"residual_kWh", kWh(a.residual)},
          {"energy_cycled_kWh", kWh(a.energy_cycled)},
          {"residual_relative", a.residual_relative},
          {"engine_motoring_deficit_kWh", kWh(a.engine_motoring_deficit)}};
}

}  // namespace hhv::ctl
