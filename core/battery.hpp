// Traction battery: an internal-resistance pack of measured modules (thesis §7.3.2, eq (7.2)).
//
// The pack is n_s modules in series times n_p such strings in parallel. Each module is given by
// tables at one temperature (the thesis calibrates at 25 °C): open-circuit voltage U_oc(SoC) and
// internal resistance R(SoC), one for discharge and one for charge, linear in SoC between the
// table points (held at the end values outside them), and its capacity Q. Scaled to the pack:
//   U_oc,pack = n_s·U_oc,module,   R_pack = (n_s/n_p)·R_module,   Q_pack = n_p·Q_module.
//
// At terminal power P (+ discharge) the current follows from P = U_oc·I − R·I², the root that
// tends to P/U_oc for small P, eq (7.2):
//   I = (U_oc − √(U_oc² − 4RP)) / (2R) = 2P / (U_oc + √(U_oc² − 4RP))     (the second form has no
//   cancellation at small P),   R = R_dis for P ≥ 0, R_chg for P < 0,
//   dSoC/dt = −I/Q (discharge),  −η_c·I/Q (charge: the coulombic efficiency η_c of the module's
//   data applies to the charging current, so only η_c of it is stored).
// U_oc² < 4RP is a power the pack cannot deliver at any current: the step is infeasible (never NaN).
//
// Energy bookkeeping (sign + = out of the chemistry):
//   chemical power  P_chem = U_oc·I           discharge, = P + I²R
//                           = U_oc·I·η_c      charge (negative: stored), = P + I²R + U_oc·|I|·(1 − η_c)
//   loss            P_chem − P ≥ 0
// and the chemical energy between two SoC values is Q·∫U_oc dSoC, exact for the piecewise-linear
// U_oc (stored_energy_between), so the stored-energy change of a step equals −P_chem·Δt for
// an exact SoC integration.
//
// The module data are ADVISOR-style tables (../shared/data/batteries/, e.g. the NREL/Saft 6 Ah
// Li-ion 3-cell module ESS_LI7): a TOML naming two CSVs, one with per-SoC rows per temperature,
// one with capacity and coulombic efficiency per temperature (load_battery_module).
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace hhv {

/// One module's (or cell's) measured tables at one temperature.
struct BatteryModuleData {
  std::string name;                     // the data file's stem, e.g. "advisor_ESS_LI7_saft_liion"
  std::vector<double> soc;              // strictly increasing, in [0, 1]
  std::vector<double> voc_V;            // open-circuit voltage per soc point
  std::vector<double> r_discharge_ohm;  // per soc point
  std::vector<double> r_charge_ohm;     // per soc point
  double capacity_Ah = 0;               // at that temperature
  double coulombic_efficiency = 1;      // applied to charging current
  double mass_kg = 0;

  /// @throws InputError naming the module and the rule (sizes, soc increasing in [0, 1], U_oc > 0,
  ///         R > 0, capacity > 0, η_c in (0, 1], mass ≥ 0).
  void validate() const;
};

/// Reads the ADVISOR-style module TOML + its two CSVs (e.g. advisor_ESS_LI7_saft_liion), the rows
/// of the temperature asked for. The module columns (voc_module_V, r_dis_module_ohm,
/// r_chg_module_ohm) are read when present, else the cell columns; mass from module_mass_kg.
/// @throws InputError naming the file: missing file or column, or no row at that temperature
///         (listing the temperatures there are).
BatteryModuleData load_battery_module(const std::filesystem::path& toml_file, double temperature_C = 25.0);

/// Finds "<name>.toml" along the data path (core/data_path.hpp, sub-folder "batteries"); a path
/// is returned as is. @throws InputError for an unknown name, listing the ones available.
std::filesystem::path find_battery_module(const std::string& name, const std::filesystem::path& data_dir = {});

/// The pack's configuration. TOML section [battery]; SI inside, comments name the keys.
struct BatteryPackParams {
  std::string module = "advisor_ESS_LI7_saft_liion";  // battery.module (name along the data path, or a path)
  int modules_in_series = 1;                          // battery.modules_in_series (n_s ≥ 1)
  int strings_in_parallel = 1;                        // battery.strings_in_parallel (n_p ≥ 1)
  double soc_min = 0.2;                               // battery.soc_min (fraction)
  double soc_max = 0.95;                              // battery.soc_max (fraction)
  double soc_initial = 0.9;                           // battery.soc_initial (fraction, in [soc_min, soc_max])
  double power_discharge_max = 300e3;                 // battery.power_discharge_max_kW (W inside, > 0)
  double power_charge_max = 150e3;                    // battery.power_charge_max_kW (W inside, > 0: a magnitude)
  double temperature_C = 25;                          // battery.temperature_C (which rows of the module tables)

  /// @throws ParameterError naming the key, its value and the rule, e.g.
  ///         "battery.soc_min = 0.9 must be < battery.soc_max = 0.8".
  void validate() const;
  bool operator==(const BatteryPackParams&) const = default;
};

/// One operating point at terminal power P (W, + = discharge).
struct BatteryStep {
  bool feasible = false;      // false when U_oc² < 4RP (power beyond the pack) or beyond the power limits
  double current_A = 0;       // + discharge
  double soc_rate = 0;        // 1/s, eq (7.2) (coulombic efficiency on charge)
  double chemical_power = 0;  // W, U_oc·I (+ drawn from the chemistry; on charge U_oc·I·η_c)
  double loss = 0;            // W, I²R (+ coulombic loss on charge), ≥ 0
};

/// The pack model: immutable, every member a pure function (thread-safe).
/// Eq (7.2): the current (+ discharge) for terminal power p at open-circuit voltage u and resistance
/// r, I = (U − √(U² − 4RP))/(2R) in its cancellation-free form 2P/(U + √(U² − 4RP)); false (and I
/// untouched) when U² < 4RP, the power beyond the pack. The one definition BatteryPack::evaluate()
/// and the DP's hot loop (dp/problems/ev_problem.hpp) share.
inline bool battery_current(double u, double r, double p, double& i) noexcept {
  const double disc = u * u - 4.0 * r * p;
  if (!(disc >= 0.0)) return false;
  i = 2.0 * p / (u + std::sqrt(disc));
  return true;
}

class BatteryPack {
 public:
  /// @throws InputError if module.validate() or params.validate() fails.
  BatteryPack(const BatteryModuleData& module, const BatteryPackParams& params);

  const BatteryPackParams& params() const { return params_; }
  const BatteryModuleData& module() const { return module_; }
  /// V, pack open-circuit voltage, linear in soc between table points (end values held outside).
  double open_circuit_voltage(double soc) const noexcept;
  /// Ω, pack resistance (n_s/n_p × module), the charge or the discharge table.
  double resistance(double soc, bool charging) const noexcept;
  /// A·s, pack charge capacity n_p·Q_module.
  double capacity_As() const noexcept { return capacity_As_; }
  /// J, ∫U_oc dQ over soc 0..1.
  double energy_capacity() const noexcept { return stored_energy_between(0.0, 1.0); }
  /// kg, n_s·n_p module masses (cells and module hardware of the data only; no pack structure).
  double mass() const noexcept;
  /// Eq (7.2): I = (U − √(U² − 4RP)) / (2R), R = R_dis or R_chg by the sign of P. SoC outside
  /// [0, 1] is evaluated with the end values of the tables (the caller bounds the SoC).
  BatteryStep evaluate(double soc, double power_terminal) const noexcept;
  /// J, chemical energy between two SoC values, Q·∫U_oc dSoC from soc_from to soc_to (closed form
  /// for the piecewise-linear U_oc; negative when soc_to < soc_from).
  double stored_energy_between(double soc_from, double soc_to) const noexcept;

 private:
  double primitive(double soc) const noexcept;  // V, ∫_0^soc U_oc,pack dSoC

  BatteryModuleData module_;
  BatteryPackParams params_;
  double capacity_As_ = 0.0;
  std::vector<double> primitive_at_node_;  // ∫_{soc[0]}^{soc[i]} U_oc,pack dSoC
};

/// Loads the module named by params.module at params.temperature_C and builds the pack.
BatteryPack make_battery_pack(const BatteryPackParams& params, const std::filesystem::path& data_dir = {});

}  // namespace hhv
