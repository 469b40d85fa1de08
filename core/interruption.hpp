// What an interrupted run leaves behind: nothing it did not mean to keep.
//
// A file being written registers here for as long as it is incomplete (a result file's temporary,
// core/output_file.hpp), or as a file kept on purpose (a sweep's checkpoint, to resume from). Once
// the command layer has called install_interruption_handlers(), SIGINT, SIGTERM and SIGHUP:
//   - remove every registered temporary;
//   - print one line on stderr naming the signal, what was removed and what was kept;
//   - end the process with exit code 128 + the signal's number (SIGHUP 129, SIGINT 130, SIGTERM 143).
// Records of a checkpoint are on disk as each is appended (design/checkpoint.hpp: one write(2) and
// fdatasync per point), so there is nothing left to flush.
//
// How: install_interruption_handlers() blocks the three signals in the calling thread, which every
// thread started later (OpenMP's, MPI's) inherits, and starts one thread that waits for them with
// sigwait(2). That thread takes the registry's lock and never gives it back, so no temporary can be
// created (create_temporary runs the creation under the lock) or renamed into place after it has
// cleaned up. SIGXFSZ is ignored: a write beyond the file-size limit (ulimit -f) then fails with
// EFBIG and is reported by the writer as an error, instead of killing the process without a word.
// Without the handlers (the library used on its own) the registry only costs a lock per file.
#pragma once

#include <filesystem>
#include <functional>

namespace hhv {

/// Installs the handling above; call once, first thing in main, before any thread is started.
void install_interruption_handlers();

/// A registration of one file, released when destroyed (or by release()).
class InterruptRegistration {
 public:
  /// Runs `create` (which creates the temporary at `path`) under the registry's lock and registers
  /// `path` to be removed on an interruption. @throws what `create` throws (then nothing is registered).
  static InterruptRegistration create_temporary(const std::filesystem::path& path, const std::function<void()>& create);
  /// Registers `path` as a file an interruption keeps (its message names it).
  static InterruptRegistration keep(const std::filesystem::path& path);

  InterruptRegistration() = default;
  InterruptRegistration(InterruptRegistration&& other) noexcept;
  InterruptRegistration& operator=(InterruptRegistration&& other) noexcept;
  ~InterruptRegistration();

  /// Runs `action` (e.g. the rename of the finished temporary onto its final name) under the
  /// registry's lock and then forgets the file, so that an interruption sees it either before the
  /// action or not at all.
  void release_after(const std::function<void()>& action);
  void release();

 private:
  explicit InterruptRegistration(long id) : id_(id) {}
  long id_ = -1;
};

}  // namespace hhv
