// --set overrides (core/config.hpp TomlReader): each line of the input one "key=value", applied to
// the PHHV preset as `hhv ... --set` applies them.
#include <fstream>
#include <sstream>
#include <vector>

#include "core/vehicle_config.hpp"
#include "fuzz/harness.hpp"

namespace {
const std::string& preset() {
  static const std::string text = [] {
    std::ifstream in(HHV_SOURCE_DIR "/data/vehicles/phhv.toml", std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  return text;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> overrides;
  std::istringstream lines(hhv::fuzz::text_of(data, size));
  for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  hhv::fuzz::only_input_errors([&] { (void)hhv::parse_vehicle(preset(), "phhv.toml", overrides); });
  return 0;
}
