// A rule-opt parameter file (controllers/rule_parameters_file.hpp), as `--rule-params FILE` reads it.
#include "controllers/rule_parameters_file.hpp"
#include "fuzz/harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hhv::fuzz::only_input_errors(
      [&] { (void)hhv::ctl::parse_rule_parameters(hhv::fuzz::text_of(data, size), "fuzz.toml"); });
  return 0;
}
