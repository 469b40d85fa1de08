// One DP run of a ch. 7 vehicle (CEV, IEV or IHV; core/plant/ev_plant.hpp, dp/problems/ev_problem.hpp)
// and its evaluation: the optimal trajectory replayed through the plant into per-step signals, the
// reported figures, and an energy audit from independent quantities that can fail:
//
//   battery energy drawn (exact, Q ∫U_oc dSoC between the end SoCs)
//     = ΔKE (from the cycle's end speeds) + road-load work (eq 2.2 along the cycle)
//     + friction-brake work + machine, reducer/gear, hydraulic-unit and battery (I²R, coulombic)
//       losses + the accumulators' exact stored-energy change (eq 2.16 with the LPA) + auxiliaries.
//
// Its residual is zero only if no model creates or loses energy outside these terms (the battery's
// chemical power U_oc(SoC_k) I over a step differs from the exact ∫U_oc dQ by O(ΔSoC²)).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "controllers/simulator.hpp"
#include "core/plant/ev_plant.hpp"
#include "dp/problems/ev_problem.hpp"

namespace hhv::ctl {

struct EvRunOptions {
  dp::EvProblemOptions ev;            ///< CEV and IEV grids
  dp::IhvProblemOptions ihv;          ///< IHV grids
  double soc_initial = -1.0;          ///< −1: the battery's soc_initial
  double pressure_initial = -1.0;     ///< Pa; −1: the HPA's pressure_initial
  double pressure_final_tolerance = 0.2e6;  ///< Pa: the HPA ends within ± this of its start (hard window;
                                            ///< widened to one pressure grid spacing if smaller)
  int threads = 0;                    ///< OpenMP threads (0 = default); results do not depend on it
  /// The DP's progress callback (dp::DpOptions::progress); empty for none.
  std::function<void(std::size_t, std::size_t)> progress;
  void validate() const;
};

/// The energy terms of the audit, J.
struct EvEnergyAudit {
  double battery = 0.0;            ///< chemical energy drawn (exact, from the end SoCs)
  double kinetic = 0.0;            ///< ΔKE from the cycle
  double road_load = 0.0;          ///< eq (2.2) along the cycle
  double brakes = 0.0;             ///< friction brakes
  double machine_losses = 0.0;     ///< electric machines (and inverters)
  double transmission_losses = 0.0;///< reducers and IHM gears
  double hydraulic_losses = 0.0;   ///< IHMs and CHM
  double battery_losses = 0.0;     ///< I²R and coulombic
  double hydraulic_storage = 0.0;  ///< E_HPA − W_LPA change, exact from the end pressures
  double auxiliaries = 0.0;
  double residual = 0.0;           ///< battery − all the others
  double energy_cycled = 0.0;      ///< Σ |battery energy| + Σ |hydraulic storage change| over the steps
  double residual_relative() const { return energy_cycled > 0.0 ? residual / energy_cycled : 0.0; }
};

/// One step of the optimal run (SI; `machine_*` front/rear are the CEMs or IEMs, or the IHMs).
struct EvStepRecord {
  double time = 0.0, speed = 0.0;
  double soc = 0.0, pressure = 0.0;     ///< at the step's start
  double battery_power = 0.0, battery_current = 0.0;
  double rear_share = 0.0;              ///< CEV/IEV; the IHM split index for the IHV
  double front_speed = 0.0, front_torque = 0.0, rear_speed = 0.0, rear_torque = 0.0;  ///< per machine
  double front_power = 0.0, rear_power = 0.0;  ///< W, electric (CEV/IEV) or hydraulic Δp q (IHV), per axle
  double cem_speed = 0.0, cem_torque = 0.0;    ///< IHV
  double chm_speed = 0.0, chm_torque = 0.0, chm_displacement = 0.0, chm_flow = 0.0;
  double oil_volume_in = 0.0;                  ///< m³ over the step (IHV)
  double gas_volume = 0.0;                     ///< m³ at the step's start (IHV)
  double brake_power = 0.0;
};

struct EvRun {
  std::string vehicle;
  EvKind kind = EvKind::Cev;
  RunStatus status = RunStatus::kCompleted;
  std::string message;
  std::size_t infeasible_step = 0;
  double energy = 0.0;                  ///< J, battery energy drawn (= audit.battery)
  double distance = 0.0;                ///< m
  double soc_initial = 0.0, soc_final = 0.0;
  double pressure_initial = 0.0, pressure_final = 0.0;  ///< Pa (IHV)
  double pressure_window = 0.0;  ///< Pa, the end window's half-width used (≥ one grid spacing)
  std::vector<EvStepRecord> steps;
  EvEnergyAudit audit;
  std::size_t state_nodes = 0, controls = 0;
  std::uint64_t evaluations = 0;
  double setup_seconds = 0.0, solve_seconds = 0.0;
  int threads = 0;
  bool completed() const { return status == RunStatus::kCompleted; }
  double energy_kWh_per_100km() const;
};

/// Solves the vehicle's DP on its plant and evaluates the optimal run.
/// @throws InputError for bad options (a start outside the grids).
EvRun run_ev_dp(const plant::EvPlant& plant, const EvRunOptions& options);

}  // namespace hhv::ctl
