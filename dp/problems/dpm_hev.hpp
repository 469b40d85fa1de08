// DPM's standard HEV example on hhv's generic DP engine (docs/porting-from-dpm.md).
//
// Source: the example model hev.m of the ETH Zurich DPM function (Sundström & Guzzella, "A generic
// dynamic programming Matlab function", IEEE CCA 2009; v1.1.x), as described in
// ../shared/data/dpm_hev_example/PROBLEM.md, with its tables in the same folder (PROVENANCE.md §5).
// A parallel hybrid car on the Japanese 10-15 cycle (661 stages of Ts = 1 s); state x = battery
// state of charge (SoC, fraction); control u = torque split in [-1, 1] (u = 1: motor only; u < 0:
// the engine also charges the battery); exogenous inputs per stage (DPM's W): speed, acceleration,
// gear. Stage cost: fuel mass (kg).
//
// One stage (SI throughout):
//   wheel      ω_w = v / 0.3, ω̇_w = a / 0.3, T_w = 0.3 (144 + 0.48 v² + 1800 a)
//   gearbox    r = [17 9.6 6.3 4.6 3.7 3.5][gear], ω = r ω_w, ω̇ = r ω̇_w,
//              T_g = T_w / (0.95 r) if T_w > 0 else 0.95 T_w / r
//   split      T_tot = T_e0 [u ≠ 1] + T_m0 + T_g, T_e0 = 0.14 ω̇ + T_drag(clamp(ω, 112, 503)),
//              T_m0 = 0.03 ω̇; T_e = (1 − u) T_tot if T_tot > 0, T_b = (1 − u) T_tot if T_tot ≤ 0,
//              T_m = u T_tot (all 0 at ω = 0); infeasible if T_e > 0 at ω < 100 or T_m > 0 at T_tot < 0
//   engine     ṁ = T_e ω / (η_e(ω) 42.5 MJ/kg); infeasible if T_e > T_e,max(ω)
//   motor      η_m(ω, |T_m|) (1 at ω = 0; infeasible off the map or above the torque limit);
//              P_m = ω T_m η_m if T_m < 0 else ω T_m / η_m
//   battery    I = e (V − √(V² − 4 R P_m)) / (2 R), e = 1 (P_m > 0) or 0.9, R = R_dis or R_chg(SoC),
//              V = V_oc(SoC); SoC⁺ = SoC − I / (6 Ah); infeasible if V² < 4 R P_m, I > 100 A or
//              I < −125 A
//
// Structure used (the point of the port): everything up to P_m depends on the stage and the
// control only, not on the SoC, so prepare_step() tabulates the fuel, P_m and feasibility once per
// stage on the control grid; the battery parameters are tabulated once on the SoC grid nodes. The
// hot loop evaluate() is then one square root and one division per (SoC, u) point, branch-free over
// contiguous arrays. At standstill (ω = 0) every u gives the same result, so only u = 0 is kept there
// (the others are marked infeasible); the optimum is unchanged.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/table.hpp"
#include "dp/grid.hpp"
#include "dp/problem.hpp"
#include "dp/solver.hpp"

namespace hhv::dp {

/// The example's data, read from the folder of PROBLEM.md (never copied into the repository).
struct DpmHevData {
  std::filesystem::path folder;    ///< where the tables were found
  std::vector<double> speed_mps;   ///< per stage
  std::vector<double> accel_mps2;  ///< per stage
  std::vector<int> gear;           ///< per stage, 1..6 (0 = neutral)
  Table1 engine_drag_torque_Nm;    ///< over ω (rad/s), clamped to the table's range
  Table1 engine_efficiency;        ///< over ω, linearly extrapolated
  Table1 engine_max_torque_Nm;     ///< over ω, linearly extrapolated
  Table2 motor_efficiency;         ///< over (ω, |T_m|); off the map is infeasible
  Table1 motor_max_torque_Nm;      ///< over ω, linearly extrapolated
  Table1 battery_r_discharge_ohm;  ///< over SoC, linearly extrapolated
  Table1 battery_r_charge_ohm;     ///< over SoC, linearly extrapolated
  Table1 battery_v_oc_V;           ///< over SoC, linearly extrapolated
};

/// Where the example's folder is: its file jn1015_stages.csv looked up with core/data_path.hpp
/// (--data-dir first, then HHV_DATA_PATH, data/, ../shared/data; each root and its sub-folder
/// dpm_hev_example/). @param data_dir the --data-dir value, empty for none.
/// @throws InputError listing the places searched when it is not found.
std::filesystem::path find_dpm_hev_folder(const std::filesystem::path& data_dir = {});

/// Reads and checks the five CSV tables of the folder. @throws InputError naming the file and rule.
DpmHevData load_dpm_hev_data(const std::filesystem::path& folder);

/// The grids and the final-state set-up (DPM's example: 61 × 21, SoC in [0.4, 0.7], SoC₀ = 0.55,
/// final SoC in [0.55, 0.56]).
struct DpmHevSetup {
  std::size_t soc_points = 61;  ///< SoC grid points on [soc_min, soc_max]
  std::size_t u_points = 21;    ///< torque-split points on [-1, 1]
  double soc_min = 0.4;
  double soc_max = 0.7;
  double soc_initial = 0.55;
  double soc_final_min = 0.55;
  double soc_final_max = 0.56;
  /// @throws InputError naming the field and rule.
  void validate() const;
};

/// The DpProblem (dp/problem.hpp) of the example.
class DpmHevProblem {
 public:
  /// Per-stage tabulation on the control grid (prepare_step, serial, reused buffers).
  struct StepCache {
    bool standstill = false;          ///< ω = 0: every control is the same, only u = 0 is kept
    std::vector<double> fuel_kg;      ///< per control: stage fuel, +inf when infeasible for any SoC
    std::vector<double> power_W;      ///< per control: motor electric power P_m (> 0 discharges)
    std::vector<double> current_num;  ///< per control: 2 e P_m, numerator of I = 2 e P_m / (V + √(V² − 4 R P_m))
  };

  /// @throws InputError for a bad setup.
  DpmHevProblem(const DpmHevData& data, const DpmHevSetup& setup);

  std::size_t num_steps() const { return data_.speed_mps.size(); }
  const dp::StateGrid& state_grid() const { return states_; }
  const dp::ControlGrid& control_grid() const { return controls_; }
  void prepare_step(std::size_t k, StepCache& cache) const;
  void evaluate(std::size_t k, const StepCache& cache, const dp::SlabView& slab) const;
  /// Off-grid points tabulate V, V², 4 R_dis, 4 R_chg in the scratch.
  std::size_t scratch_size(std::size_t slab_states) const { return 4 * slab_states; }

  std::vector<std::string> signal_names() const;
  void signals(std::size_t k, const StepCache& cache, std::span<const double> x, std::size_t control,
               std::span<double> out) const;

  /// The drivetrain at stage k for torque split u (SoC-independent part), for signals and tests.
  struct Drive {
    double speed_rad_s = 0, engine_torque_Nm = 0, motor_torque_Nm = 0, brake_torque_Nm = 0;
    double fuel_rate_kg_s = 0, motor_power_W = 0;
    bool feasible = true;
  };
  Drive drive(std::size_t k, double u) const;

  const DpmHevData& data() const { return data_; }
  const DpmHevSetup& setup() const { return setup_; }

 private:
  const DpmHevData& data_;
  DpmHevSetup setup_;
  dp::StateGrid states_;
  dp::ControlGrid controls_;
  std::size_t zero_control_ = 0;  // index of u = 0 (nearest)
  // Battery per SoC node: V, V², 4 R_dis, 4 R_chg.
  std::vector<double> v_, v2_, r4_dis_, r4_chg_;
};

/// Final-state handling of the CLI's --final-state.
enum class DpmHevFinalState {
  kLine,    ///< window [0.55, 0.56] with the boundary-line method (DPM's BoundaryMethod 'Line')
  kWindow,  ///< the same window as a hard constraint (+inf outside), plain interpolation
  kMyInf,   ///< DPM without boundary method: no hard window, terminal cost MyInf = 1000 outside it,
            ///< interpolated like any number (what DPM's BoundaryMethod 'none' does)
  kNone,    ///< no final constraint (the battery is simply emptied as far as the grid allows)
};
/// "line", "window", "myinf", "none". @throws InputError listing the valid names.
DpmHevFinalState parse_dpm_hev_final_state(const std::string& name);
const char* to_string(DpmHevFinalState mode);

/// Engine options of a mode (threads: 0 = OpenMP default).
dp::DpOptions dpm_hev_options(const DpmHevSetup& setup, DpmHevFinalState mode, int threads);

/// DPM's MyInf of the example, kg.
inline constexpr double kDpmMyInf = 1000.0;

struct DpmHevRun {
  double fuel_kg = 0;  ///< Σ stage costs of the forward run
  double soc_final = 0;
  double solve_seconds = 0;  ///< backward + forward
  dp::DpResult result;
};

/// Sets up the engine, solves from SoC₀ and returns the run.
/// @throws InfeasibleError when no control sequence meets the constraints.
DpmHevRun solve_dpm_hev(const DpmHevProblem& problem, DpmHevFinalState mode, int threads);

}  // namespace hhv::dp
