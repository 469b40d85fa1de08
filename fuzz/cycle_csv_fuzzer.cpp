// A driving-cycle CSV (core/drive_cycle.hpp): split, checked, resampled.
#include "core/csv.hpp"
#include "core/drive_cycle.hpp"
#include "fuzz/harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hhv::fuzz::only_input_errors([&] {
    const auto cycle = hhv::DriveCycle::from_table(hhv::CsvTable::parse(hhv::fuzz::text_of(data, size), "fuzz.csv"), "fuzz");
    hhv::fuzz::require(cycle.time_s().size() == cycle.speed_mps().size(), "one speed per time");
    (void)cycle.acceleration_mps2();
  });
  return 0;
}
