// An engine map CSV pair (core/engine.hpp load_engine_csv): the max-torque file, a NUL byte, the
// fuel map; then the model is asked for its torques and fuel across its speed range.
#include <algorithm>

#include "core/csv.hpp"
#include "core/engine.hpp"
#include "fuzz/harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = hhv::fuzz::text_of(data, size);
  const auto nul = std::min(text.find('\0'), text.size());
  hhv::fuzz::only_input_errors([&] {
    const hhv::CsvTable torque = hhv::CsvTable::parse(text.substr(0, nul), "max_torque.csv");
    const hhv::CsvTable fuel = hhv::CsvTable::parse(nul < text.size() ? text.substr(nul + 1) : "", "fuel_map.csv");
    const hhv::EngineModel model = hhv::load_engine_csv(fuel, torque);
    for (int i = 0; i <= 8; ++i) {
      const double w = model.idle_speed() + (model.max_speed() - model.idle_speed()) * i / 8;
      const double t = model.max_torque(w);
      hhv::fuzz::require(t >= 0.0 && model.drag_torque(w) <= 0.0, "full load >= 0 >= drag");
      (void)model.throttle(w, 0.5 * t);
    }
  });
  return 0;
}
