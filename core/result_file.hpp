// HDF5 result files (DESIGN.md "Results"). One file per run:
//   /            attributes tool_version, git_commit, command_line, utc_time, config_toml
//   /series/<n>  time-aligned 1-D signals, each with a `units` attribute
//   /summary     the run's Summary: one attribute per item plus `<key>.units`; NamedValues become
//                a subgroup /summary/<key> with one attribute per name
//   any other    datasets written with write_dataset (grids, tables, cost-to-go), with `units`
//
// Nothing lost: the file is built in memory (HDF5's core driver) and written by commit() the way
// core/output_file.hpp writes every output (a temporary OUT.tmp-PID removed on an interruption,
// fsync, rename onto OUT, fsync of the directory); a ResultFile destroyed without commit() (an
// exception, Ctrl-C) leaves nothing on disk and any earlier file of the same name untouched. A
// failed write is an OutputError naming the file and the system's cause ("File too large").
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/output_file.hpp"
#include "core/summary.hpp"

namespace hhv {

class ResultFile {
 public:
  /// Creates the file in memory and writes the root metadata attributes.
  /// @throws InputError if the directory does not exist or is not writable (check_output_path).
  ResultFile(std::filesystem::path path, const std::string& command_line, const std::string& config_toml);
  ~ResultFile();
  ResultFile(const ResultFile&) = delete;
  ResultFile& operator=(const ResultFile&) = delete;

  /// /series/<name>: a 1-D double signal with its units (e.g. "s", "MPa", "N*m").
  void write_series(const std::string& name, std::span<const double> values, const std::string& units);
  /// A dataset at an absolute path ("/grids/pressure_MPa"), shape `dims` (row-major), with units.
  void write_dataset(const std::string& path, std::span<const double> values, const std::vector<std::size_t>& dims,
                     const std::string& units);
  void write_dataset(const std::string& path, std::span<const float> values, const std::vector<std::size_t>& dims,
                     const std::string& units);
  void write_int_dataset(const std::string& path, std::span<const std::int32_t> values, const std::string& units);
  /// A string attribute on a group (created if needed).
  void write_attribute(const std::string& group, const std::string& name, const std::string& value);
  void write_summary(const Summary& summary);

  /// Writes the file onto its path (write_file_atomically).
  /// @throws OutputError when a write fails (nothing is then left on disk).
  void commit();

  const std::filesystem::path& path() const { return path_; }

 private:
  long long group(const std::string& path);  // opens (creating) a group; returns an hid_t
  void close();

  std::filesystem::path path_;
  long long file_ = -1;  // hid_t, kept opaque so this header does not pull in hdf5.h
};

/// Current UTC time as ISO 8601 ("2026-12-13T08:30:00Z").
std::string utc_now_iso8601();

}  // namespace hhv
