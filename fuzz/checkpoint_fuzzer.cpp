// A sweep checkpoint's text (design/checkpoint.hpp) for a study of 3 result and 2 timing columns.
#include "design/checkpoint.hpp"
#include "fuzz/harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hhv::fuzz::only_input_errors([&] {
    const auto records =
        hhv::design::Checkpoint::parse(hhv::fuzz::text_of(data, size), "fuzz.checkpoint", "0123456789abcdef", 3, 2);
    for (const auto& [index, r] : records)
      hhv::fuzz::require(r.index == index && r.row.size() == 3 && r.timing.size() == 2, "records of the widths");
  });
  return 0;
}
