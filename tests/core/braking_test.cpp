// The [braking] section of the vehicle TOML (core/braking.hpp, read by core/vehicle_config.cpp):
// presets carry it, it round-trips, and inconsistent lists are refused naming the key and rule.
#include "core/braking.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/vehicle_config.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    load_vehicle("phhv", overrides, HHV_SOURCE_DIR "/data");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BrakingConfig, PresetsCarryTheGeometryAndItRoundTrips) {
  for (const char* name : {"phhv", "original"}) {
    const VehicleConfig v = load_vehicle(name, {}, HHV_SOURCE_DIR "/data");
    EXPECT_EQ(v.braking.load_points, (std::vector<double>{3300, 7000, 10700})) << name;
    EXPECT_EQ(v.braking.cg_to_front_axle, (std::vector<double>{1.71, 2.5, 2.74})) << name;
    const std::string text = to_toml(v);
    EXPECT_THAT(text, HasSubstr("[braking]"));
    EXPECT_THAT(text, HasSubstr("cg_height_m = [0.8, 1.14, 1.25]"));
    EXPECT_EQ(to_toml(parse_vehicle(text, "rt.toml")), text);
  }
}

TEST(BrakingConfig, InconsistentListsAreRefused) {
  EXPECT_THAT(error_of({"braking.cg_height_m=[1.0, 1.1]"}), HasSubstr("as many entries as braking.load_points_kg"));
  EXPECT_THAT(error_of({"braking.load_points_kg=[7000, 3300, 10700]"}),
              HasSubstr("braking.load_points_kg must increase"));
  EXPECT_THAT(error_of({"braking.cg_to_front_axle_m=[1.71, 4.5, 2.74]"}),
              HasSubstr("braking.cg_to_front_axle_m = 4.5 must be in (0, vehicle.wheelbase_m = 4.06)"));
  EXPECT_THAT(error_of({"braking.front_brake_share=[0.7, 0.99, 0.5]"}), HasSubstr("braking.front_brake_share"));
}

}  // namespace
}  // namespace hhv
