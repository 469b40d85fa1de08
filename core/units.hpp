// SI units inside, conversions only at the edges (DESIGN.md "Models"). Every external name carries
// its unit (`pressure_min_MPa`); these constants are the one place the factors are written.
#pragma once

#include <numbers>

namespace hhv::units {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kGravity = 9.81;         // m/s², standard value used in vehicle dynamics texts
inline constexpr double kDieselDensity = 0.835;  // kg/L at 15 °C, mid-range of EN 590 (0.820–0.845)
/// Fuel mass over a distance as litres per 100 km (0 for no distance).
constexpr double fuel_L_per_100km(double fuel_kg, double distance_m) {
  return distance_m > 0 ? fuel_kg / kDieselDensity / (distance_m / 1e3) * 100.0 : 0.0;
}

// speed
inline constexpr double kKmhToMps = 1.0 / 3.6;
inline constexpr double kRpmToRadPerS = 2.0 * kPi / 60.0;
constexpr double kmh_to_mps(double v) { return v * kKmhToMps; }
constexpr double mps_to_kmh(double v) { return v / kKmhToMps; }
constexpr double rpm_to_rad_per_s(double n) { return n * kRpmToRadPerS; }
constexpr double rad_per_s_to_rpm(double w) { return w / kRpmToRadPerS; }

// length, pressure, volume, viscosity
inline constexpr double kMillimetre = 1.0e-3;   // m
inline constexpr double kKPa = 1.0e3;           // Pa
inline constexpr double kMPa = 1.0e6;           // Pa
inline constexpr double kGPa = 1.0e9;           // Pa
inline constexpr double kLitre = 1.0e-3;        // m³
inline constexpr double kCubicCm = 1.0e-6;      // m³
inline constexpr double kCentistokes = 1.0e-6;  // m²/s
constexpr double MPa_to_Pa(double p) { return p * kMPa; }
constexpr double Pa_to_MPa(double p) { return p / kMPa; }

// energy, power, mass
inline constexpr double kKWh = 3.6e6;      // J
inline constexpr double kKW = 1.0e3;       // W
inline constexpr double kMJPerKg = 1.0e6;  // J/kg
constexpr double J_to_kWh(double e) { return e / kKWh; }
constexpr double kWh_to_J(double e) { return e * kKWh; }

/// Brake-specific fuel consumption: g/kWh ↔ kg/J.
inline constexpr double kGramPerKWhToKgPerJ = 1.0e-3 / kKWh;

}  // namespace hhv::units
