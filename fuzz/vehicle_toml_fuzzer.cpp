// A vehicle TOML, as a truck (core/vehicle_config.hpp) and as an EV (core/ev_config.hpp); a file
// that loads writes a resolved TOML that reads back to the same vehicle.
#include "core/ev_config.hpp"
#include "core/vehicle_config.hpp"
#include "fuzz/harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = hhv::fuzz::text_of(data, size);
  hhv::fuzz::only_input_errors([&] {
    const hhv::VehicleConfig v = hhv::parse_vehicle(text, "fuzz.toml");
    hhv::fuzz::require(hhv::parse_vehicle(hhv::to_toml(v), "resolved.toml") == v, "truck: resolved TOML reads back");
  });
  hhv::fuzz::only_input_errors([&] {
    const hhv::EvConfig v = hhv::parse_ev_config(text, "fuzz.toml");
    hhv::fuzz::require(hhv::parse_ev_config(hhv::to_toml(v), "resolved.toml") == v, "EV: resolved TOML reads back");
  });
  return 0;
}
