// Vehicle power analysis over a driving cycle (thesis §2.3.1, Fig. 2.6): what the wheels demand
// and what the HPM would have to supply on the driveshaft, the basis of the HPM sizing.
//
// Per cycle step k (core/drive_cycle.hpp CycleStep: mean speed v̄, acceleration a):
//   F_k = δ M a_k + F_road(v̄_k)            eq (2.1) with eq (2.2), no grade
//   T_wheel = F_k R_w,   P_wheel = F_k v̄_k
//   T_driveshaft = T_wheel / (i_f η_f) when driving (× η_f when braking)  — what a driveshaft
//   machine must give; T_hpm = T_driveshaft / (i_h η_h), n_hpm = v̄ i_f i_h / R_w.
// δ is that of hydraulic driving (engine declutched, HPM engaged, AMT in 1st), the case the HPM
// is sized for; traction energy = Σ max(P,0) Δt, braking energy = Σ max(−P,0) Δt at the wheels.
#pragma once

#include <vector>

#include "core/drive_cycle.hpp"
#include "core/summary.hpp"
#include "core/vehicle_config.hpp"

namespace hhv {

struct PowerAnalysisOptions {
  /// Power threshold for the "share of time above" figure (the thesis: mostly below 100 kW).
  double power_threshold_W = 100e3;
  /// Torque the HPM can give on its shaft, for the "share of demand it covers" figures; 0 = skip.
  double hpm_max_torque_Nm = 0.0;
};

struct PowerAnalysis {
  // Per-step series (cycle steps, i.e. samples − 1 entries).
  std::vector<double> time_s, speed_mps, accel_mps2;
  std::vector<double> wheel_force_N, wheel_torque_Nm, wheel_power_W;
  std::vector<double> driveshaft_torque_Nm, hpm_torque_Nm, hpm_speed_rad_per_s;

  double inertia_factor = 1.0;
  double duration_s = 0.0, distance_m = 0.0;
  double max_wheel_power_W = 0.0, max_wheel_torque_Nm = 0.0, min_wheel_torque_Nm = 0.0;
  double max_hpm_torque_Nm = 0.0, max_hpm_speed_rad_per_s = 0.0;
  double traction_energy_J = 0.0, braking_energy_J = 0.0;
  double share_above_power_threshold = 0.0;  ///< of driving time (P > 0)
  double traction_power_p50_W = 0.0, traction_power_p90_W = 0.0, traction_power_p95_W = 0.0,
         traction_power_p99_W = 0.0;  ///< percentiles of P over driving steps
  double hpm_torque_coverage = 0.0;   ///< share of driving steps whose HPM torque ≤ max (if given)
  double hpm_braking_coverage = 0.0;  ///< same for braking steps (|T| ≤ max)

  Summary summary(const PowerAnalysisOptions& options) const;
};

/// @throws InputError if the mass is not positive.
PowerAnalysis analyse_power(const VehicleConfig& vehicle, const DriveCycle& cycle,
                            const PowerAnalysisOptions& options = {});

/// The p-th percentile (0 ≤ p ≤ 100) by linear interpolation between order statistics; 0 if empty.
double percentile(std::vector<double> values, double p);

}  // namespace hhv
