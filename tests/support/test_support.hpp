// Shared helpers for the test suites: running the real `hhv` binary, finding the reference data
// beside the project, and scratch directories that clean up after themselves.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace hhv::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs the built `hhv` with the given argument string (shell-quoted by the caller), stdin closed.
CommandResult run_hhv(const std::string& args);

/// A path in single quotes for the shell command line of run_hhv().
std::string quoted(const std::filesystem::path& p);

/// Number of '\n' in a text (a one-line error message has exactly one).
int line_count(const std::string& s);

/// Runs `hhv args -o DIR/r.h5` and expects it to fail: exit code `code`, nothing on stdout, one
/// line on stderr containing `expect`, and no result file.
void expect_failure(const std::string& args, int code, const std::string& expect);

/// ../shared/data (or $HHV_SHARED_DATA); empty path when it is not there.
std::filesystem::path shared_data_dir();

/// A fresh directory under the system temp dir, removed with its contents on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  /// Writes `content` to path()/name and returns the full path.
  std::filesystem::path write(const std::string& name, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

}  // namespace hhv::test

/// Skips the current test when ../shared/data (or the given sub-path of it) is absent.
#define HHV_REQUIRE_SHARED_DATA(subpath)                                        \
  do {                                                                          \
    if (::hhv::test::shared_data_dir().empty() ||                               \
        !std::filesystem::exists(::hhv::test::shared_data_dir() / (subpath))) { \
      GTEST_SKIP() << "reference data " << (subpath) << " not available";       \
    }                                                                           \
  } while (false)
