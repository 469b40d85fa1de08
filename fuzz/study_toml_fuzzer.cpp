// A study TOML (design/study.hpp) as a sweep and as an optimization; a study that loads writes a
// resolved TOML that reads back to the same fingerprint.
#include "design/study.hpp"
#include "fuzz/harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = hhv::fuzz::text_of(data, size);
  for (const char* kind : {"sweep", "optimize"}) {
    hhv::fuzz::only_input_errors([&] {
      const hhv::design::Study s = hhv::design::parse_study(text, "fuzz.toml", kind);
      const hhv::design::Study back = hhv::design::parse_study(hhv::design::to_toml(s), "resolved.toml", kind);
      hhv::fuzz::require(back.fingerprint() == s.fingerprint(), "resolved study reads back to its fingerprint");
    });
  }
  return 0;
}
