#include "core/plant/signals.hpp"

#include <array>
#include <cassert>

#include "core/units.hpp"

namespace hhv::plant {
namespace {

using P = const OperatingPoint&;
constexpr std::array kColumns{
    SignalColumn{"speed_kmh", "km/h", [](P o) { return units::mps_to_kmh(o.speed); }},
    SignalColumn{"accel_mps2", "m/s^2", [](P o) { return o.accel; }},
    SignalColumn{"wheel_torque_Nm", "N*m", [](P o) { return o.wheel_torque; }},
    SignalColumn{"engine_speed_rpm", "rpm", [](P o) { return units::rad_per_s_to_rpm(o.engine_speed); }},
    SignalColumn{"engine_torque_Nm", "N*m", [](P o) { return o.engine_torque; }},
    SignalColumn{"engine_on", "1", [](P o) { return o.engine_running ? 1.0 : 0.0; }},
    SignalColumn{"fuel_rate_g_per_s", "g/s", [](P o) { return o.fuel_rate * 1e3; }},
    SignalColumn{"fuel_g", "g", [](P o) { return o.cost * 1e3; }},
    SignalColumn{"transition_fuel_g", "g", [](P o) { return o.transition_fuel * 1e3; }},
    SignalColumn{"transition_work_kJ", "kJ", [](P o) { return o.transition_work * 1e-3; }},
    SignalColumn{"transition_loss_kJ", "kJ", [](P o) { return o.transition_loss * 1e-3; }},
    SignalColumn{"hpm_torque_Nm", "N*m", [](P o) { return o.hpm_torque; }},
    SignalColumn{"hpm_speed_rpm", "rpm", [](P o) { return units::rad_per_s_to_rpm(o.hpm_speed); }},
    SignalColumn{"hpm_displacement", "1", [](P o) { return o.hpm_displacement; }},
    SignalColumn{"hpm_efficiency", "1", [](P o) { return o.hpm_efficiency; }},
    SignalColumn{"hpm_flow_L_per_s", "L/s", [](P o) { return o.hpm_flow * 1e3; }},
    SignalColumn{"hpm_wheel_torque_Nm", "N*m", [](P o) { return o.hpm_wheel_torque; }},
    SignalColumn{"engine_wheel_torque_Nm", "N*m", [](P o) { return o.engine_wheel_torque; }},
    SignalColumn{"brake_torque_Nm", "N*m", [](P o) { return o.brake_torque; }},
    SignalColumn{"pressure_MPa", "MPa", [](P o) { return o.pressure / 1e6; }},
    SignalColumn{"pressure_next_MPa", "MPa", [](P o) { return o.pressure_next / 1e6; }},
    SignalColumn{"gear", "1", [](P o) { return static_cast<double>(o.gear); }},
    SignalColumn{"mode", "1", [](P o) { return static_cast<double>(static_cast<int>(o.mode)); }},
};

}  // namespace

std::span<const SignalColumn> signal_columns() { return kColumns; }

std::vector<std::string> signal_names() {
  std::vector<std::string> n;
  for (const auto& c : kColumns) n.emplace_back(c.name);
  return n;
}

std::vector<std::string> signal_units() {
  std::vector<std::string> u;
  for (const auto& c : kColumns) u.emplace_back(c.unit);
  return u;
}

void signal_values(const OperatingPoint& point, std::span<double> out) {
  assert(out.size() == kColumns.size());
  for (std::size_t i = 0; i < kColumns.size(); ++i) out[i] = kColumns[i].value(point);
}

}  // namespace hhv::plant
