// Output files are written whole or not at all.
//
// Every file hhv writes (the HDF5 result files of core/result_file.hpp, built in memory; the CSV
// engine maps of write_engine_csv, `hhv simulate --schedule-out`, `hhv calibrate-driveline
// --write`) goes first to a temporary OUT.tmp-PID in the output's own directory, registered with core/interruption.hpp (a
// signal removes it), is fsynced, renamed onto OUT, and the directory is fsynced after the rename.
// An earlier OUT stays untouched until the rename. Temporaries OUT.tmp-PID left by a process that is
// no longer alive (killed by SIGKILL, a crash, a power cut) are removed by the next run that writes
// the same OUT (same machine: a PID is only meaningful there).
//
// A write that fails (EFBIG beyond `ulimit -f`, ENOSPC, EIO) is an OutputError naming the file and
// the system's cause (exit 4), the temporary removed; a path that cannot be an output (no such
// directory, a directory, a device) is an InputError (exit 2), raised before any computation.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace hhv {

/// Checks before any computation that `path` can be written (its directory exists, is a directory
/// and writable; the name is not a directory and, if it exists, a regular file: renaming onto a
/// device node or a FIFO would replace it). @throws InputError naming the path.
void check_output_path(const std::filesystem::path& path);

/// OUT.tmp-PID for this process.
std::filesystem::path temporary_path_for(const std::filesystem::path& output);

/// Removes OUT.tmp-PID files beside `output` whose process is no longer alive.
void remove_stale_temporaries(const std::filesystem::path& output);

/// write(2) of all of `data` to `fd` (partial writes continued). @throws OutputError naming `path`
/// and errno's cause.
void write_all(int fd, std::string_view data, const std::filesystem::path& path);

/// Writes `text` to `output` as described above (temporary, fsync, rename, fsync of the directory).
/// @throws InputError for an impossible path, OutputError when a write fails.
void write_file_atomically(const std::filesystem::path& output, std::string_view text);

}  // namespace hhv
