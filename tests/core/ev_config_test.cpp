#include "core/ev_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

std::string shipped(const std::string& name) {
  std::ifstream in(std::string(HHV_SOURCE_DIR) + "/data/vehicles/" + name + ".toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string error_of(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  try {
    parse_ev_config(toml, "ev.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(EvConfig, ShippedVehiclesLoad) {
  const auto cev = load_ev_config("suv_cev");
  EXPECT_EQ(cev.kind, EvKind::Cev);
  EXPECT_DOUBLE_EQ(cev.vehicle.mass, 2200.0);
  EXPECT_DOUBLE_EQ(cev.vehicle.drag_coefficient, 0.29);
  EXPECT_DOUBLE_EQ(cev.front.power_peak, 147e3);
  EXPECT_DOUBLE_EQ(cev.rear.reduction_ratio, 3.95);
  EXPECT_EQ(cev.battery.modules_in_series, 36);
  EXPECT_EQ(cev.battery.strings_in_parallel, 33);
  const auto iev = load_ev_config("suv_iev");
  EXPECT_EQ(iev.kind, EvKind::Iev);
  EXPECT_DOUBLE_EQ(iev.vehicle.mass, 2002.0);
  EXPECT_EQ(iev.front.machine, "in_wheel");
  EXPECT_EQ(iev.rear.machines, 2);
  EXPECT_DOUBLE_EQ(iev.iem.torque_max, 1250.0);
  const auto ihv = load_ev_config("suv_ihv");
  EXPECT_EQ(ihv.kind, EvKind::Ihv);
  EXPECT_DOUBLE_EQ(ihv.vehicle.mass, 2250.0);
  EXPECT_NEAR(ihv.ihm.displacement, 28e-6, 1e-18);
  EXPECT_DOUBLE_EQ(ihv.ihm.gear_ratio, 5.47);
  EXPECT_NEAR(ihv.ihm.speed_max, units::rpm_to_rad_per_s(8750.0), 1e-9);
  EXPECT_NEAR(ihv.chm.displacement, 80e-6, 1e-18);
  EXPECT_DOUBLE_EQ(ihv.cem.power_peak, 185e3);
  EXPECT_NEAR(ihv.hpa.gas_volume, 20e-3, 1e-15);
  EXPECT_NEAR(ihv.hpa.pressure_max, 40e6, 1e-6);
  EXPECT_EQ(ihv.ihm_per_axle, 2);
  // The resolved TOML reads back to the same configuration.
  for (const auto* c : {&cev, &iev, &ihv}) {
    const std::string text = to_toml(*c);
    EXPECT_EQ(parse_ev_config(text, "round-trip.toml"), *c) << c->name;
  }
}

TEST(EvConfig, ASectionOfAnotherKindIsRefusedAtItsLine) {
  // [iem] in the CEV file, written after the file's last line.
  std::string cev = shipped("suv_cev");
  ASSERT_FALSE(cev.empty());
  const int line = static_cast<int>(std::count(cev.begin(), cev.end(), '\n')) + 2;
  cev += "\n[iem]\ntorque_max_Nm = 1000\n";
  EXPECT_THAT(error_of(cev), HasSubstr("ev.toml:" + std::to_string(line) + ": [iem] given for a vehicle of kind 'cev'"));
  std::string ihv = shipped("suv_ihv");
  ihv += "\n[front]\nmachine = 'in_wheel'\n";
  EXPECT_THAT(error_of(ihv), HasSubstr("[front] given for a vehicle of kind 'ihv'"));
  EXPECT_THAT(error_of(shipped("suv_cev") + "\n[hpa]\ngas_volume_L = 3\n"), HasSubstr("[hpa] given for a vehicle of kind 'cev'"));
}

TEST(EvConfig, OverridesAndRulesNameTheKey) {
  const auto v = load_ev_config("suv_cev", {"vehicle.mass_kg=2400", "battery.strings_in_parallel=20", "front.power_peak_kW=100"});
  EXPECT_DOUBLE_EQ(v.vehicle.mass, 2400.0);
  EXPECT_EQ(v.battery.strings_in_parallel, 20);
  EXPECT_DOUBLE_EQ(v.front.power_peak, 100e3);
  EXPECT_THAT(error_of(shipped("suv_cev"), {"battery.soc_min=0.96"}),
              HasSubstr("override battery.soc_min=0.96: battery.soc_min = 0.96 must be < battery.soc_max = 0.95"));
  EXPECT_THAT(error_of(shipped("suv_ihv"), {"ihm.displacement_cc=0.5"}),
              HasSubstr("override ihm.displacement_cc=0.5: ihm.displacement_cc = 0.5 must be in [1, 2000]"));
  EXPECT_THAT(error_of(shipped("suv_ihv"), {"cem.reduction_ratio=2"}), HasSubstr("cem.reduction_ratio = 2 must be 1 / chm.gear_ratio"));
  const std::string cev = shipped("suv_cev");
  EXPECT_THAT(error_of(cev, {"rear.reduction_efficiency=1.5"}),
              HasSubstr("rear.reduction_efficiency = 1.5 must be in (0, 1]"));
  EXPECT_THAT(error_of(cev, {"front.nope=1"}), HasSubstr("unknown key 'front.nope'"));
}

TEST(EvConfig, MakesTheScaledCentralMotorTheInWheelMotorAndTheBattery) {
  HHV_REQUIRE_SHARED_DATA("electric_machines/advisor_MC_PM100_UQM.toml");
  const auto dir = test::shared_data_dir();
  const auto cev = load_ev_config("suv_cev");
  const auto cem = make_electric_machine(cev.front, cev, dir);
  EXPECT_NEAR(cem.power_peak(), 147e3, 1e-6);
  EXPECT_NEAR(cem.max_torque(0.0), 550.6 * 147e3 / 101.49e3, 1.0);
  EXPECT_NEAR(cev.front.reduction_ratio * cem.max_torque(0.0), 3146.0, 10.0);  // the I-PACE's 348 N·m × 9.04
  const auto iev = load_ev_config("suv_iev");
  const auto iem = make_electric_machine(iev.rear, iev, dir);
  EXPECT_EQ(iem.name(), "in_wheel");
  EXPECT_DOUBLE_EQ(iem.max_torque(0.0), 1250.0);
  const auto ihv = load_ev_config("suv_ihv");
  const auto central = make_electric_machine(ihv.cem, ihv, dir);
  EXPECT_NEAR(central.power_peak(), 185e3, 1e-6);

  HHV_REQUIRE_SHARED_DATA("batteries/advisor_ESS_LI7_saft_liion.toml");
  const auto pack = make_battery_pack(cev.battery, dir);
  EXPECT_NEAR(pack.open_circuit_voltage(0.6), 36 * 10.848, 1e-9);
  EXPECT_NEAR(units::J_to_kWh(pack.energy_capacity()), 89.6, 0.05);  // the I-PACE's 90 kWh
  RecordProperty("pack_energy_kWh", std::to_string(units::J_to_kWh(pack.energy_capacity())));
}

TEST(EvConfig, InWheelHpmGivesTable73Torque) {
  const auto ihv = load_ev_config("suv_ihv");
  const Hpm ihm(ihv.ihm);
  EXPECT_NEAR(ihm.torque_ideal(1.0, 40e6), 28e-6 * 40e6 / (2 * units::kPi), 1e-9);  // 178.25 N·m
  const double t1000 = ihm.torque_shaft(1.0, 40e6, units::rpm_to_rad_per_s(1000.0));
  const double t5000 = ihm.torque_shaft(1.0, 40e6, units::rpm_to_rad_per_s(5000.0));
  const double t8750 = ihm.torque_shaft(1.0, 40e6, units::rpm_to_rad_per_s(8750.0));
  EXPECT_NEAR(t1000, 160.0, 10.0);  // Table 7.3: 160 N·m
  EXPECT_NEAR(t5000, 160.0, 10.0);
  EXPECT_LT(t8750, t5000);
  RecordProperty("ihm_torque_1000rpm", std::to_string(t1000));
  RecordProperty("ihm_torque_5000rpm", std::to_string(t5000));
  RecordProperty("ihm_torque_8750rpm", std::to_string(t8750));
}

}  // namespace
}  // namespace hhv
