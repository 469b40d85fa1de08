// The two energy balances of a run, both reported by the one evaluation (controllers/run_evaluation.hpp):
//
// BookkeepingBalance (key bookkeeping_balance_kWh) — the plant's own books, step by step:
//   engine shaft work + Σ Δp·q·Δt the HPM takes from the accumulators (the plant's step, at the
//   step's start pressure) = Σ T_w ω_w Δt (the demand the plant computed, with its per-step δ) +
//   mechanical braking + mesh, slip and HPM losses. Its residual is an identity of the plant's torque
//   allocation (engine + HPM − brakes = demand at every step) and cannot see energy the plant
//   creates; it stays because it localizes a failure of the audit: a non-zero bookkeeping residual
//   is a torque-allocation bug, hpa_step_defect (= −Δ stored energy, exact − the plant's hydraulic
//   work) is the accumulator step's integration error.
//
// EnergyAudit (key energy_audit) — conservation of energy from quantities the plant's per-step
// demand does not produce (J over the run; the summary reports kWh):
//   sources  engine_shaft_work       Σ T_e ω_e Δt (net: motoring counts negative)
//            transition_work         Σ OperatingPoint::transition_work (clutch and gear transitions)
//            accumulator_release     −[S(p_last) − S(p_first)], S(p) = E_HPA(p) − W_LPA(V_oil(p)):
//                                    the exact stored energy, eq (2.16) and the LPA gas, from the
//                                    run's first and last pressures (not a sum over the steps)
//   sinks    kinetic_energy_change   ½ M_eq (v_end² − v_start²) from the cycle's first and last speeds,
//                                    M_eq = M + wheel_side_inertia / R_w² (wheels, driveshaft, final
//                                    drive: the inertias that always turn with the wheels), less
//                                    capped_kinetic_shortfall = Σ over the steps cap_demand lowered of
//                                    M_eq (a_cycle − a_k) v_k Δt: the followed trace's kinetic energy
//            rotating_energy_change  E_rot(last step) − E_rot(first step) of the switched inertias
//                                    (VehiclePlant::switched_rotating_energy: the engine group at
//                                    max(i_g i_f ω_w, idle) while coupled, idling or standing while
//                                    declutched, J_h at i_h i_f ω_w while the HPM clutch is closed),
//                                    at the followed speed of the run's start and end (v_k ∓ a_k Δt/2),
//                                    plus capped_rotating_shortfall = Σ over the step boundaries a
//                                    capped step breaks of E_rot(mode before, v end before) −
//                                    E_rot(mode before, v start after): the jump the broken trace
//                                    gives the switched inertias, which no step does
//            road_load_work          Σ F_L(v_k) v_k Δt, core road_load_force at the step's mean speed
//            mechanical_brake_work   Σ T_bm ω_w Δt
//            mesh_losses, slip_losses, hpm_losses   each from its model (step_dissipation below; the
//                                    same values as the bookkeeping balance's)
//            transition_loss         Σ OperatingPoint::transition_loss
//   residual = sources − sinks (< 0: the run's sinks took energy no source supplied, the plant created it;
//   > 0: energy vanished unbooked).
//   energy_cycled = ½ Σ of the magnitudes of all the terms above (sources and sinks, the shortfall
//   counted inside kinetic_energy_change): for a run that balances with every term of its usual
//   sign this is the sources' total; it stays meaningful for a coast-down, whose only source is the
//   kinetic energy. residual_relative = residual / energy_cycled (0 when nothing is cycled).
//   engine_motoring_deficit  Σ over the coupled fuel-cut steps (engine clutch closed, no fuel, above
//                            idle) of (T_e − T_drag(ω_e)) ω_e Δt: the friction a fuel-cut engine did
//                            not pay. Not part of the residual (T_e is what the sum counts), so a
//                            separate check: it must be 0.
//
// Relation on the same run: audit residual = bookkeeping residual + hpa_step_defect + Σ transition_work
// − Σ transition_loss + [Σ T_w ω_w Δt − (kinetic_energy_change + rotating_energy_change +
// road_load_work)], the bracket being the rotating energy the per-step δ does not carry across
// gear changes and clutch transitions. The followed trace: the cycle's speeds with the plant's
// (capped) accelerations; the capped steps keep the cycle's mean speed, so the kinetic energy
// cap_demand withholds is never paid back (capped_kinetic_shortfall shows it; it is not a residual).
#pragma once

#include "controllers/simulator.hpp"
#include "core/summary.hpp"

namespace hhv::ctl {

/// J one operating point dissipates or the engine delivers over a step of dt seconds, each from
/// its model: the one definition both balances sum.
struct StepDissipation {
  double engine = 0;       ///< engine shaft work T_e ω_e Δt (net, motoring negative)
  double brakes = 0;       ///< mechanical brakes, T_bm ω_w Δt
  double mesh_losses = 0;  ///< gearbox, final drive and HPM gear (core/vehicle.hpp efficiency convention)
  double slip_losses = 0;  ///< engine clutch slipping at idle (launch): T_e (ω_e − ω_gear) Δt
  double hpm_losses = 0;   ///< HPM torque and flow losses, T_loss |ω| + |Δp| |Q_loss| at the point's Δp
};
StepDissipation step_dissipation(const VehiclePlant& plant, const OperatingPoint& o, double dt);

/// J, S(p) = E_HPA(p) − W_LPA(V_oil(p)): the accumulators' stored energy at HPA pressure p [Pa].
double accumulator_stored_energy(const VehiclePlant& plant, double p);

struct BookkeepingBalance {    ///< J over the run (file comment)
  double engine = 0;           ///< engine shaft work (net, motoring counted negative)
  double hydraulic = 0;        ///< Σ Δp·q·Δt taken by the HPM from the accumulators (net)
  double wheel = 0;            ///< Σ T_w ω_w Δt (net demand at the wheels)
  double brakes = 0;           ///< mechanical braking
  double mesh_losses = 0;      ///< gearbox, final drive and HPM gear
  double slip_losses = 0;      ///< engine clutch slipping at idle (launch)
  double hpm_losses = 0;       ///< HPM torque and flow losses
  double residual = 0;         ///< engine + hydraulic − (wheel + brakes + losses)
  double scale = 0;            ///< Σ of the magnitudes of the flows (for a relative residual)
  double stored_change = 0;    ///< exact Δ(E_HPA − W_LPA) over the run (eq 2.16 and the LPA gas)
  double hpa_step_defect = 0;  ///< −stored_change − hydraulic
};

struct EnergyAudit {  ///< J over the run (file comment)
  double engine_shaft_work = 0, transition_work = 0, accumulator_release = 0;
  double kinetic_energy_change = 0, capped_kinetic_shortfall = 0, rotating_energy_change = 0;
  double capped_rotating_shortfall = 0;  ///< the switched inertias' share of the capped trace's jumps
  double road_load_work = 0, mechanical_brake_work = 0;
  double mesh_losses = 0, slip_losses = 0, hpm_losses = 0, transition_loss = 0;
  double sources = 0, sinks = 0, residual = 0, energy_cycled = 0;
  double residual_relative = 0;  ///< 1
  double engine_motoring_deficit = 0;
};

/// The balances of a completed run on its plant (Run::pressure of points + 1 entries).
BookkeepingBalance bookkeeping_balance(const VehiclePlant& plant, const Run& run);
EnergyAudit energy_audit(const VehiclePlant& plant, const Run& run);

/// The summary's values: bookkeeping_balance_kWh's entries in kWh; energy_audit's with their unit in
/// each name (…_kWh, residual_relative in 1).
NamedValues bookkeeping_values(const BookkeepingBalance& b);
NamedValues energy_audit_values(const EnergyAudit& a);

}  // namespace hhv::ctl
