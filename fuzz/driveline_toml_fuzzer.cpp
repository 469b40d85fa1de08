// A torsional driveline network TOML (vibration/network.hpp); a network that loads writes a TOML
// that loads again.
#include "fuzz/harness.hpp"
#include "vibration/network.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hhv::fuzz::only_input_errors([&] {
    const hhv::vibration::Network n = hhv::vibration::parse_network(hhv::fuzz::text_of(data, size), "fuzz.toml");
    (void)hhv::vibration::parse_network(hhv::vibration::to_toml(n), "resolved.toml");
  });
  return 0;
}
