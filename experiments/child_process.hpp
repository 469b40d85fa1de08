// Running a program as a child process, its standard output and error captured in files: what
// `hhv reproduce` runs each experiment's `hhv` command and the report's renderer with.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace hhv::experiments {

struct ChildResult {
  int exit_code = 0;  ///< the program's, or 128 + the signal that ended it, or 127 if it could not be started
  double seconds = 0;
};

/// Runs `program` with `arguments` (argv[1...], no shell), standard input from /dev/null, standard
/// output into `stdout_file` and standard error into `stderr_file` (created or truncated), and waits
/// for it. The child starts with no signal blocked (hhv's commands block theirs for their own
/// handler thread, core/interruption.hpp, and the mask would be inherited) and is sent SIGTERM if
/// this process dies first, so that an interrupted run leaves no child computing on.
/// @throws OutputError when a capture file cannot be created.
ChildResult run_child(const std::filesystem::path& program, const std::vector<std::string>& arguments,
                      const std::filesystem::path& stdout_file, const std::filesystem::path& stderr_file);

/// The last line of a captured file that is not blank ("" when there is none): a failed hhv
/// command's one-line message.
std::string last_line(const std::filesystem::path& file);

}  // namespace hhv::experiments
