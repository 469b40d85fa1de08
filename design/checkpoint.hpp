// Checkpoint of a running sweep: one line per finished point, appended and flushed to disk
// (fdatasync) as each point finishes, beside the result file (path_for: OUT.h5.checkpoint). A
// killed or interrupted sweep leaves it behind (core/interruption.hpp names it as kept); read back,
// it gives the points not to compute again. The caller writes the result file once every point is
// done and then removes the checkpoint (as `hhv sweep` does, experiments/cli/sweep_files.hpp).
//
// Format (text, so that a torn write is detectable and a human can read it):
//   hhv-sweep-checkpoint 1 <fingerprint> <row width> <timing width>
//   P <point index> <row values…> | <timing values…> ;
// Values are C99 hex floats (%a): exact round trip. A line that does not parse whole (a write cut
// by a kill) is ignored and cut off before the next append; a header of another study (other
// fingerprint) or width is an InputError: the file belongs to a different sweep. So is a point
// recorded twice with different results (a row is a deterministic function of the study and the
// point; its timing is not, and may differ).
//
// One sweep at a time: the open Checkpoint holds an exclusive flock(2) on its file, and a second
// one on the same file is refused (InputError) instead of computing every point again beside it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/interruption.hpp"
#include "design/point_table.hpp"

namespace hhv::design {

class Checkpoint {
 public:
  static std::filesystem::path path_for(const std::filesystem::path& output);

  /// Finished points in the file at `path` (empty map when there is none), without locking it.
  /// @throws InputError when the file is of another study, malformed in its header or has
  ///         conflicting records, or is not a regular file.
  static std::map<std::size_t, PointRecord> read(const std::filesystem::path& path, const std::string& fingerprint,
                                                 std::size_t width, std::size_t timing_width);
  /// read() on the file's text (`source` names it in messages).
  static std::map<std::size_t, PointRecord> parse(std::string_view text, const std::string& source,
                                                  const std::string& fingerprint, std::size_t width,
                                                  std::size_t timing_width);

  /// Opens (creating with its header) and locks the checkpoint, reads its finished points and cuts
  /// a torn last line, ready for appending.
  /// @throws InputError as read() does, and when another process holds the lock.
  Checkpoint(std::filesystem::path path, const std::string& fingerprint, std::size_t width, std::size_t timing_width);
  ~Checkpoint();
  Checkpoint(const Checkpoint&) = delete;
  Checkpoint& operator=(const Checkpoint&) = delete;

  /// The points the file held when it was opened.
  const std::map<std::size_t, PointRecord>& finished() const { return finished_; }
  /// Appends one point (one write(2), continued if the system wrote only part) and fdatasyncs.
  /// @throws OutputError naming the cause (EFBIG, ENOSPC, EIO) when it fails.
  void append(const PointRecord& r);
  /// Closes and deletes the file (after the result file is committed).
  void remove();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::map<std::size_t, PointRecord> finished_;
  InterruptRegistration kept_;
};

}  // namespace hhv::design
