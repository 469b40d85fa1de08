// Diesel engine: full-load curve, motoring (drag) torque and fuel map (thesis §2.2.4, Fig. 2.4).
//
//   T_e = α_e T_emax(n_e)                                                        (2.17)
//
// The thesis models the engine as look-up tables (a BSFC map and the full-load curve) driven by the
// throttle α_e of eq (2.17). EngineModel is exactly that: tabulated T_max(ω), T_drag(ω) and a
// rectilinear fuel-rate table ṁ_f(ω, T) (kg/s), plus the operating rules every user needs —
// idle speed, maximum speed, idle fuel, and the fuel between the drag torque and 0 N·m, which the
// tables do not hold: the Willans line (fuel ∝ indicated torque) down to the fuel cut at T_drag, so
// that fuel is continuous in T and friction is never free (fuel_rate()). It is immutable and cheap
// to query; the array form fuel_rate(span, span, span) serves hot loops.
//
// Where the tables come from (EngineParams::map_source):
//  - Physics (default): our own map for a 4-cylinder medium-duty diesel, computed from documented
//    physics, not copied from any measured map (model in engine.cpp's header comment):
//      brake work  = indicated work − friction (incl. pumping) work, per cycle, as mean pressures:
//        bmep = η_i(ω, p_mf) · p_mf − fmep(ω)
//      p_mf  = fuel energy per cycle / V_d (fuel mean effective pressure)
//      η_i   = η_rel(c_m) · η_Diesel(r_c, β(p_mf), γ): air-standard Diesel-cycle efficiency, whose
//              cut-off ratio β grows with fuel per cycle (so η_i falls with load), times a relative
//              efficiency for heat transfer and finite combustion time that depends on piston speed
//      fmep  = Millington–Hartles motored-friction correlation for DI diesels (speed only)
//      T_max = bmep_max(ω) V_d / 4π with a turbo-diesel bmep shape (boost build-up, plateau,
//              constant power, governor)
//      T_drag = −fmep(ω) V_d / 4π (motoring with the fuel cut)
//  - Csv: tabular maps in the long format of ../shared/data/engines (`speed_rpm,torque_Nm,
//    fuel_g_per_s` + `speed_rpm,max_torque_Nm[,closed_throttle_torque_Nm|motoring_torque_Nm]`),
//    gridded row by row onto a rectilinear Table2 (see load_engine_csv()).
//
// SI inside: rad/s, N·m, kg/s, W, J, Pa, m³. External names carry their units.
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "core/table.hpp"
#include "core/units.hpp"

namespace hhv {

/// Where the engine tables come from. TOML: engine.map = "physics" | "csv".
enum class EngineMapSource { Physics, Csv };

/// Engine parameters; TOML section [engine]. A plain aggregate: SI fields, the TOML key (with its
/// unit suffix) in the comment of each field. validate() once after loading; trusted afterwards.
struct EngineParams {
  // ---- operating range (both map sources) ------------------------------------------------------
  double idle_speed = units::rpm_to_rad_per_s(800.0);  // engine.idle_speed_rpm — thesis §4.5.3: 800 rpm
  // Fuel of one engine start besides the cranking energy (which the plant charges through the
  // starter): our choice, 0.5 g ≈ 2 s of the default engine's idling (0.24 g/s); warm-restart
  // measurements of start-stop systems put a restart at the fuel of a few seconds of idling.
  double start_fuel = 0.5e-3;  // engine.start_fuel_g
  // High-idle (governor cut-off) speed of the physics map: full-load torque falls linearly from the
  // rated speed to zero here. A CSV map takes its maximum speed from its max-torque file instead.
  double max_speed = units::rpm_to_rad_per_s(2600.0);  // engine.max_speed_rpm — our choice, typical
                                                       // for a 130 mm-stroke diesel (c_m ≈ 11.4 m/s)

  // ---- map source -----------------------------------------------------------------------------
  EngineMapSource map_source = EngineMapSource::Physics;  // engine.map = "physics" | "csv"
  std::string fuel_map_csv;    // engine.fuel_map_csv (path; required when engine.map = "csv")
  std::string max_torque_csv;  // engine.max_torque_csv (path; required when engine.map = "csv")

  // ---- physics map: geometry. A 4-cylinder medium-duty DI diesel (the thesis's ch. 4 engine has
  // four cylinders, §4.2.1). Bore × stroke 112 × 132 mm → 5.20 L, our choice in the 4.5–5.2 L
  // class of 4-cylinder truck diesels, sized so that point 'a' of §3.3.3 is met (engine.cpp). ----
  int cylinders = 4;                // engine.cylinders
  double bore = 0.112;              // engine.bore_mm
  double stroke = 0.132;            // engine.stroke_mm
  double compression_ratio = 17.5;  // engine.compression_ratio — DI truck diesels run 16–18
                                    // (Heywood 1988, ICE Fundamentals, ch. 1 typical designs)

  // ---- physics map: full-load curve, bmep_max(n) = bmep_peak · f(n) --------------------------
  double bmep_peak = 1.85e6;         // engine.bmep_peak_MPa — turbocharged intercooled truck
                                     // diesels reach about 1.8–2.2 MPa at peak torque (the VECTO
                                     // 6.9 L map: 1.75 MPa; Cat 3126E 7.2 L: 1.89 MPa); with
                                     // 5.20 L this gives T_peak = 765.8 N·m
  double idle_bmep_fraction = 0.72;  // engine.idle_bmep_fraction — f(idle): boost builds up with
                                     // speed; calibrated so that point 'a' gives 25 000 N (engine.cpp)
  double peak_torque_speed_low = units::rpm_to_rad_per_s(1200.0);   // engine.peak_torque_speed_low_rpm
  double peak_torque_speed_high = units::rpm_to_rad_per_s(1700.0);  // engine.peak_torque_speed_high_rpm
  double rated_speed = units::rpm_to_rad_per_s(2300.0);             // engine.rated_speed_rpm — constant power
                                                                    // from the plateau's end to here

  // ---- physics map: indicated efficiency η_i = η_rel(c_m) · η_Diesel(r_c, β, γ) --------------
  double cycle_gamma = 1.35;                      // engine.cycle_gamma — effective ratio of specific heats for
                                                  // the air-standard cycle: between air (1.4) and burned gas
                                                  // (≈1.3), Heywood 1988 ch. 5 (ideal-cycle models)
  double intake_pressure = 0.22e6;                // engine.intake_pressure_kPa — mean boost pressure, sets the
                                                  // trapped charge mass and so β(p_mf); our choice (turbo 2.2 bar)
  double volumetric_efficiency = 0.90;            // engine.volumetric_efficiency — typical 0.8–0.9 for
                                                  // four-stroke diesels (Heywood 1988 ch. 6)
  double relative_efficiency_peak = 0.845;        // engine.relative_efficiency_peak — real/ideal-cycle
                                                  // efficiency at its best piston speed; calibrated (engine.cpp)
  double relative_efficiency_piston_speed = 7.5;  // engine.relative_efficiency_piston_speed_m_per_s
  double relative_efficiency_curvature = 0.005;   // engine.relative_efficiency_curvature_s2_per_m2
                                                  // η_rel = peak − curvature·(c_m − c_m*)²: heat transfer at low
                                                  // speed, combustion time at high speed; calibrated (engine.cpp)

  // ---- physics map: friction ------------------------------------------------------------------
  double friction_scale = 0.80;  // engine.friction_scale — multiplies the 1968 Millington–
                                 // Hartles correlation (modern low-friction designs); calibrated
  double fuel_lhv = 42.6e6;      // engine.fuel_lhv_MJ_per_kg — diesel LHV (42.6–43 MJ/kg; 42.6
                                 // is the value behind PROVENANCE.md's efficiency checks)

  // ---- physics map: tabulation grid ----------------------------------------------------------
  int grid_speeds = 37;   // engine.grid_speeds — speed points from idle to max speed
  int grid_torques = 49;  // engine.grid_torques — torque points from 0 to T_peak

  double displacement() const;               ///< V_d (m³)
  double mean_piston_speed(double w) const;  ///< c_m = 2 S n (m/s) at w (rad/s)

  /// @throws InputError naming the TOML key, its value (in the key's units) and the rule broken,
  /// e.g. "engine.idle_speed_rpm = -5 must be in [300, 2000]" (a ParameterError with the key).
  void validate() const;
  bool operator==(const EngineParams&) const = default;
};

/// Millington–Hartles motored friction mean effective pressure (Pa), scaled by
/// params.friction_scale, at engine speed w (rad/s). Includes pumping at motored conditions.
double motored_fmep(const EngineParams& p, double w);
/// Air-standard Diesel-cycle efficiency at compression ratio r, cut-off ratio beta, ratio of
/// specific heats gamma (Heywood 1988 ch. 5): η = 1 − r^(1−γ) (β^γ − 1) / (γ (β − 1)).
double diesel_cycle_efficiency(double r, double beta, double gamma);

/// An engine's tables and operating rules. Immutable, no allocation or exception in queries.
/// Out-of-range queries are clamped explicitly: speed to [idle, max] for the fuel table, torque to
/// [0, table top]; callers check feasibility with max_torque()/feasible().
class EngineModel {
 public:
  /// Builds the model from params (physics map, or the CSV files when map_source == Csv).
  /// @throws InputError for invalid params or bad map files (file:line and rule).
  explicit EngineModel(const EngineParams& params);
  /// Assembles a model from ready tables: max/drag torque over speed (rad/s → N·m) and fuel rate
  /// over speed × torque (rad/s, N·m → kg/s). @throws InputError if inconsistent.
  EngineModel(std::string name, double idle_speed, double max_speed, Table1 max_torque, Table1 drag_torque,
              Table2 fuel_rate);

  const std::string& name() const { return name_; }
  double idle_speed() const { return idle_speed_; }                ///< rad/s
  double max_speed() const { return max_speed_; }                  ///< rad/s
  double peak_torque() const { return peak_torque_; }              ///< N·m, max of T_max over [idle, max]
  double peak_torque_speed() const { return peak_torque_speed_; }  ///< rad/s (lowest such speed)
  double rated_power() const { return rated_power_; }              ///< W, max of T_max·ω over [idle, max]
  /// rad/s: the highest speed within 0.1 % of rated_power() (the end of a constant-power stretch)
  double rated_power_speed() const { return rated_power_speed_; }

  /// Full-load torque T_max(ω) (N·m); 0 above max_speed, the idle value below idle.
  double max_torque(double w) const;
  /// Motoring torque with the fuel cut, T_drag(ω) < 0 (N·m).
  double drag_torque(double w) const;
  /// Eq (2.17): T = α T_max(ω), α in [0, 1].
  double torque_at_throttle(double w, double throttle) const { return throttle * max_torque(w); }
  /// Inverse of eq (2.17): α = T / T_max(ω) (may leave [0,1] for infeasible T; 0 if T_max = 0).
  double throttle(double w, double torque) const;
  /// True if idle ≤ ω ≤ max and T_drag(ω) ≤ T ≤ T_max(ω).
  bool feasible(double w, double torque) const;

  /// Fuel mass rate (kg/s) at speed w (rad/s) delivering brake torque T (N·m), continuous in T:
  ///  - T ≥ 0: the fuel table, speed clamped to [idle, max], torque clamped to the table top;
  ///  - T < 0 at or below idle: idle_fuel_rate() (the idle governor holds idle speed);
  ///  - T_drag(ω) < T < 0 above idle: the Willans line, fuel ∝ indicated torque T − T_drag, from 0
  ///    at T_drag to ṁ_f(ω, 0) at 0: the fuel burnt overcomes the part T − T_drag of the friction;
  ///  - T ≤ T_drag(ω) above idle: 0 (fuel cut; a coupled engine absorbs exactly its drag).
  double fuel_rate(double w, double torque) const {
    if (torque >= 0.0) return fuel_(w, torque);
    if (w <= idle_speed_) return idle_fuel_rate_;
    const double drag = drag_torque_(w);
    return torque <= drag ? 0.0 : fuel_(w, 0.0) * ((torque - drag) / -drag);
  }
  /// Array form for hot loops: out[i] = fuel_rate(w[i], torque[i]); spans of equal length.
  void fuel_rate(std::span<const double> w, std::span<const double> torque, std::span<double> out) const;
  /// Fuel at idle with no load (kg/s).
  double idle_fuel_rate() const { return idle_fuel_rate_; }

  /// Brake-specific fuel consumption (kg/J) = ṁ_f / (T ω); +inf for T ≤ 0 or ω ≤ 0.
  double bsfc(double w, double torque) const;
  /// BSFC in g/kWh (for printing and tests).
  double bsfc_g_per_kWh(double w, double torque) const { return bsfc(w, torque) / units::kGramPerKWhToKgPerJ; }

  const Table1& max_torque_table() const { return max_torque_; }
  const Table1& drag_torque_table() const { return drag_torque_; }
  const Table2& fuel_table() const { return fuel_; }

 private:
  std::string name_;
  double idle_speed_ = 0.0;
  double max_speed_ = 0.0;
  Table1 max_torque_;
  Table1 drag_torque_;
  Table2 fuel_;
  double idle_fuel_rate_ = 0.0;
  double peak_torque_ = 0.0;
  double peak_torque_speed_ = 0.0;
  double rated_power_ = 0.0;
  double rated_power_speed_ = 0.0;
};

/// The physics map of params (map_source ignored).
EngineModel make_physics_engine(const EngineParams& params);

/// Loads a tabular map in the long format of ../shared/data/engines.
///
/// fuel_map_csv: columns speed_rpm, torque_Nm, fuel_g_per_s (others ignored). Points must lie on
/// speed rows (every point's speed shared by at least one other point with another torque), as in
/// ADVISOR (rectilinear) and VECTO (a row per speed with its own torque points) maps. Gridding,
/// row by row: speed axis = the distinct speeds; torque axis = the union of all torques ≥ 0, with
/// 0 added when absent; within a row fuel is linear between neighbouring points, and outside the
/// row's torque range it is extended with the row's edge slope (the Willans line: at fixed speed
/// fuel rate is close to linear in torque), floored at 0. Points with torque < 0 (motoring) are
/// dropped: the fuel cut is a rule of EngineModel. A speed row may have a single point only if it
/// is at or above that speed's full-load torque (VECTO's governor end: T_max = 0, one 0 N·m point);
/// its cells above take the torque slope of the nearest row. Truly scattered points are refused.
///
/// max_torque_csv: columns speed_rpm, max_torque_Nm, optionally closed_throttle_torque_Nm or
/// motoring_torque_Nm (≤ 0); without it the drag is −motored_fmep(params)·V_d/4π of params.
/// The maximum speed is the file's last speed; params.idle_speed must lie in the file's range.
///
/// @throws InputError "file:line: rule" for: missing columns, non-numeric/NaN/inf fields (from
/// CsvTable), speed ≤ 0, negative fuel, duplicate (speed, torque), a speed row with fewer than 2
/// points, fewer than 2 speed rows, non-increasing speed in the max-torque file, negative full-load
/// or positive drag torque, and an idle speed outside the map.
EngineModel load_engine_csv(const std::filesystem::path& fuel_map_csv, const std::filesystem::path& max_torque_csv,
                            const EngineParams& params = {});

/// Writes a model as the same long-format CSV pair: fuel_map (speed_rpm,torque_Nm,fuel_g_per_s,
/// bsfc_g_per_kWh,within_max_torque, every table node) and max_torque (speed_rpm,max_torque_Nm,
/// motoring_torque_Nm), each atomically (core/output_file.hpp).
/// @throws InputError for a path that cannot be an output, OutputError when a write fails.
void write_engine_csv(const EngineModel& model, const std::filesystem::path& fuel_map_csv,
                      const std::filesystem::path& max_torque_csv);

}  // namespace hhv
