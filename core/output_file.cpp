#include "core/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <system_error>

#include "core/error.hpp"
#include "core/interruption.hpp"

namespace hhv {
namespace {

const std::string kTemporaryInfix = ".tmp-";

std::filesystem::path directory_of(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

// True when `pid` names no process of this machine (kill(2) with signal 0 only checks).
bool process_is_gone(long pid) { return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

// fsync(2) of the directory, so that a finished rename survives a crash of the machine.
void sync_directory(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw OutputError(path.string() + ": cannot open to sync: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw OutputError(path.string() + ": cannot sync to disk: " + std::strerror(err));
}

}  // namespace

void check_output_path(const std::filesystem::path& path) {
  std::error_code ec;
  HHV_THROW_UNLESS(!path.empty(), "output path is empty");
  HHV_THROW_UNLESS(!std::filesystem::is_directory(path, ec), path.string() + ": output path is a directory");
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw InputError(path.string() + ": output path exists and is not a regular file (a device, FIFO or socket)");
  const auto dir = directory_of(path);
  HHV_THROW_UNLESS(std::filesystem::is_directory(dir, ec),
                   path.string() + ": output directory '" + dir.string() + "' does not exist");
  HHV_THROW_UNLESS(::access(dir.c_str(), W_OK) == 0,
                   path.string() + ": output directory '" + dir.string() + "' is not writable");
}

std::filesystem::path temporary_path_for(const std::filesystem::path& output) {
  std::filesystem::path t = output;
  t += kTemporaryInfix + std::to_string(::getpid());
  return t;
}

void remove_stale_temporaries(const std::filesystem::path& output) {
  const std::string prefix = output.filename().string() + kTemporaryInfix;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(directory_of(output), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code rm;
    if (process_is_gone(std::stol(digits)) && entry.is_regular_file(rm)) std::filesystem::remove(entry.path(), rm);
  }
}

void write_all(int fd, std::string_view data, const std::filesystem::path& path) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError(path.string() + ": cannot write: " + std::strerror(n < 0 ? errno : EIO));
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

void write_file_atomically(const std::filesystem::path& output, std::string_view text) {
  check_output_path(output);
  remove_stale_temporaries(output);
  const std::filesystem::path temp = temporary_path_for(output);
  int fd = -1;
  InterruptRegistration registration = InterruptRegistration::create_temporary(temp, [&] {
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw OutputError(temp.string() + ": cannot create: " + std::strerror(errno));
  });
  try {
    write_all(fd, text, output);
    if (::fsync(fd) != 0) throw OutputError(output.string() + ": cannot sync to disk: " + std::strerror(errno));
    const int rc = ::close(fd);
    fd = -1;
    if (rc != 0) throw OutputError(output.string() + ": cannot write: " + std::strerror(errno));
    registration.release_after([&] {
      std::error_code ec;
      std::filesystem::rename(temp, output, ec);
      if (ec) throw OutputError(output.string() + ": cannot rename the finished file into place: " + ec.message());
    });
  } catch (...) {
    if (fd >= 0) ::close(fd);
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw;
  }
  sync_directory(directory_of(output));
}

}  // namespace hhv
