#include "core/vehicle_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

// `toml` inherits what it leaves out from the PHHV preset (on line 1: the file's lines are one lower).
std::string error_of(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  try {
    parse_vehicle("base = 'phhv'\n" + toml, "v.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string error_of_without_base(const std::string& toml) {
  try {
    parse_vehicle(toml, "v.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(VehicleConfig, PresetsCarryTheThesisValues) {
  const auto phhv = load_vehicle("phhv");
  EXPECT_EQ(phhv.kind, VehicleKind::Phhv);
  EXPECT_DOUBLE_EQ(phhv.vehicle.mass, 7000.0);
  EXPECT_DOUBLE_EQ(phhv.vehicle.wheel_radius, 0.439);
  EXPECT_EQ(phhv.driveline.gear_ratios, (std::vector<double>{6.62, 4.1, 2.36, 1.53, 1.0, 0.72}));
  EXPECT_DOUBLE_EQ(phhv.driveline.final_drive_ratio, 4.55);
  EXPECT_NEAR(phhv.hpm.displacement, 107e-6, 1e-18);
  EXPECT_DOUBLE_EQ(phhv.hpm.gear_ratio, 2.0);
  EXPECT_NEAR(phhv.hpa.pressure_min, 17e6, 1e-6);
  EXPECT_NEAR(phhv.hpa.gas_volume, 0.070, 1e-15);
  EXPECT_NEAR(phhv.engine.idle_speed, units::rpm_to_rad_per_s(800.0), 1e-12);
  const auto original = load_vehicle("original");
  EXPECT_EQ(original.kind, VehicleKind::Original);
  EXPECT_FALSE(original.has_hydraulics());
}

TEST(VehicleConfig, AnOverrideWithANewlineIsRefusedOnOneLine) {
  try {
    (void)load_vehicle("phhv", {"hpa.gas_volume_L=80\nvehicle.mass_kg=-5"});
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_NE(m.find("hpa.gas_volume_L=80\\x0avehicle.mass_kg=-5: contains a control character"), std::string::npos) << m;
  }
}

TEST(VehicleConfig, ResolvedTomlReadsBackToTheSameConfiguration) {
  const auto phhv = load_vehicle("phhv", {"hpa.gas_volume_L=83.5", "vehicle.mass_kg=3300"});
  const std::string text = to_toml(phhv);
  EXPECT_EQ(to_toml(parse_vehicle(text, "round-trip.toml")), text);
  EXPECT_THAT(text, HasSubstr("gas_volume_L = 83.5"));
  EXPECT_THAT(text, HasSubstr("mass_kg = 3300"));
  EXPECT_THAT(to_toml(load_vehicle("original")), ::testing::Not(HasSubstr("[hpm]")));
}

TEST(VehicleConfig, OverridesSetAnyKeyInItsExternalUnit) {
  const auto v = load_vehicle("phhv", {"hpm.displacement_cc=250", "hpa.pressure_min_MPa=12", "engine.map=physics"});
  EXPECT_NEAR(v.hpm.displacement, 250e-6, 1e-18);
  EXPECT_NEAR(v.hpa.pressure_min, 12e6, 1e-6);
}

// Issue 19, item 18: README's engine-map example on the physics preset. The override of the map
// kind replaces the file's engine, whose physics keys go with it (they were refused as unknown); the
// map files given by the override are relative to the working directory, not to the preset's
// folder; a physics key given by an override beside engine.map=csv is still refused (it would do
// nothing), and the resolved vehicle has no physics key left.
TEST(VehicleConfig, AnEngineMapOverrideOnThePhysicsPresetReplacesItsEngine) {
  test::TempDir dir;
  const std::filesystem::path engines = HHV_SOURCE_DIR "/data/engines";
  std::filesystem::copy_file(engines / "hhv_default_diesel_fuel_map.csv", dir.path() / "F.csv");
  std::filesystem::copy_file(engines / "hhv_default_diesel_max_torque.csv", dir.path() / "T.csv");
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  const std::vector<std::string> csv{"engine.map=csv", "engine.fuel_map_csv=F.csv", "engine.max_torque_csv=T.csv"};
  VehicleConfig v;
  std::string refused;
  try {
    v = load_vehicle("phhv", csv);
    std::vector<std::string> more = csv;
    more.push_back("engine.bore_mm=100");
    (void)load_vehicle("phhv", more);
  } catch (const InputError& e) {
    refused = e.what();
  }
  std::filesystem::current_path(cwd);
  EXPECT_EQ(v.engine.map_source, EngineMapSource::Csv);
  EXPECT_EQ(v.engine.fuel_map_csv, "F.csv");
  EXPECT_THAT(to_toml(v), ::testing::Not(HasSubstr("bmep_peak_MPa")));
  EXPECT_THAT(refused, HasSubstr("override engine.bore_mm=100: unknown key 'engine.bore_mm'"));
}

// Issue 19, silent defaults: a partial file without a base is refused naming what it leaves out;
// with base = "phhv" (a preset) or a file relative to it, it inherits the rest; a PHHV on an
// 'original' base must give the hydraulics the base has not; a base that includes itself is refused.
TEST(VehicleConfig, APartialFileNamesItsBaseOrIsRefusedNamingWhatItLeavesOut) {
  EXPECT_THAT(error_of_without_base("[vehicle]\nmass_kg = 7000\n"),
              HasSubstr("v.toml: 74 keys not given (vehicle.name, vehicle.kind, vehicle.rolling_resistance, "
                        "vehicle.frontal_area_m2, ...)"));
  EXPECT_THAT(error_of_without_base(""), HasSubstr("v.toml: 75 keys not given"));
  const VehicleConfig heavier = parse_vehicle("base = 'phhv'\n[vehicle]\nmass_kg = 9000\n", "v.toml");
  VehicleConfig phhv = load_vehicle("phhv");
  EXPECT_EQ(heavier.vehicle.mass, 9000.0);
  phhv.vehicle.mass = 9000.0;
  EXPECT_EQ(heavier, phhv);

  test::TempDir dir;
  (void)dir.write("mine.toml", "base = 'phhv'\n[hpa]\ngas_volume_L = 90\n");
  const auto on_mine = dir.write("on_mine.toml", "base = 'mine.toml'\n[vehicle]\nname = 'mine2'\n");
  const VehicleConfig v = load_vehicle(on_mine.string());
  EXPECT_NEAR(v.hpa.gas_volume, 0.090, 1e-15);
  EXPECT_EQ(v.name, "mine2");

  const auto hybrid = dir.write("hybrid.toml", "base = 'original'\n[vehicle]\nkind = 'phhv'\n");
  try {
    (void)load_vehicle(hybrid.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("hybrid.toml: 24 keys not given (hpm.displacement_cc"));
  }
  const auto loop = dir.write("loop.toml", "base = 'loop.toml'\n");
  try {
    (void)load_vehicle(loop.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("more than 8 bases in a row"));
  }
  EXPECT_THAT(error_of_without_base("base = 3\n"), HasSubstr("v.toml:1: base must name the preset or file"));
}

TEST(VehicleConfig, UnknownKeysNameFileLineAndTheKnownKeys) {
  EXPECT_THAT(error_of("[vehicle]\nmass_kg = 7000\nmas_kg = 1\n"),
              HasSubstr("v.toml:4: unknown key 'vehicle.mas_kg' (known keys there:"));
  EXPECT_THAT(error_of("[vehicel]\nmass_kg = 7000\n"), HasSubstr("unknown key 'vehicel.mass_kg' (no such section)"));
  EXPECT_THAT(error_of("", {"vehicle.nope=3"}), HasSubstr("override vehicle.nope=3: unknown key"));
}

TEST(VehicleConfig, WrongTypesAndImpossibleValuesAreRefusedWithTheRule) {
  EXPECT_THAT(error_of("[vehicle]\nmass_kg = \"heavy\"\n"),
              HasSubstr("v.toml:3: vehicle.mass_kg must be a number, got a string"));
  EXPECT_THAT(error_of("[vehicle]\nmass_kg = -5\n"),
              HasSubstr("v.toml:3: vehicle.mass_kg = -5 must be in [500, 60000]"));
  EXPECT_THAT(error_of("[hpm]\ndisplacement_cc = 0\n"),
              HasSubstr("v.toml:3: hpm.displacement_cc = 0 must be in [1, 2000]"));
  EXPECT_THAT(error_of("[driveline]\ngear_efficiencies = [0.9, 1.2]\n"),
              HasSubstr("driveline.gear_efficiencies[1] = 1.2 must be in (0, 1]"));
  EXPECT_THAT(error_of("[driveline]\ngear_ratios = [3, 4]\ngear_efficiencies = [0.9, 0.9]\n"),
              HasSubstr("must decrease"));
  EXPECT_THAT(error_of("[driveline]\ngear_ratios = [3, 2]\n"),
              HasSubstr("gear_efficiencies has 6 entries, driveline.gear_ratios has 2"));
  EXPECT_THAT(error_of("[hpa]\npressure_min_MPa = 30\npressure_max_MPa = 20\n"),
              HasSubstr("v.toml:4: hpa.pressure_max_MPa = 20 must be > hpa.pressure_min_MPa = 30"));
  EXPECT_THAT(error_of("[vehicle]\nkind = \"bus\"\n"), HasSubstr("vehicle.kind = 'bus' must be one of phhv, original"));
  EXPECT_THAT(error_of("[vehicle]\nmass_kg = = 3\n"), HasSubstr("v.toml:3: TOML syntax error"));
  EXPECT_THAT(error_of("[vehicle]\nkind = \"original\"\n[hpm]\ndisplacement_cc = 100\n"),
              HasSubstr("[hpm] given for a vehicle of kind 'original'"));
  EXPECT_THAT(error_of("", {"novalue"}), HasSubstr("expected section.key=value"));
}

TEST(VehicleConfig, UnknownPresetListsTheAvailableOnes) {
  try {
    load_vehicle("tractor");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tractor"));
    EXPECT_THAT(e.what(), HasSubstr("phhv"));
  }
}

}  // namespace
}  // namespace hhv

namespace hhv {
namespace {

TEST(VehicleConfig, HugeAndMissingFilesAreRefusedBeforeParsing) {
  test::TempDir dir;
  const auto huge = dir.write("huge.toml", "[vehicle]\n");
  std::filesystem::resize_file(huge, 100u << 20);  // sparse 100 MB file
  try {
    load_vehicle(huge.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("larger than 1 MiB"));
  }
  EXPECT_THROW(load_vehicle((dir.path() / "absent.toml").string()), InputError);
  const auto binary = dir.write("binary.toml", std::string("[vehicle]\nname = \"a\0b\"\n", 22));
  EXPECT_THROW(load_vehicle(binary.string()), InputError);
}

}  // namespace
}  // namespace hhv
