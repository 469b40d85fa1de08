#include "design/checkpoint.hpp"

#include <fcntl.h>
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
  const unsigned long long idx = std::strtoull(tok.c_str(), &end, 10);
  if (end == tok.c_str() || *end != '\0') return false;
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

}  // namespace

std::filesystem::path Checkpoint::path_for(const std::filesystem::path& output) {
  return output.string() + ".checkpoint";
}

std::map<std::size_t, PointRecord> Checkpoint::read(const std::filesystem::path& path, const std::string& fingerprint,
                                                    std::size_t width, std::size_t timing_width) {
  std::map<std::size_t, PointRecord> out;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) && !std::filesystem::is_symlink(path, ec)) return out;  // a fresh study
  if (const std::string why = not_a_regular_file(path); !why.empty())
    throw InputError(path.string() + ": " + why + " where the sweep's checkpoint goes; remove it or write the result elsewhere");
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  if (!std::getline(in, line)) return out;  // empty file: a kill before the header was written
  const std::string want = header(fingerprint, width, timing_width);
  if (line + "\n" != want) {
    HHV_THROW_UNLESS(line.rfind(kMagic, 0) == 0,
                     path.string() + ": not a sweep checkpoint; remove it or write the result elsewhere");
    throw InputError(path.string() + ": checkpoint of a different study or hhv build (header '" + line +
                     "', this study '" + want.substr(0, want.size() - 1) +
                     "'); remove it to start afresh or write the result elsewhere");
  }
  PointRecord r;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline after it: a torn write
    if (parse_line(line, width, timing_width, r)) out[r.index] = r;
  }
  return out;
}

Checkpoint::Checkpoint(std::filesystem::path path, const std::string& fingerprint, std::size_t width,
                       std::size_t timing_width)
    : path_(std::move(path)) {
  // Cut a torn last line (no newline) so that the next record starts on a line of its own.
  std::error_code ec;
  if (std::filesystem::exists(path_, ec)) {
    std::ifstream in(path_, std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto last = all.rfind('\n');
    const std::size_t keep = last == std::string::npos ? 0 : last + 1;
    if (keep != all.size()) std::filesystem::resize_file(path_, keep, ec);
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  HHV_THROW_UNLESS(fd_ >= 0, path_.string() + ": cannot open the checkpoint for writing: " + std::strerror(errno));
  if (std::filesystem::file_size(path_, ec) == 0) {
    write_all(fd_, header(fingerprint, width, timing_width), path_);
    ::fdatasync(fd_);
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
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace hhv::design
