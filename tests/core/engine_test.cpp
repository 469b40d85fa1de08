// Engine model (core/engine.hpp): the physics default map against closed forms, the thesis's point
// 'a' and the real maps of ../shared/data/engines; CSV loading, gridding and bad-input rules.
#include "core/engine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using units::rad_per_s_to_rpm;
using units::rpm_to_rad_per_s;

const EngineModel& default_engine() {
  static const EngineModel model{EngineParams{}};
  return model;
}

// Expects fn to throw InputError whose message contains every part.
template <class F>
void expect_input_error(F fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks '" << p << "'";
  }
}

struct BsfcMin {
  double bsfc_g_per_kWh = 1e9;
  double speed = 0.0;   // rad/s
  double torque = 0.0;  // N·m
  double load = 0.0;    // T / T_max
};

// Minimum BSFC over a dense scan of the full-load envelope (speed step 10 rpm, load step 1 %).
BsfcMin scan_min_bsfc(const EngineModel& m) {
  BsfcMin best;
  for (double n = rad_per_s_to_rpm(m.idle_speed()); n <= rad_per_s_to_rpm(m.max_speed()); n += 10.0) {
    const double w = rpm_to_rad_per_s(n);
    for (int k = 5; k <= 100; ++k) {
      const double t = k / 100.0 * m.max_torque(w);
      if (t <= 1.0) continue;
      const double b = m.bsfc_g_per_kWh(w, t);
      if (b < best.bsfc_g_per_kWh) best = {b, w, t, k / 100.0};
    }
  }
  return best;
}

// Minimum BSFC over the nodes of a map's fuel table inside its full-load envelope: for a loaded
// CSV map these are the source's own points (and row-wise interpolations between them).
BsfcMin node_min_bsfc(const EngineModel& m) {
  BsfcMin best;
  const Table2& f = m.fuel_table();
  const auto& ws = f.axis(0).points();
  const auto& ts = f.axis(1).points();
  for (std::size_t i = 0; i < ws.size(); ++i) {
    for (std::size_t j = 0; j < ts.size(); ++j) {
      if (ts[j] <= 0.0 || ts[j] > m.max_torque(ws[i]) + 1e-9) continue;
      const double b = f.values()[i * ts.size() + j] / (ts[j] * ws[i]) / units::kGramPerKWhToKgPerJ;
      if (b < best.bsfc_g_per_kWh) best = {b, ws[i], ts[j], ts[j] / m.max_torque(ws[i])};
    }
  }
  return best;
}

// ---- parameters --------------------------------------------------------------------------------

TEST(EngineParams, DefaultsAreValidAndSizeAFourCylinderMediumDutyDiesel) {
  const EngineParams p;
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.cylinders, 4);
  EXPECT_NEAR(p.displacement(), 5.2019e-3, 1e-6);
  EXPECT_NEAR(rad_per_s_to_rpm(p.idle_speed), 800.0, 1e-9);
  EXPECT_NEAR(p.mean_piston_speed(rpm_to_rad_per_s(2000.0)), 2 * 0.132 * 2000.0 / 60.0, 1e-12);
}

TEST(EngineParams, ValidateNamesTheKeyValueAndRule) {
  EngineParams p;
  p.idle_speed = rpm_to_rad_per_s(-5.0);
  expect_input_error([&] { p.validate(); }, {"engine.idle_speed_rpm = -5 must be in [300, 2000]"});
  p = {};
  p.max_speed = rpm_to_rad_per_s(700.0);
  expect_input_error([&] { p.validate(); }, {"engine.max_speed_rpm = 700 must be in [1000, 8000]"});
  p = {};
  p.idle_speed = rpm_to_rad_per_s(1500.0);
  p.max_speed = rpm_to_rad_per_s(1200.0);
  expect_input_error([&] { p.validate(); }, {"engine.max_speed_rpm = 1200", "> engine.idle_speed_rpm = 1500"});
  p = {};
  p.bore = -0.1;
  expect_input_error([&] { p.validate(); }, {"engine.bore_mm = -100 must be in [50, 300]"});
  p = {};
  p.compression_ratio = std::nan("");
  expect_input_error([&] { p.validate(); }, {"engine.compression_ratio = nan must be in [8, 25]"});
  p = {};
  p.rated_speed = rpm_to_rad_per_s(1500.0);
  expect_input_error([&] { p.validate(); }, {"engine.rated_speed_rpm = 1500", ">= engine.peak_torque_speed_high_rpm"});
  p = {};
  p.relative_efficiency_curvature = 1.0;
  expect_input_error([&] { p.validate(); }, {"engine.relative_efficiency_curvature_s2_per_m2 = 1"});
  p = {};
  p.map_source = EngineMapSource::Csv;
  expect_input_error([&] { p.validate(); }, {"engine.fuel_map_csv must be set"});
  p = {};
  p.fuel_lhv = 0.0;
  expect_input_error([&] { EngineModel{p}; }, {"engine.fuel_lhv_MJ_per_kg = 0"});
}

// ---- physics building blocks against closed forms ----------------------------------------------

TEST(EnginePhysics, DieselCycleEfficiencyClosedForm) {
  // β → 1 is the Otto limit 1 − r^(1−γ); β = 2, r = 16, γ = 1.4 by hand:
  // 1 − 16^−0.4 · (2^1.4 − 1)/(1.4 · 1) = 1 − 0.329877 · 1.170728 = 0.613805.
  EXPECT_NEAR(diesel_cycle_efficiency(16.0, 1.0, 1.4), 1.0 - std::pow(16.0, -0.4), 1e-12);
  EXPECT_NEAR(diesel_cycle_efficiency(16.0, 2.0, 1.4), 0.613805, 2e-6);
  EXPECT_LT(diesel_cycle_efficiency(17.5, 3.0, 1.35), diesel_cycle_efficiency(17.5, 1.5, 1.35));
}

TEST(EnginePhysics, MillingtonHartlesFrictionClosedForm) {
  EngineParams p;
  p.friction_scale = 1.0;
  // 2000 rpm, c_m = 8.8 m/s: 6.895·13.5 + 47.5·2 + 0.41·8.8² = 93.0825 + 95 + 31.7504 kPa.
  EXPECT_NEAR(motored_fmep(p, rpm_to_rad_per_s(2000.0)), 219833.0, 1.0);
  p.friction_scale = 0.8;
  EXPECT_NEAR(motored_fmep(p, rpm_to_rad_per_s(2000.0)), 0.8 * 219833.0, 1.0);
}

// ---- the default physics map -----------------------------------------------------------------

TEST(EnginePhysics, FullLoadCurvePeakTorqueAndRatedPower) {
  const EngineModel& m = default_engine();
  EXPECT_NEAR(m.peak_torque(), 1.85e6 * 5.2019e-3 / (4 * units::kPi), 0.5);  // 765.8 N·m
  EXPECT_NEAR(rad_per_s_to_rpm(m.peak_torque_speed()), 1200.0, 2.0);
  EXPECT_NEAR(m.max_torque(rpm_to_rad_per_s(1700.0)), m.peak_torque(), 1e-9);
  EXPECT_NEAR(m.rated_power() / 1e3, 136.3, 0.2);
  EXPECT_NEAR(rad_per_s_to_rpm(m.rated_power_speed()), 2300.0, 2.0);
  EXPECT_NEAR(m.max_torque(m.idle_speed()), 0.72 * m.peak_torque(), 0.5);
  EXPECT_EQ(m.max_torque(m.max_speed() + 1.0), 0.0);
  EXPECT_NEAR(m.max_torque(m.max_speed()), 0.0, 1e-9);
}

TEST(EnginePhysics, PointAOfSection333GivesTwentyFiveKiloNewton) {
  // 5.05 km/h in 1st gear (i_g 6.62, i_f 4.55, R_w 0.439 m), 60 % throttle → 25 000 N (§3.3.3);
  // driveline efficiency 0.96 (1st gear) × 0.96 (final drive) as in core/vehicle.hpp.
  const double ig = 6.62, i_f = 4.55, rw = 0.439, eta = 0.96 * 0.96;
  const double w = units::kmh_to_mps(5.05) / rw * ig * i_f;
  EXPECT_NEAR(rad_per_s_to_rpm(w), 919.1, 0.1);
  const EngineModel& m = default_engine();
  const double te = m.torque_at_throttle(w, 0.6);
  EXPECT_NEAR(te, 395.4, 2.0);
  EXPECT_NEAR(te * ig * i_f * eta / rw, 25000.0, 250.0);  // within 1 %
  EXPECT_NEAR(m.throttle(w, te), 0.6, 1e-12);
}

TEST(EnginePhysics, MinimumBsfcIsRealisticAndAtMidSpeedHighLoad) {
  const BsfcMin best = scan_min_bsfc(default_engine());
  EXPECT_GE(best.bsfc_g_per_kWh, 190.0);
  EXPECT_LE(best.bsfc_g_per_kWh, 215.0);
  EXPECT_NEAR(best.bsfc_g_per_kWh, 200.5, 1.0);
  EXPECT_GE(rad_per_s_to_rpm(best.speed), 1200.0);
  EXPECT_LE(rad_per_s_to_rpm(best.speed), 1800.0);
  EXPECT_GE(best.load, 0.6);
  EXPECT_LE(best.load, 0.9);
}

TEST(EnginePhysics, BsfcRisesTowardLowLoadAndHighSpeed) {
  const EngineModel& m = default_engine();
  const double w = rpm_to_rad_per_s(1400.0);
  const double tm = m.max_torque(w);
  const double b10 = m.bsfc_g_per_kWh(w, 0.10 * tm), b25 = m.bsfc_g_per_kWh(w, 0.25 * tm);
  const double b50 = m.bsfc_g_per_kWh(w, 0.50 * tm), b75 = m.bsfc_g_per_kWh(w, 0.75 * tm);
  EXPECT_GT(b10, b25);
  EXPECT_GT(b25, b50);
  EXPECT_GT(b50, b75);
  EXPECT_GT(b10, 1.3 * b75);
  EXPECT_GT(m.bsfc_g_per_kWh(rpm_to_rad_per_s(2400.0), 0.75 * m.max_torque(rpm_to_rad_per_s(2400.0))), b75 + 10.0);
  // Fuel rate rises with torque at every speed node (a physically ordered map).
  const Table2& f = m.fuel_table();
  const std::size_t nt = f.axis(1).size();
  for (std::size_t i = 0; i < f.axis(0).size(); ++i)
    for (std::size_t j = 1; j < nt; ++j) ASSERT_GT(f.values()[i * nt + j], f.values()[i * nt + j - 1]);
}

TEST(EnginePhysics, FuelCutAtTheDragTorqueAndIdleFuel) {
  const EngineModel& m = default_engine();
  const double idle = m.idle_speed();
  EXPECT_EQ(m.fuel_rate(idle * 1.5, m.drag_torque(idle * 1.5)), 0.0);
  EXPECT_EQ(m.fuel_rate(idle * 1.5, m.drag_torque(idle * 1.5) - 40.0), 0.0);
  EXPECT_EQ(m.fuel_rate(m.max_speed(), m.drag_torque(m.max_speed()) - 1.0), 0.0);
  EXPECT_GT(m.idle_fuel_rate(), 0.15e-3);  // 0.185 g/s ≈ 670 g/h at 800 rpm, no load
  EXPECT_LT(m.idle_fuel_rate(), 0.25e-3);
  EXPECT_EQ(m.fuel_rate(idle, 0.0), m.idle_fuel_rate());
  EXPECT_EQ(m.fuel_rate(idle, -20.0), m.idle_fuel_rate());
  EXPECT_EQ(m.fuel_rate(0.5 * idle, 0.0), m.idle_fuel_rate());
  // A small positive load just above idle costs more than idle.
  EXPECT_GT(m.fuel_rate(idle, 20.0), m.idle_fuel_rate());
  EXPECT_TRUE(std::isinf(m.bsfc(idle, 0.0)));
}

// Between the drag torque and 0 N·m the engine burns the fuel that overcomes the part T − T_drag of
// its friction (Willans line: fuel ∝ indicated torque): 0 at T_drag, ṁ_f(ω, 0) at 0, continuous at
// both ends, and it rises with T. At 1500 rpm T_drag = −60.34 N·m and ṁ_f(ω, 0) = 0.4237 g/s.
TEST(EnginePhysics, FuelRateIsTheWillansLineBetweenDragAndZeroTorque) {
  const EngineModel& m = default_engine();
  const double w = rpm_to_rad_per_s(1500.0), drag = m.drag_torque(w), f0 = m.fuel_rate(w, 0.0);
  EXPECT_NEAR(drag, -60.34, 0.005);
  EXPECT_NEAR(f0 * 1e3, 0.4237, 0.00005);
  EXPECT_EQ(f0, m.fuel_table()(w, 0.0));
  EXPECT_NEAR(m.fuel_rate(w, 0.5 * drag), 0.5 * f0, 1e-15);
  EXPECT_NEAR(m.fuel_rate(w, 0.25 * drag), 0.75 * f0, 1e-15);
  EXPECT_NEAR(m.fuel_rate(w, -1e-9), f0, 1e-10 * f0);         // continuous at 0 N·m
  EXPECT_NEAR(m.fuel_rate(w, drag + 1e-9), 0.0, 1e-10 * f0);  // and at T_drag
  EXPECT_EQ(m.fuel_rate(w, drag), 0.0);
  for (double t = drag; t < 0.0; t += 1.0) EXPECT_LT(m.fuel_rate(w, t), m.fuel_rate(w, t + 1.0)) << t;
  // at idle speed the governor idles the engine whatever the (negative) torque
  EXPECT_EQ(m.fuel_rate(m.idle_speed(), 0.5 * m.drag_torque(m.idle_speed())), m.idle_fuel_rate());
}

TEST(EnginePhysics, DragTorqueIsNegativeAndGrowsWithSpeed) {
  const EngineModel& m = default_engine();
  const double d800 = m.drag_torque(rpm_to_rad_per_s(800.0)), d2400 = m.drag_torque(rpm_to_rad_per_s(2400.0));
  EXPECT_NEAR(d800, -45.1, 0.5);
  EXPECT_NEAR(d2400, -83.7, 0.5);
  EXPECT_LT(d2400, d800);
  EXPECT_TRUE(m.feasible(rpm_to_rad_per_s(1500.0), -50.0));
  EXPECT_FALSE(m.feasible(rpm_to_rad_per_s(1500.0), -100.0));
  EXPECT_FALSE(m.feasible(rpm_to_rad_per_s(1500.0), m.peak_torque() + 1.0));
  EXPECT_FALSE(m.feasible(rpm_to_rad_per_s(700.0), 100.0));
}

TEST(EnginePhysics, ArrayFormEqualsScalarForm) {
  const EngineModel& m = default_engine();
  std::vector<double> w, t;
  for (int i = 0; i < 200; ++i) {
    w.push_back(rpm_to_rad_per_s(700.0 + 10.0 * i));
    t.push_back(-60.0 + 4.3 * i);
  }
  std::vector<double> out(w.size());
  m.fuel_rate(w, t, out);
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_EQ(out[i], m.fuel_rate(w[i], t[i])) << i;
}

// ---- CSV export and reload ---------------------------------------------------------------------

TEST(EngineCsv, ExportedDefaultMapReloadsToTheSameModel) {
  test::TempDir dir;
  const auto fuel = dir.path() / "f.csv", mt = dir.path() / "m.csv";
  write_engine_csv(default_engine(), fuel, mt);
  EngineParams p;
  p.map_source = EngineMapSource::Csv;
  p.fuel_map_csv = fuel.string();
  p.max_torque_csv = mt.string();
  const EngineModel back{p};
  const EngineModel& m = default_engine();
  EXPECT_NEAR(back.peak_torque(), m.peak_torque(), 1e-6);
  EXPECT_NEAR(back.max_speed(), m.max_speed(), 1e-6);
  EXPECT_NEAR(back.idle_fuel_rate(), m.idle_fuel_rate(), 1e-12);
  for (double n = 800.0; n <= 2600.0; n += 37.0) {
    const double w = rpm_to_rad_per_s(n);
    EXPECT_NEAR(back.max_torque(w), m.max_torque(w), 1e-5);
    EXPECT_NEAR(back.drag_torque(w), m.drag_torque(w), 1e-5);
    for (double t = 5.0; t < m.peak_torque(); t += 61.0)
      EXPECT_NEAR(back.fuel_rate(w, t), m.fuel_rate(w, t), 1e-7 * m.fuel_rate(w, t));
  }
}

// data/engines/hhv_default_diesel_*.csv is the default map written by write_engine_csv, for users to
// inspect and plot. This test fails when it is out of date; HHV_REGENERATE_ENGINE_DATA=1 rewrites it.
// Compared by value (9 significant digits are written), not byte for byte.
TEST(EngineCsv, CommittedDefaultMapFilesAreCurrent) {
  const std::filesystem::path dir = std::filesystem::path(HHV_SOURCE_DIR) / "data" / "engines";
  const auto fuel = dir / "hhv_default_diesel_fuel_map.csv", mt = dir / "hhv_default_diesel_max_torque.csv";
  if (const char* regen = std::getenv("HHV_REGENERATE_ENGINE_DATA"); regen && std::string(regen) == "1") {
    std::filesystem::create_directories(dir);
    write_engine_csv(default_engine(), fuel, mt);
  }
  ASSERT_TRUE(std::filesystem::exists(fuel)) << fuel << ": regenerate with HHV_REGENERATE_ENGINE_DATA=1";
  const EngineModel committed = load_engine_csv(fuel, mt);
  const EngineModel& m = default_engine();
  const Table2& a = committed.fuel_table();
  const Table2& b = m.fuel_table();
  ASSERT_EQ(a.values().size(), b.values().size()) << "regenerate with HHV_REGENERATE_ENGINE_DATA=1";
  for (std::size_t i = 0; i < a.values().size(); ++i)
    ASSERT_NEAR(a.values()[i], b.values()[i], 1e-7 * b.values()[i] + 1e-12) << "node " << i << ": regenerate";
  ASSERT_EQ(committed.max_torque_table().values().size(), m.max_torque_table().values().size());
  for (std::size_t i = 0; i < m.max_torque_table().values().size(); ++i) {
    ASSERT_NEAR(committed.max_torque_table().values()[i], m.max_torque_table().values()[i], 1e-6);
    ASSERT_NEAR(committed.drag_torque_table().values()[i], m.drag_torque_table().values()[i], 1e-6);
  }
}

// ---- bad map files ---------------------------------------------------------------------------

class EngineCsvBad : public ::testing::Test {
 protected:
  test::TempDir dir;
  std::filesystem::path good_mt =
      dir.write("mt.csv", "speed_rpm,max_torque_Nm,motoring_torque_Nm\n800,500,-40\n1600,700,-60\n2400,500,-90\n");
  std::filesystem::path good_fm =
      dir.write("fm.csv",
                "speed_rpm,torque_Nm,fuel_g_per_s\n"
                "800,0,0.2\n800,500,2.5\n1600,0,0.4\n1600,700,6.5\n2400,0,0.7\n2400,500,7.5\n");
  EngineModel load(const std::filesystem::path& fm, const std::filesystem::path& mt) { return load_engine_csv(fm, mt); }
};

TEST_F(EngineCsvBad, GoodFilesLoad) {
  const EngineModel m = load(good_fm, good_mt);
  EXPECT_NEAR(m.peak_torque(), 700.0, 1e-9);
  EXPECT_NEAR(m.fuel_rate(rpm_to_rad_per_s(1600.0), 350.0), 3.45e-3, 1e-12);
  EXPECT_NEAR(m.drag_torque(rpm_to_rad_per_s(1200.0)), -50.0, 1e-9);
  EXPECT_NEAR(rad_per_s_to_rpm(m.max_speed()), 2400.0, 1e-9);
}

TEST_F(EngineCsvBad, NonNumericField) {
  const auto fm = dir.write("a.csv", "speed_rpm,torque_Nm,fuel_g_per_s\n800,0,0.2\n800,abc,2.5\n");
  expect_input_error([&] { load(fm, good_mt); }, {"a.csv:3", "torque_Nm", "abc"});
}

TEST_F(EngineCsvBad, NanField) {
  const auto fm = dir.write("b.csv", "speed_rpm,torque_Nm,fuel_g_per_s\n800,0,nan\n800,10,2.5\n");
  expect_input_error([&] { load(fm, good_mt); }, {"b.csv:2", "fuel_g_per_s"});
}

TEST_F(EngineCsvBad, NegativeFuel) {
  const auto fm = dir.write("c.csv", "speed_rpm,torque_Nm,fuel_g_per_s\n800,0,0.2\n800,100,-1\n1600,0,0.3\n1600,5,1\n");
  expect_input_error([&] { load(fm, good_mt); }, {"c.csv:3", "fuel_g_per_s = -1 must be >= 0"});
}

TEST_F(EngineCsvBad, NonMonotoneSpeedInMaxTorqueFile) {
  const auto mt = dir.write("d.csv", "speed_rpm,max_torque_Nm\n800,500\n1600,700\n1500,650\n");
  expect_input_error([&] { load(good_fm, mt); }, {"d.csv:4", "speed_rpm = 1500", "strictly increasing"});
}

TEST_F(EngineCsvBad, MissingColumns) {
  const auto fm = dir.write("e.csv", "speed_rpm,torque_Nm,fuel_g_per_h\n800,0,700\n800,10,900\n");
  expect_input_error([&] { load(fm, good_mt); }, {"e.csv", "missing column 'fuel_g_per_s'"});
  const auto mt = dir.write("f.csv", "speed_rpm,torque_Nm\n800,500\n1600,700\n");
  expect_input_error([&] { load(good_fm, mt); }, {"f.csv", "missing column 'max_torque_Nm'"});
}

TEST_F(EngineCsvBad, DuplicatePoint) {
  const auto fm = dir.write("g.csv", "speed_rpm,torque_Nm,fuel_g_per_s\n800,0,0.2\n800,100,1\n800,100,1.1\n");
  expect_input_error([&] { load(fm, good_mt); }, {"g.csv:4", "duplicate point", "g.csv:3"});
}

TEST_F(EngineCsvBad, ScatteredPointsWithoutSpeedRows) {
  const auto fm =
      dir.write("h.csv", "speed_rpm,torque_Nm,fuel_g_per_s\n800,0,0.2\n810,100,1\n1600,0,0.4\n1600,300,3\n");
  expect_input_error([&] { load(fm, good_mt); }, {"h.csv:2", "speed_rpm = 800 has 1 point", "scattered"});
}

TEST_F(EngineCsvBad, PositiveDragAndNegativeFullLoad) {
  const auto mt = dir.write("i.csv", "speed_rpm,max_torque_Nm,closed_throttle_torque_Nm\n800,500,-40\n1600,700,5\n");
  expect_input_error([&] { load(good_fm, mt); }, {"i.csv:3", "closed_throttle_torque_Nm = 5 must be <= 0"});
  const auto mt2 = dir.write("j.csv", "speed_rpm,max_torque_Nm\n800,-500\n1600,700\n");
  expect_input_error([&] { load(good_fm, mt2); }, {"j.csv:2", "max_torque_Nm = -500 must be >= 0"});
}

TEST_F(EngineCsvBad, IdleSpeedOutsideTheMap) {
  EngineParams p;
  p.idle_speed = rpm_to_rad_per_s(600.0);
  expect_input_error([&] { load_engine_csv(good_fm, good_mt, p); }, {"engine.idle_speed_rpm = 600", "mt.csv"});
}

TEST_F(EngineCsvBad, EmptyFileAndMissingFile) {
  const auto fm = dir.write("k.csv", "");
  expect_input_error([&] { load(fm, good_mt); }, {"k.csv", "empty"});
  expect_input_error([&] { load(dir.path() / "nope.csv", good_mt); }, {"nope.csv", "no such file"});
}

// ---- the real maps of ../shared/data/engines ------------------------------------------------

EngineModel load_shared(const std::string& stem, double idle_rpm) {
  EngineParams p;
  p.idle_speed = rpm_to_rad_per_s(idle_rpm);
  const auto dir = test::shared_data_dir() / "engines";
  return load_engine_csv(dir / (stem + "_fuel_map.csv"), dir / (stem + "_max_torque.csv"), p);
}

TEST(EngineRealMaps, AdvisorCi119ReproducesProvenanceFigures) {
  HHV_REQUIRE_SHARED_DATA("engines/advisor_FC_CI119_fuel_map.csv");
  const EngineModel m = load_shared("advisor_FC_CI119", 1000.0);  // its map starts at 1000 rpm
  EXPECT_NEAR(m.peak_torque(), 400.0, 1e-9);
  EXPECT_NEAR(rad_per_s_to_rpm(m.peak_torque_speed()), 2000.0, 1.0);
  EXPECT_NEAR(m.rated_power() / 1e3, 120.95, 0.05);
  const BsfcMin b = node_min_bsfc(m);
  EXPECT_NEAR(b.bsfc_g_per_kWh, 220.0, 0.05);
  EXPECT_NEAR(rad_per_s_to_rpm(b.speed), 1500.0, 1e-6);
  EXPECT_NEAR(b.torque, 300.0, 1e-9);
  EXPECT_NEAR(m.drag_torque(rpm_to_rad_per_s(2000.0)), -246.5846101, 1e-6);
}

TEST(EngineRealMaps, Cat3126eReproducesProvenanceFigures) {
  HHV_REQUIRE_SHARED_DATA("engines/advisor_FC_CI205cat3126_fuel_map.csv");
  const EngineModel m = load_shared("advisor_FC_CI205cat3126", 700.0);
  EXPECT_NEAR(m.peak_torque(), 1085.0, 1e-9);
  EXPECT_NEAR(rad_per_s_to_rpm(m.peak_torque_speed()), 1440.0, 1.0);
  EXPECT_NEAR(m.rated_power() / 1e3, 205.7, 0.1);
  const BsfcMin b = node_min_bsfc(m);
  EXPECT_NEAR(b.bsfc_g_per_kWh, 202.7, 0.1);
}

TEST(EngineRealMaps, VectoGenericReproducesProvenanceFigures) {
  HHV_REQUIRE_SHARED_DATA("engines/vecto_generic_175kW_6p9L_fuel_map.csv");
  const EngineModel m = load_shared("vecto_generic_175kW_6p9L", 600.0);  // VECTO idle 600 rpm
  EXPECT_NEAR(m.peak_torque(), 956.0, 1e-9);
  EXPECT_NEAR(rad_per_s_to_rpm(m.peak_torque_speed()), 1200.0, 1.0);
  EXPECT_NEAR(m.rated_power() / 1e3, 175.1, 0.1);
  const BsfcMin b = node_min_bsfc(m);
  EXPECT_NEAR(b.bsfc_g_per_kWh, 191.0, 0.1);
  // Fuel at a source point is reproduced exactly (1000 rpm, 478 Nm: 10571 g/h), and the idle fuel
  // at 600 rpm / 0 Nm (508 g/h) is the idle fuel rate.
  EXPECT_NEAR(m.fuel_rate(rpm_to_rad_per_s(1000.0), 478.0), 10571.0 / 3.6e6, 1e-9);
  EXPECT_NEAR(m.idle_fuel_rate(), 508.0 / 3.6e6, 1e-9);
  EXPECT_NEAR(m.drag_torque(rpm_to_rad_per_s(800.0)), -43.0, 1e-9);
}

// BSFC(25 % load) / min BSFC at the min-BSFC speed, and where that speed lies in [idle, max].
struct Shape {
  double low_load_ratio;
  double normalized_speed;
};
Shape map_shape(const EngineModel& m, const BsfcMin& b) {
  return {m.bsfc_g_per_kWh(b.speed, 0.25 * m.max_torque(b.speed)) / b.bsfc_g_per_kWh,
          (b.speed - m.idle_speed()) / (m.max_speed() - m.idle_speed())};
}

TEST(EngineRealMaps, DefaultMapShapeLiesWithinTheRealMaps) {
  HHV_REQUIRE_SHARED_DATA("engines/advisor_FC_CI205cat3126_fuel_map.csv");
  HHV_REQUIRE_SHARED_DATA("engines/vecto_generic_175kW_6p9L_fuel_map.csv");
  HHV_REQUIRE_SHARED_DATA("engines/advisor_FC_CI119_fuel_map.csv");
  const EngineModel cat = load_shared("advisor_FC_CI205cat3126", 700.0);
  const EngineModel vecto = load_shared("vecto_generic_175kW_6p9L", 600.0);
  const EngineModel ci119 = load_shared("advisor_FC_CI119", 1000.0);
  const Shape s_cat = map_shape(cat, node_min_bsfc(cat));
  const Shape s_vecto = map_shape(vecto, node_min_bsfc(vecto));
  const Shape s_ci119 = map_shape(ci119, node_min_bsfc(ci119));  // no data below 30 % load: speed only
  const EngineModel& mine = default_engine();
  const Shape s = map_shape(mine, scan_min_bsfc(mine));
  // Low-load penalty: Cat 3126E ≈ 1.21, VECTO ≈ 1.08; ours must lie between them.
  EXPECT_GT(s.low_load_ratio, std::min(s_cat.low_load_ratio, s_vecto.low_load_ratio));
  EXPECT_LT(s.low_load_ratio, std::max(s_cat.low_load_ratio, s_vecto.low_load_ratio));
  // Min-BSFC speed, normalized over [idle, max]: CI119 0.2, VECTO 0.5, Cat 0.54.
  const double lo = std::min({s_cat.normalized_speed, s_vecto.normalized_speed, s_ci119.normalized_speed});
  const double hi = std::max({s_cat.normalized_speed, s_vecto.normalized_speed, s_ci119.normalized_speed});
  EXPECT_GE(s.normalized_speed, lo);
  EXPECT_LE(s.normalized_speed, hi);
  // Min BSFC between the best real map (VECTO, 191) and the oldest (CI119, 220).
  EXPECT_GT(scan_min_bsfc(mine).bsfc_g_per_kWh, node_min_bsfc(vecto).bsfc_g_per_kWh);
  EXPECT_LT(scan_min_bsfc(mine).bsfc_g_per_kWh, node_min_bsfc(ci119).bsfc_g_per_kWh);
}

}  // namespace
}  // namespace hhv
