// What built this binary: the tool version and the git commit, stamped into every result file.
#pragma once

namespace hhv {

/// The project version (CMake's project(VERSION)), e.g. "0.1.0"; defined in core/version.cpp.
extern const char* const kToolVersion;

/// Short commit hash of the checkout at build time ("…-dirty" with uncommitted changes, "unknown"
/// outside git); defined in a file the build regenerates (cmake/write_git_commit.cmake).
const char* git_commit();

}  // namespace hhv
