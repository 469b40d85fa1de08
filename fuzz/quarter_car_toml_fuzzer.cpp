// A quarter-car TOML (vibration/quarter_car.hpp).
#include "fuzz/harness.hpp"
#include "vibration/quarter_car.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hhv::fuzz::only_input_errors(
      [&] { (void)hhv::vibration::parse_quarter_car(hhv::fuzz::text_of(data, size), "fuzz.toml"); });
  return 0;
}
