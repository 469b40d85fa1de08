#include "design/checkpoint.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"

namespace hhv::design {
namespace {

const char* kMagic = "hhv-sweep-checkpoint";

std::string header(const std::string& fp, std::size_t w, std::size_t tw) {
  return std::string(kMagic) + " 1 " + fp + " " + std::to_string(w) + " " + std::to_string(tw) + "\n";
}

bool parse_line(const std::string& line, std::size_t w, std::size_t tw, PointRecord& r) {
  std::istringstream in(line);
  std::string tok;
  if (!(in >> tok) || tok != "P") return false;
  if (!(in >> tok)) return false;
  char* end = nullptr;
  if (tok.find_first_not_of("0123456789") != std::string::npos) return false;
  errno = 0;
  const unsigned long long idx = std::strtoull(tok.c_str(), &end, 10);
  if (end == tok.c_str() || *end != '\0' || errno == ERANGE) return false;
  r.index = static_cast<std::size_t>(idx);
  r.row.clear();
  r.timing.clear();
  auto read_values = [&](std::vector<double>& out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!(in >> tok)) return false;
      const double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0') return false;
      out.push_back(v);
    }
    return true;
  };
  if (!read_values(r.row, w)) return false;
  if (!(in >> tok) || tok != "|") return false;
  if (!read_values(r.timing, tw)) return false;
  if (!(in >> tok) || tok != ";") return false;
  return !(in >> tok);
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// The length of `text` up to and including its last newline: what is left after cutting a torn line.
std::size_t whole_lines(std::string_view text) {
  const auto last = text.rfind('\n');
  return last == std::string_view::npos ? 0 : last + 1;
}

std::string read_all(int fd, const std::filesystem::path& path) {
  std::string text;
  char buffer[1 << 16];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, at);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path.string() + ": cannot read the checkpoint: " + std::strerror(errno));
    if (n == 0) return text;
    text.append(buffer, static_cast<std::size_t>(n));
    at += n;
  }
}

void refuse_a_non_file(const std::filesystem::path& path) {
  if (const std::string why = not_a_regular_file(path); !why.empty())
    throw InputError(path.string() + ": " + why +
                     " where the sweep's checkpoint goes; remove it or write the result elsewhere");
}

}  // namespace

std::filesystem::path Checkpoint::path_for(const std::filesystem::path& output) {
  return output.string() + ".checkpoint";
}

std::map<std::size_t, PointRecord> Checkpoint::parse(std::string_view text, const std::string& source,
                                                     const std::string& fingerprint, std::size_t width,
                                                     std::size_t timing_width) {
  std::map<std::size_t, PointRecord> out;
  text = text.substr(0, whole_lines(text));  // a last line without its newline: a torn write
  if (text.empty()) return out;              // a kill before the header was written
  const std::string want = header(fingerprint, width, timing_width);
  const auto first_end = text.find('\n');
  const std::string_view first = text.substr(0, first_end);
  if (first != std::string_view(want).substr(0, want.size() - 1)) {
    HHV_THROW_UNLESS(first.substr(0, std::strlen(kMagic)) == kMagic,
                     source + ": not a sweep checkpoint; remove it or write the result elsewhere");
    std::string shown(first.substr(0, 200));
    for (char& c : shown)
      if (static_cast<unsigned char>(c) < 0x20) c = '?';  // the message stays one line
    throw InputError(source + ": checkpoint of a different study or hhv build (header '" + shown +
                     "', this study '" + want.substr(0, want.size() - 1) +
                     "'); remove it to start afresh or write the result elsewhere");
  }
  std::map<std::size_t, std::size_t> line_of;  // point → the line that recorded it first
  std::size_t line_number = 1;
  PointRecord r;
  for (std::size_t at = first_end + 1; at < text.size(); ++line_number) {
    const std::size_t end = text.find('\n', at);
    const std::string line(text.substr(at, end - at));
    at = end + 1;
    if (!parse_line(line, width, timing_width, r)) continue;
    const auto [it, fresh] = out.try_emplace(r.index, r);
    if (fresh) {
      line_of[r.index] = line_number + 1;
    } else if (!same_bits(it->second.row, r.row)) {
      throw InputError(source + ":" + std::to_string(line_number + 1) + ": point " + std::to_string(r.index) +
                       " is recorded again with other results than at line " + std::to_string(line_of[r.index]) +
                       ": the checkpoint mixes two studies; remove it to start afresh");
    }
  }
  return out;
}

std::map<std::size_t, PointRecord> Checkpoint::read(const std::filesystem::path& path, const std::string& fingerprint,
                                                    std::size_t width, std::size_t timing_width) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) && !std::filesystem::is_symlink(path, ec)) return {};  // a fresh study
  refuse_a_non_file(path);
  std::ifstream in(path, std::ios::binary);
  HHV_THROW_UNLESS(in.good(), path.string() + ": cannot read the checkpoint");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path.string(), fingerprint, width, timing_width);
}

Checkpoint::Checkpoint(std::filesystem::path path, const std::string& fingerprint, std::size_t width,
                       std::size_t timing_width)
    : path_(std::move(path)) {
  for (;;) {
    std::error_code ec;
    if (std::filesystem::exists(path_, ec) || std::filesystem::is_symlink(path_, ec)) refuse_a_non_file(path_);
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    HHV_THROW_UNLESS(fd_ >= 0, path_.string() + ": cannot open the checkpoint for writing: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      HHV_THROW_UNLESS(err != EWOULDBLOCK,
                       path_.string() + ": another sweep of the same output is running (it holds this checkpoint's "
                                        "lock); let it finish or write the result elsewhere");
      throw InputError(path_.string() + ": cannot lock the checkpoint: " + std::strerror(err));
    }
    // The sweep that held the lock may have finished and removed the file meanwhile: then lock anew.
    struct stat held {}, named {};
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino)
      break;
    ::close(fd_);
    fd_ = -1;
  }
  try {
    const std::string text = read_all(fd_, path_);
    finished_ = parse(text, path_.string(), fingerprint, width, timing_width);
    // Cut a torn last line (no newline) so that the next record starts on a line of its own.
    if (whole_lines(text) != text.size() && ::ftruncate(fd_, static_cast<off_t>(whole_lines(text))) != 0)
      throw OutputError(path_.string() + ": cannot cut the torn last line: " + std::strerror(errno));
    if (whole_lines(text) == 0) {
      write_all(fd_, header(fingerprint, width, timing_width), path_);
      ::fdatasync(fd_);
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  kept_ = InterruptRegistration::keep(path_);
}

Checkpoint::~Checkpoint() {
  if (fd_ >= 0) ::close(fd_);
}

void Checkpoint::append(const PointRecord& r) {
  std::string line = "P " + std::to_string(r.index);
  char b[64];
  for (double v : r.row) {
    std::snprintf(b, sizeof b, " %a", v);
    line += b;
  }
  line += " |";
  for (double v : r.timing) {
    std::snprintf(b, sizeof b, " %a", v);
    line += b;
  }
  line += " ;\n";
  write_all(fd_, line, path_);
  if (::fdatasync(fd_) != 0)
    throw OutputError(path_.string() + ": cannot sync the checkpoint to disk: " + std::strerror(errno));
}

void Checkpoint::remove() {
  kept_.release();
  std::error_code ec;
  std::filesystem::remove(path_, ec);  // while still locked: no other sweep takes it up half-removed
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace hhv::design
