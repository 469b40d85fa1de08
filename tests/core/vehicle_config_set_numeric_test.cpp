// Setting one key of a loaded vehicle (core/vehicle_config.hpp set_numeric): for every numeric key
// of both presets it gives exactly the vehicle an override "key=value" gives when loading, and
// refuses exactly the values the loader refuses, with the same message; keys that are not numbers,
// unknown keys and the hydraulic keys of a vehicle without hydraulics are InputErrors naming the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/vehicle_config.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

std::string error_of_set(VehicleConfig v, const std::string& key, double value) {
  try {
    set_numeric(v, key, value);
    check_vehicle(v);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// The value of a key in the resolved TOML text, in the key's unit.
double value_in_toml(const VehicleConfig& v, const std::string& key) {
  const toml::table t = toml::parse(to_toml(v));
  return *t.at_path(key).value<double>();
}

TEST(VehicleConfigSetNumeric, EqualsTheLoadersOverrideForEveryNumericKeyOfBothPresets) {
  for (const char* preset : {"phhv", "original"}) {
    const VehicleConfig base = load_vehicle(preset);
    const std::vector<std::string> keys = numeric_keys(base);
    ASSERT_GT(keys.size(), 40u) << preset;
    for (const auto& key : keys) {
      const double now = value_in_toml(base, key);
      // The same value, a small change, one the rules admit less often, and one far outside.
      for (const double value : {now, now + 1.0, now * 1.37, now * 0.2, -now - 1.0}) {
        VehicleConfig set = base;
        std::string set_error;
        try {
          set_numeric(set, key, value);
          check_vehicle(set);
        } catch (const InputError& e) {
          set_error = e.what();
        }
        std::string load_error;
        VehicleConfig loaded;
        try {
          loaded = load_vehicle(preset, {key + "=" + format_number(value)});
        } catch (const InputError& e) {
          load_error = e.what();
        }
        SCOPED_TRACE(std::string(preset) + " " + key + " = " + format_number(value));
        if (load_error.empty()) {
          EXPECT_EQ(set_error, "");
          EXPECT_EQ(to_toml(set), to_toml(loaded));  // every field, written back exactly
        } else {
          ASSERT_NE(set_error, "");
          // The loader prefixes where the value came from; the rule's text is the same (a fraction
          // for an integer key is a TOML type error there, "must be an integer" in both).
          if (load_error.find("must be an integer") != std::string::npos)
            EXPECT_THAT(set_error, HasSubstr("must be an integer"));
          else
            EXPECT_THAT(load_error, HasSubstr(set_error));
        }
      }
    }
  }
}

TEST(VehicleConfigSetNumeric, ConvertsFromTheKeysUnitLikeTheLoader) {
  VehicleConfig v = load_vehicle("phhv");
  set_numeric(v, "hpa.gas_volume_L", 55.5);
  set_numeric(v, "hpm.displacement_cc", 80);
  set_numeric(v, "engine.idle_speed_rpm", 850);
  set_numeric(v, "engine.cylinders", 4);
  const VehicleConfig loaded = load_vehicle(
      "phhv", {"hpa.gas_volume_L=55.5", "hpm.displacement_cc=80", "engine.idle_speed_rpm=850", "engine.cylinders=4"});
  EXPECT_EQ(v.hpa.gas_volume, loaded.hpa.gas_volume);
  EXPECT_EQ(v.hpm.displacement, loaded.hpm.displacement);
  EXPECT_EQ(v.engine.idle_speed, loaded.engine.idle_speed);
  EXPECT_EQ(v.engine.cylinders, 4);
  EXPECT_DOUBLE_EQ(v.hpa.gas_volume, 0.0555);
}

TEST(VehicleConfigSetNumeric, RefusesWhatIsNotASingleNumberNamingTheKey) {
  const VehicleConfig phhv = load_vehicle("phhv");
  EXPECT_THAT(error_of_set(phhv, "hpa.no_such_key", 1),
              HasSubstr("unknown key 'hpa.no_such_key' (numeric keys there: "));
  EXPECT_THAT(error_of_set(phhv, "nosection.key", 1), HasSubstr("unknown key 'nosection.key'"));
  EXPECT_THAT(error_of_set(phhv, "driveline.gear_ratios", 3),
              HasSubstr("driveline.gear_ratios is an array of numbers"));
  EXPECT_THAT(error_of_set(phhv, "vehicle.name", 1), HasSubstr("vehicle.name is a string"));
  EXPECT_THAT(error_of_set(phhv, "hpm.isolate_at_zero_displacement", 1),
              HasSubstr("hpm.isolate_at_zero_displacement is true or false"));
  EXPECT_THAT(error_of_set(phhv, "engine.cylinders", 4.5), HasSubstr("engine.cylinders = 4.5 must be an integer"));
  EXPECT_THAT(error_of_set(phhv, "hpa.gas_volume_L", -1), HasSubstr("hpa.gas_volume_L = -1 must be in [0.1, 10000]"));
  EXPECT_THAT(error_of_set(phhv, "hpa.pressure_max_MPa", 10), HasSubstr("hpa.pressure_max_MPa = 10 must be > "));
  EXPECT_THAT(error_of_set(load_vehicle("original"), "hpa.gas_volume_L", 50),
              HasSubstr("hpa.gas_volume_L: a vehicle of kind 'original' has no hydraulic drive"));
}

}  // namespace
}  // namespace hhv
