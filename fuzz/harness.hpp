// What every fuzz harness holds its parser to (issue 19, "Fuzzing"): on any input it either returns
// or throws InputError (bad input: exit 2 in hhv), never anything else (an internal error, exit 1),
// and never crashes, leaks or reads out of bounds (ASan + UBSan). An escaping exception of another
// type aborts, which libFuzzer reports as a crash with the input that caused it.
//
// Each harness is one file fuzz/<name>_fuzzer.cpp defining LLVMFuzzerTestOneInput; make fuzz builds
// it with clang's libFuzzer (fuzz/CMakeLists.txt), ctest replays its corpus fuzz/corpus/<name>/
// with fuzz/replay_main.cpp in the normal and the sanitizer builds (tests/CMakeLists.txt).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "core/error.hpp"

namespace hhv::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `parse`; an InputError is the expected outcome of bad input, anything else aborts.
template <class F>
void only_input_errors(F&& parse) {
  try {
    parse();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: not an InputError: %s\n", e.what());
    std::abort();
  }
}

/// Aborts naming `what` unless `holds`: an invariant of a parse that succeeded.
inline void require(bool holds, const char* what) {
  if (holds) return;
  std::fprintf(stderr, "fuzz: invariant broken: %s\n", what);
  std::abort();
}

}  // namespace hhv::fuzz
