// Checkpoint of a running sweep: one line per finished point, appended and flushed to disk
// (fdatasync) as each point finishes, beside the result file (path_for: OUT.h5.checkpoint). A
// killed sweep leaves it behind; read back, it gives the points not to compute again. The caller
// writes the result file once every point is done and then removes the checkpoint (as `hhv sweep`
// does, experiments/cli/sweep_files.hpp). An interrupted sweep keeps it (core/interruption.hpp names
// it in its message).
//
// Format (text, so that a torn write is detectable and a human can read it):
//   hhv-sweep-checkpoint 1 <fingerprint> <row width> <timing width>
//   P <point index> <row values…> | <timing values…> ;
// Values are C99 hex floats (%a): exact round trip. A line that does not parse whole (a write cut
// by a kill) is ignored and cut off before the next append; a header of another study (other
// fingerprint) or width is an InputError: the file belongs to a different sweep.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/interruption.hpp"
#include "design/point_table.hpp"

namespace hhv::design {

class Checkpoint {
 public:
  static std::filesystem::path path_for(const std::filesystem::path& output);

  /// Finished points in the file at `path` (empty map when there is none).
  /// @throws InputError when the file is of another study or malformed in its header.
  static std::map<std::size_t, PointRecord> read(const std::filesystem::path& path, const std::string& fingerprint,
                                                 std::size_t width, std::size_t timing_width);

  /// Opens (creating with its header, or truncating a torn last line) for appending.
  Checkpoint(std::filesystem::path path, const std::string& fingerprint, std::size_t width, std::size_t timing_width);
  ~Checkpoint();
  Checkpoint(const Checkpoint&) = delete;
  Checkpoint& operator=(const Checkpoint&) = delete;

  /// Appends one point (one write(2), continued if the system wrote only part) and fdatasyncs.
  /// @throws OutputError naming the cause (EFBIG, ENOSPC, EIO) when it fails.
  void append(const PointRecord& r);
  /// Closes and deletes the file (after the result file is committed).
  void remove();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  InterruptRegistration kept_;
};

}  // namespace hhv::design
