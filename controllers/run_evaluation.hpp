// The one evaluation of a run, whatever produced it (the DP's trajectory through run_from_dp, the
// rule-based EMS or any Strategy through simulate): every figure a command, a study or a design
// point reports about a run is computed here, once, and named here, once (add_run_summary()).
//
// Definitions (all over the run's steps; "moving" = every step but standstill, Fig. 3.2):
//   fuel_g                 Σ fuel of the steps (the plant's, eq 3.1).
//   fuel_corrected_g       fuel less the equivalent fuel of the HPA energy left at the end, eq (3.17),
//                          with the run's mean HPM efficiency and mean BSFC (below): what strategies
//                          ending at different pressures are compared by (Table 3.1).
//   fuel_L_per_100km       fuel_corrected_g as diesel volume (core/units.hpp density) per distance.
//   distance_km            Σ mean speed · Δt of the steps.
//   hpa_energy_change_kWh  E_HPA(p_final) − E_HPA(p_initial), eq (2.16).
//   hpm_mean_efficiency    time average of η over the steps the HPM works (x ≠ 0, η > 0).
//   hpm_eff_above_075_share share of that time with η > 0.75 (Fig. 3.15).
//   engine_energy_kWh      positive engine shaft work; engine_mean_bsfc_g_per_kWh = fuel / it.
//   hpm_shaft_energy_out/in_kWh  HPM shaft work delivered (motoring) / absorbed (pumping).
//   braking_energy_kWh     −T_w ω_w Δt over the moving steps with a negative wheel demand.
//   recovered_energy_kWh   the HPA's energy gain over those steps; recovery_rate = recovered /
//                          braking (§3.5). *_hpm_range: the same over the braking steps the HPM can
//                          brake at all (its clutch can close: moving, below its maximum speed).
//   mechanical_brake_energy_kWh  brake torque · ω_w · Δt.
//   shift_count            gear changes between consecutive moving steps (standstill keeps the gear).
//   mode_share             share of the run's time per DriveMode.
//   gear_share             per gear, share of the moving time with the engine coupled.
//   capped_steps           steps whose acceleration the plant capped (PlantOptions::cap_demand).
//   bookkeeping_balance_kWh  the plant's own energy books (controllers/energy_audit.hpp): an identity
//                          of its torque allocation, kept to localize a failure of the audit.
//   energy_audit           conservation of energy from independent quantities (engine shaft work,
//                          transitions, the accumulators' exact stored energy against the cycle's
//                          kinetic energy, switched inertias, road load, brakes and losses), its
//                          residual and engine_motoring_deficit (controllers/energy_audit.hpp).
#pragma once

#include <vector>

#include "controllers/energy_audit.hpp"
#include "controllers/plant_names.hpp"
#include "controllers/simulator.hpp"
#include "core/summary.hpp"

namespace hhv::ctl {

/// SI units (kg, m, J, Pa, s); the summary keys of the header convert them.
struct RunMetrics {
  double fuel = 0;
  double distance = 0;
  double p_initial = 0, p_final = 0;
  double hpa_energy_change = 0;
  double hpm_mean_efficiency = 0;
  double hpm_working_time = 0;
  double hpm_eff_above_075_share = 0;
  double engine_energy = 0;
  double engine_mean_bsfc = 0;  ///< kg/J
  double hpm_shaft_energy_out = 0, hpm_shaft_energy_in = 0;
  double equivalent_fuel = 0;
  double fuel_corrected = 0;
  double braking_energy = 0;
  double recovered_energy = 0;
  double recovery_rate = 0;
  double braking_energy_hpm_range = 0;
  double recovery_rate_hpm_range = 0;
  double mechanical_brake_energy = 0;
  int shift_count = 0;
  int capped_steps = 0;
  std::vector<double> mode_share;  ///< kDriveModeCount
  std::vector<double> gear_share;  ///< per gear
  BookkeepingBalance bookkeeping;
  EnergyAudit audit;
};

/// The metrics of a completed run on its plant.
RunMetrics evaluate_run(const VehiclePlant& plant, const Run& run);

/// The keys of the header, in that order (PHHV-only keys only for a vehicle with hydraulics).
void add_run_summary(Summary& summary, const RunMetrics& metrics, bool hydraulics);

}  // namespace hhv::ctl
