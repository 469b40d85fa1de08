// The driveline-vibration commands: modal, frf, response, sensitivity,
// calibrate-driveline, excitation engine|hpm, quarter-car. JSON keys, values against the library,
// result files, and exit 2 with one line and no file on bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

nlohmann::json json_of(const std::string& args) {
  const auto r = test::run_hhv(args + " --json");
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(ModalCommand, JsonListsAscendingFrequenciesWithTheRigidBodyModeAsZero) {
  test::TempDir dir;
  const auto out = dir.path() / "modal.h5";
  const auto j = json_of("modal --model phhv6 --mode hybrid --gear 1 -o " + test::quoted(out));
  const auto f = j["frequencies_Hz"].get<std::vector<double>>();
  ASSERT_EQ(f.size(), 6u);
  EXPECT_EQ(f[0], 0.0);
  for (std::size_t k = 1; k < f.size(); ++k) EXPECT_GT(f[k], f[k - 1]);
  EXPECT_EQ(j["dof_names"].size(), 6u);
  // The thesis's 14.2 Hz HPM mode is the damped natural frequency (docs/vibration.md).
  EXPECT_NEAR(j["damped_natural_frequencies_Hz"][2].get<double>(), 14.2, 0.07);
  EXPECT_TRUE(std::filesystem::exists(out));
  // --mass changes only the vehicle-body inertia: the 1st flexible mode moves down.
  const auto heavy = json_of("modal --model phhv6 --mode hpm --gear 1 --mass 10700");
  const auto light = json_of("modal --model phhv6 --mode hpm --gear 1 --mass 3300");
  EXPECT_LT(heavy["frequencies_Hz"][1].get<double>(), light["frequencies_Hz"][1].get<double>());
}

TEST(FrfCommand, JsonHasAnAmplitudeSeriesPerDof) {
  const auto j = json_of("frf --model original6 --mode engine --input engine --f-min 1 --f-max 50 --points 50");
  EXPECT_EQ(j["frequencies_Hz"].size(), 50u);
  for (const auto& name : j["dof_names"]) EXPECT_EQ(j["amplitude_rad_per_Nm"][name.get<std::string>()].size(), 50u);
}

TEST(CalibrateDrivelineCommand, IsReachableAndImprovesOnThePrior) {
  test::TempDir dir;
  const auto j = json_of("calibrate-driveline --restarts 0 -o " + test::quoted(dir.path() / "c.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "c.h5"));
  EXPECT_LT(j["cost"].get<double>(), j["prior_cost"].get<double>());
  EXPECT_EQ(j["frequencies_Hz"].size(), 13u);
}

TEST(ExcitationCommand, EngineJsonHasTheSpectrumKeys) {
  test::TempDir dir;
  const auto out = dir.path() / "e.h5";
  const auto j = json_of("excitation engine --speed-rpm 900 -o " + test::quoted(out));
  for (const char* key : {"mean_torque_Nm", "orders", "amplitudes_Nm", "max_harmonic_ratio", "lowest_frequency_Hz"})
    EXPECT_TRUE(j.contains(key)) << key;
  const auto orders = j["orders"].get<std::vector<double>>();
  const auto amps = j["amplitudes_Nm"].get<std::vector<double>>();
  ASSERT_EQ(orders.size(), amps.size());
  EXPECT_DOUBLE_EQ(orders[0], 0.5);
  EXPECT_NEAR(*std::max_element(amps.begin(), amps.end()) / j["mean_torque_Nm"].get<double>(),
              j["max_harmonic_ratio"].get<double>(), 1e-12);
  EXPECT_DOUBLE_EQ(j["largest_order"].get<double>(), 2.0);
  EXPECT_NEAR(j["lowest_frequency_Hz"].get<double>(), 30.0, 1e-9);  // order 2 at 900 rpm
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(ExcitationCommand, HpmLargestOrderAtEngineIdleIsTheThesis72Hz) {
  const auto j = json_of("excitation hpm --speed-rpm 241.7 --pressure-MPa 30");
  EXPECT_DOUBLE_EQ(j["largest_order"].get<double>(), 18.0);
  EXPECT_NEAR(j["largest_frequency_Hz"].get<double>(), 72.5, 0.01);
  EXPECT_NEAR(j["mean_torque_Nm"].get<double>(), j["ideal_torque_Nm"].get<double>(),
              0.02 * j["ideal_torque_Nm"].get<double>());
}

TEST(QuarterCarCommand, JsonGivesTwoFrequenciesPerVehicle) {
  const auto cev = json_of("quarter-car --vehicle cev");
  const auto ihv = json_of("quarter-car --vehicle ihv --frf --points 20");
  ASSERT_EQ(cev["frequencies_Hz"].size(), 2u);
  EXPECT_LT(ihv["frequencies_Hz"][1].get<double>(), cev["frequencies_Hz"][1].get<double>());
  EXPECT_EQ(ihv["frf_amplitude"]["tyre_deflection"].size(), 20u);
  test::TempDir dir;
  const auto file = dir.write("q.toml",
                              "sprung_mass_kg = 400\nunsprung_mass_kg = 40\nsuspension_stiffness_N_per_m = 20000\n"
                              "suspension_damping_Ns_per_m = 1500\ntyre_stiffness_N_per_m = 180000\n");
  const auto own = json_of("quarter-car --vehicle " + test::quoted(file) + " -o " + test::quoted(dir.path() / "q.h5"));
  EXPECT_EQ(own["frequencies_Hz"].size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "q.h5"));
}

TEST(ResponseCommand, HpmDrivingResonatesNearTheFirstNaturalFrequency) {
  test::TempDir dir;
  const auto out = dir.path() / "r.h5";
  const auto j = json_of(
      "response --model phhv6 --mode hpm --gear 1 --excitation hpm --speed-min-rpm 20 "
      "--speed-max-rpm 80 --points 31 -o " +
      test::quoted(out));
  EXPECT_EQ(j["speeds_rpm"].size(), 31u);
  // 18 pulses per revolution excite the 12.9 Hz mode at about 12.9 × 60 / 18 = 43 rpm.
  const double at = j["peak_at_speed_rpm"]["input"].get<double>();
  EXPECT_GT(at, 38.0);
  EXPECT_LT(at, 50.0);
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(SensitivityCommand, StifferHpmClutchRaisesTheHpmMode) {
  const auto j = json_of(
      "sensitivity --model phhv6 --mode hybrid --parameter hpm-clutch-stiffness --values 500,1000,2000 "
      "--points 20");
  const auto f = j["frequencies_Hz"].get<std::vector<std::vector<double>>>();
  ASSERT_EQ(f.size(), 3u);
  EXPECT_LT(f[0][2], f[1][2]);
  EXPECT_LT(f[1][2], f[2][2]);
}

TEST(VibrationCommands, BadInputExitsTwoWithOneLineAndNoOutputFile) {
  test::TempDir dir;
  const auto out = dir.path() / "bad.h5";
  struct Case {
    std::string args, expected;
  } cases[] = {
      {"modal --model phhv6 --mode flying", "unknown mode 'flying'"},
      {"modal --model nosuch", "nosuch"},
      {"modal --model phhv6 --gear 9", "gear 9"},
      {"frf --model phhv6 --mode hpm --input engine", "no node 'engine'"},
      {"excitation engine --speed-rpm 100", "must be within the engine's idle"},
      {"excitation engine --speed-rpm 900 --load 2", "load 2 must be in [0, 1]"},
      {"excitation hpm --speed-rpm 900 --pressure-MPa 0.5", "HPM pressures"},
      {"excitation hpm --speed-rpm -5", "must be > 0"},
      {"quarter-car --vehicle nosuch", "nosuch"},
      {"response --model phhv6 --mode hpm --excitation engine", "no node 'engine'"},
      {"sensitivity --parameter mass --values -1", "vehicle mass -1"},
      {"vibration modes", ""},  // no "vibration" group: each command is top-level
  };
  for (const auto& c : cases) {
    const auto r = test::run_hhv(c.args + " -o " + test::quoted(out));
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.expected)) << c.args;
    EXPECT_EQ(test::line_count(r.err), 1) << c.args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

}  // namespace
}  // namespace hhv
