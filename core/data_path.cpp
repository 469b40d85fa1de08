#include "core/data_path.hpp"

#include <algorithm>
#include <cstdlib>
#include <set>

#include "core/error.hpp"

namespace hhv {
namespace {

namespace fs = std::filesystem;

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool is_plain_name(std::string_view name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.' || c == '+';
  });
}

std::vector<fs::path> roots(const DataLookup& lookup) {
  std::vector<fs::path> r;
  if (!lookup.data_dir.empty()) {
    // a directory the user named must be one: no silent fall-back to the data path
    std::error_code ec;
    HHV_THROW_UNLESS(fs::is_directory(lookup.data_dir, ec),
                     "data_dir = " + lookup.data_dir.string() + ": " +
                         (fs::exists(lookup.data_dir, ec) ? "not a directory" : "no such directory"));
    r.push_back(lookup.data_dir);
  }
  if (const char* env = std::getenv("HHV_DATA_PATH"); env != nullptr) {
    std::string_view list(env);
    while (!list.empty()) {
      const auto colon = list.find(':');
      const auto entry = list.substr(0, colon);
      if (!entry.empty()) r.emplace_back(std::string(entry));
      if (colon == std::string_view::npos) break;
      list.remove_prefix(colon + 1);
    }
  }
  const fs::path data = project_data_dir();
  r.push_back(data);
  r.push_back((data / ".." / ".." / "shared" / "data").lexically_normal());
  return r;
}

}  // namespace

// HHV_SOURCE_DIR is a compile definition of this file alone (core/CMakeLists.txt): the absolute
// source path stays out of every header and of the installed package's interface.
std::string not_a_regular_file(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec) {
    if (ec == std::errc::too_many_symbolic_link_levels) return "a symbolic-link loop";
    if (ec == std::errc::permission_denied) return "not accessible (permission denied)";
    if (ec == std::errc::no_such_file_or_directory || ec == std::errc::not_a_directory) return "no such file";
    return "cannot be read: " + ec.message();
  }
  switch (st.type()) {
    case fs::file_type::regular: return "";
    case fs::file_type::not_found: return "no such file";
    case fs::file_type::directory: return "a directory, not a file";
    case fs::file_type::fifo: return "a FIFO, not a file";
    case fs::file_type::socket: return "a socket, not a file";
    case fs::file_type::block:
    case fs::file_type::character: return "a device, not a file";
    default: return "not a regular file";
  }
}

fs::path project_data_dir() { return fs::path(HHV_SOURCE_DIR) / "data"; }

bool looks_like_path(std::string_view name, std::string_view extension) {
  return name.find('/') != std::string_view::npos || (!extension.empty() && name.size() >= extension.size() &&
                                                      name.substr(name.size() - extension.size()) == extension);
}

std::vector<fs::path> data_search_dirs(const DataLookup& lookup) {
  std::vector<fs::path> dirs;
  auto add = [&](const fs::path& p) {
    if (is_dir(p) && std::find(dirs.begin(), dirs.end(), p) == dirs.end()) dirs.push_back(p);
  };
  for (const auto& root : roots(lookup)) {
    add(root);
    for (const auto& sub : lookup.subfolders) add(root / sub);
  }
  return dirs;
}

std::vector<std::string> available_data_names(const DataLookup& lookup) {
  std::set<std::string> names(lookup.builtin_names.begin(), lookup.builtin_names.end());
  for (const auto& dir : data_search_dirs(lookup)) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      std::error_code ec2;
      if (entry.is_regular_file(ec2) && entry.path().extension() == lookup.extension &&
          (!lookup.listable || lookup.listable(entry.path()))) {
        names.insert(entry.path().stem().string());
      }
    }
  }
  return {names.begin(), names.end()};
}

fs::path find_data_file(std::string_view name, const DataLookup& lookup) {
  if (looks_like_path(name, lookup.extension)) return fs::path(std::string(name));
  const auto dirs = data_search_dirs(lookup);
  if (is_plain_name(name)) {
    for (const auto& dir : dirs) {
      const auto candidate = dir / (std::string(name) + lookup.extension);
      std::error_code ec;
      if (fs::is_regular_file(candidate, ec)) return candidate;
    }
  }
  std::string shown;
  for (char ch : name.substr(0, 200)) shown += (ch >= ' ' && ch != 0x7f) ? ch : '?';
  std::string searched;
  for (const auto& d : dirs) searched += (searched.empty() ? "" : ", ") + d.string();
  if (searched.empty()) searched = "(no data directory exists)";
  std::string available;
  for (const auto& n : available_data_names(lookup)) available += (available.empty() ? "" : ", ") + n;
  if (available.empty()) available = "(none)";
  throw InputError("unknown " + lookup.kind + " '" + shown + "': no " + shown + lookup.extension + " in " + searched +
                   "; available: " + available);
}

}  // namespace hhv
