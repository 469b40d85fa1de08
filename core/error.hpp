// Errors and checks (DESIGN.md "Errors"; STYLE.md lesson 4).
//
// Two kinds of failure, two kinds of check:
//  - bad user input (a file, a key, a flag) throws InputError; the CLI prints its one-line message
//    and exits 2. Its message names the file and line or the key, the value and the rule broken.
//  - an optimization with no feasible control sequence throws InfeasibleError; exit 3.
//  - an output that cannot be written (a full disk, the file-size limit, an I/O error) throws
//    OutputError naming the file and the system's cause; exit 4.
//  - a broken internal invariant is a programming error: HHV_ASSERT aborts in debug builds.
// Anything else escaping to main is an internal fault (exit 1).
#pragma once

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/format.hpp"

namespace hhv {

/// Bad input: configuration, data files, command-line values. CLI exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad value of one named parameter: a TOML key ("engine.compression_ratio") or a library option
/// ("points"). The message names it as well; key() lets the layer that knows where the value came
/// from point there: the config loader adds the file and line, the command layer the flag.
class ParameterError : public InputError {
 public:
  ParameterError(std::string key, const std::string& message) : InputError(message), key_(std::move(key)) {}
  const std::string& key() const noexcept { return key_; }

 private:
  std::string key_;
};

/// No control sequence satisfies the constraints. CLI exit code 3.
class InfeasibleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A result that cannot be written: a write, sync or rename failed (EFBIG, ENOSPC, EIO, ...). Exit 4.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Exit codes of the `hhv` executable, one place for all of them.
/// 4: the results could not be written (a result file or standard output: a full disk, the
///    file-size limit, an I/O error, a closed stream).
/// 128 + N: ended by signal N (SIGHUP 129, SIGINT 130, SIGTERM 143; core/interruption.hpp).
enum ExitCode : int { kExitOk = 0, kExitInternal = 1, kExitInput = 2, kExitInfeasible = 3, kExitOutput = 4 };

}  // namespace hhv

/// Throws hhv::InputError(message) unless cond holds. `message` is any expression convertible to
/// std::string and is evaluated only on failure.
#define HHV_THROW_UNLESS(cond, message)                         \
  do {                                                          \
    if (!(cond)) throw ::hhv::InputError(std::string(message)); \
  } while (false)

/// Internal invariant; aborts in debug builds, free in release builds.
#define HHV_ASSERT(cond) assert(cond)
