// Electric machine with its inverter: torque limits and loss map (thesis §7.3.1, eq (7.1) and (7.3)).
//
// Eq (7.1) gives the torque as a pedal fraction of T_max(ω); eq (7.3) the battery-side power
// P = Tω/η (motoring) or Tω·η (generating) with a combined motor+inverter efficiency map η(ω, T).
// Here the map is held as the loss power it implies,
//   P_loss(ω, |T|) = |T|·ω·(1/η − 1)   at the measured motoring points,
// and both quadrants use the same loss (the usual assumption, also ADVISOR's for maps without a
// generating half):
//   P_elec = T·ω + P_loss(|ω|, |T|)          (+ drawn from the bus, − fed back),
// so motoring reproduces eq (7.3) exactly at the map points and generating returns
// |T|ω − P_loss (≈ |T|ω·η when the loss is small). Linear interpolation of P_loss between map points.
//
// Fill values of ADVISOR maps (the CSV's placeholder column) carry no data, and at T = 0 or ω = 0
// the efficiency is undefined (no mechanical power). loss_power_from_efficiency() therefore builds
// the loss map in three steps:
//   1. a placeholder cell with ω > 0, T > 0 (AC150: isolated 70 % cells, cells above the measured
//      torque range of a speed) takes the loss interpolated linearly in T between the nearest
//      measured cells of its speed row; beyond the last (first) measured cell it is extrapolated
//      linearly from the two nearest, never below (above) that cell's loss;
//   2. the T = 0 row (no-load loss: iron, friction, switching) is extrapolated linearly in T from
//      the two lowest positive torques of each speed, clamped to [0, loss at the lowest torque];
//   3. the ω = 0 column (stall) holds the loss of the lowest positive speed at the same torque:
//      the loss there is mostly copper and conduction loss, which do not fall with speed, so torque
//      at standstill costs power (a linear extrapolation would nearly cancel it: the PM100's lowest
//      rows are a flat 79–81 % that makes the loss ∝ ω).
// A map's torque limit above the top of its torque axis is cut to the axis (AC150: 225 → 220 N·m),
// so nothing is looked up outside the measured map.
//
// Scaling (ElectricMachine(data, power_peak)): the usual linear law in torque at a fixed speed
// range, s = P_new/P_old: torque axis, torque limits, loss power and mass ∝ s, speeds unchanged, so
// η_new(ω, s·T) = η_old(ω, T) and the peak power is s times the data's.
#pragma once

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/table.hpp"

namespace hhv {

/// A machine's measured or derived maps (motoring quadrant as measured).
struct ElectricMachineData {
  std::string name;
  std::vector<double> speed_axis;                // rad/s, from 0, strictly increasing
  std::vector<double> torque_axis;               // N·m, from 0 (motoring), strictly increasing
  std::vector<double> efficiency;                // row-major (speed, torque), combined motor+inverter, (0,1]
  std::vector<double> max_torque_Nm;             // motoring torque limit per speed_axis point
  std::vector<double> max_generating_torque_Nm;  // magnitude (≥ 0) per speed point
  double mass_kg = 0;
  double power_peak = 0;  // W, max over speed of T_max(ω)·ω
  // Additions to the list:
  /// Row-major like `efficiency`: true where the efficiency is a fill value, not data (ADVISOR's
  /// placeholder column). Empty = all data (T = 0 and ω = 0 are derived regardless).
  std::vector<bool> placeholder;
  /// W, row-major like `efficiency`: the loss map the machine uses. Empty = derived from the
  /// efficiency by loss_power_from_efficiency(); the in-wheel motor's physics model fills it.
  std::vector<double> loss_power_W;
  /// False when the data has no generating limit and max_generating_torque_Nm copies the motoring one.
  bool generating_limit_measured = false;

  /// @throws InputError naming the machine and the rule (axes from 0 strictly increasing, sizes,
  ///         efficiency in (0, 1], limits ≥ 0, loss ≥ 0 and finite).
  void validate() const;
};

/// W, the loss map of the header comment's three steps (row-major (speed, torque)).
/// @throws InputError if a speed row has no measured cell at T > 0.
std::vector<double> loss_power_from_efficiency(const ElectricMachineData& data);

/// Reads an ADVISOR machine (TOML with [tables] efficiency_map and max_torque CSVs: UQM PM100,
/// AC150). Only the motoring half (T ≥ 0) of a map is read; the limit columns are the peak
/// (motoring) curve and, when present, max_generating_torque_Nm (its magnitude), interpolated onto
/// the map's speeds. Fills loss_power_W. @throws InputError naming the file and the rule broken.
ElectricMachineData load_advisor_machine(const std::filesystem::path& toml_file);

/// Finds "<name>.toml" along the data path (core/data_path.hpp, sub-folder "electric_machines").
std::filesystem::path find_electric_machine(const std::string& name, const std::filesystem::path& data_dir = {});

/// The machine model: immutable, every member a pure function (thread-safe). Speeds in rad/s at
/// the machine shaft, torques in N·m at the shaft, powers in W.
class ElectricMachine {
 public:
  /// Scaled to peak power `power_peak` (W; 0 = unscaled) by the law of the header comment.
  /// @throws InputError if data.validate() fails or power_peak < 0.
  ElectricMachine(const ElectricMachineData& data, double power_peak = 0);

  const std::string& name() const { return name_; }
  /// s = P_new / P_data (1 unscaled).
  double scale() const { return scale_; }
  /// rad/s, top of the map.
  double speed_max() const { return speed_.back(); }
  /// N·m ≥ 0, motoring limit at |omega| (0 beyond speed_max).
  double max_torque(double omega) const noexcept { return limit(max_torque_, omega); }
  /// N·m ≤ 0, generating limit at |omega| (0 beyond speed_max).
  double min_torque(double omega) const noexcept { return -limit(min_torque_mag_, omega); }
  /// W, peak of T_max(ω)·ω (scaled).
  double power_peak() const { return power_peak_; }
  /// kg, the data's mass × s.
  double mass() const { return mass_; }

  /// W at the terminals for shaft torque T at speed ω (+ drawn, − generated), eq (7.3) with the
  /// same loss in both quadrants: T·ω + P_loss(|ω|, |T|); at ω = 0 the stall loss. +inf when
  /// (ω, T) is outside the limits (|ω| > speed_max, T > max_torque, T < min_torque).
  double electric_power(double omega, double torque) const noexcept;
  /// W ≥ 0, P_loss(|ω|, |T|); +inf outside the limits.
  double loss_power(double omega, double torque) const noexcept;
  /// Mechanical/electric (motoring) or electric/mechanical (generating), in [0, 1]; 0 at zero
  /// mechanical power and outside the limits.
  double efficiency(double omega, double torque) const noexcept;

 private:
  double limit(const std::vector<double>& curve, double omega) const noexcept;
  bool inside(double omega, double torque) const noexcept;

  std::string name_;
  double scale_ = 1.0;
  double power_peak_ = 0.0;
  double mass_ = 0.0;
  std::vector<double> speed_;           // rad/s
  std::vector<double> max_torque_;      // N·m, scaled, cut to the torque axis
  std::vector<double> min_torque_mag_;  // N·m ≥ 0, scaled, cut to the torque axis
  Table2 loss_;                         // W over (speed, torque), scaled
};

}  // namespace hhv
