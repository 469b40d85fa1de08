#include "core/result_file.hpp"

#include <hdf5.h>

#include <ctime>
#include <stdexcept>
#include <variant>

#include "core/error.hpp"
#include "core/version.hpp"

namespace hhv {
namespace {

// Throws when an HDF5 call failed. The file is built in memory, so HDF5 does no I/O of its own:
// such a failure is an internal fault, never a disk's (those are write_file_atomically's).
hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: cannot " + what);
  return id;
}

void checked_status(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: cannot " + what);
}

void string_attribute(hid_t object, const std::string& name, const std::string& value) {
  const hid_t type = checked(H5Tcopy(H5T_C_S1), "copy string type");
  H5Tset_size(type, value.empty() ? 1 : value.size());
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr =
      checked(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "create attribute " + name);
  checked_status(H5Awrite(attr, type, value.empty() ? "" : value.c_str()), "write attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

template <class T>
void scalar_attribute(hid_t object, const std::string& name, hid_t mem_type, hid_t file_type, T value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr =
      checked(H5Acreate2(object, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), "create attribute " + name);
  checked_status(H5Awrite(attr, mem_type, &value), "write attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
}

void number_attribute(hid_t object, const std::string& name, double value, const std::string& units) {
  scalar_attribute(object, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, value);
  if (!units.empty()) string_attribute(object, name + ".units", units);
}

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};

}  // namespace

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

ResultFile::ResultFile(std::filesystem::path path, const std::string& command_line, const std::string& config_toml)
    : path_(std::move(path)) {
  check_output_path(path_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by our own exceptions
  // In memory (the core driver, no backing store): commit() writes the image as every output is
  // written, so that a failed write has its errno and nothing of the file reaches the disk before.
  const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_core(access, 1 << 20, 0);
  file_ = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
  H5Pclose(access);
  if (file_ < 0) throw std::runtime_error(path_.string() + ": HDF5: cannot create the result file in memory");
  const hid_t root = static_cast<hid_t>(file_);
  try {
    string_attribute(root, "tool_version", kToolVersion);
    string_attribute(root, "git_commit", git_commit());
    string_attribute(root, "command_line", command_line);
    string_attribute(root, "utc_time", utc_now_iso8601());
    string_attribute(root, "config_toml", config_toml);
  } catch (...) {
    close();
    throw;
  }
}

ResultFile::~ResultFile() { close(); }

void ResultFile::close() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
  file_ = -1;
}

long long ResultFile::group(const std::string& path) {
  const hid_t file = static_cast<hid_t>(file_);
  if (path == "/" || path.empty()) return H5Gopen2(file, "/", H5P_DEFAULT);
  // Create every missing level of the path.
  std::size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos) {
    const std::string prefix = path.substr(0, pos);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0)
      H5Gclose(
          checked(H5Gcreate2(file, prefix.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + prefix));
  }
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0)
    return checked(H5Gopen2(file, path.c_str(), H5P_DEFAULT), "open group " + path);
  return checked(H5Gcreate2(file, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + path);
}

namespace {

template <class T>
void write_array(hid_t file, long long parent_group, const std::string& name, const T* data,
                 const std::vector<std::size_t>& dims, hid_t mem_type, hid_t file_type, const std::string& units) {
  std::vector<hsize_t> shape(dims.begin(), dims.end());
  const hid_t space = H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr);
  const hid_t set = checked(H5Dcreate2(static_cast<hid_t>(parent_group), name.c_str(), file_type, space, H5P_DEFAULT,
                                       H5P_DEFAULT, H5P_DEFAULT),
                            "create dataset " + name);
  checked_status(H5Dwrite(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset " + name);
  string_attribute(set, "units", units);
  H5Dclose(set);
  H5Sclose(space);
  (void)file;
}

std::pair<std::string, std::string> split_path(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return {"/", path};
  return {slash == 0 ? "/" : path.substr(0, slash), path.substr(slash + 1)};
}

}  // namespace

void ResultFile::write_series(const std::string& name, std::span<const double> values, const std::string& units) {
  write_dataset("/series/" + name, values, {values.size()}, units);
}

void ResultFile::write_dataset(const std::string& path, std::span<const double> values,
                               const std::vector<std::size_t>& dims, const std::string& units) {
  const auto [parent, name] = split_path(path);
  const long long g = group(parent);
  write_array(static_cast<hid_t>(file_), g, name, values.data(), dims, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, units);
  H5Gclose(static_cast<hid_t>(g));
}

void ResultFile::write_dataset(const std::string& path, std::span<const float> values,
                               const std::vector<std::size_t>& dims, const std::string& units) {
  const auto [parent, name] = split_path(path);
  const long long g = group(parent);
  write_array(static_cast<hid_t>(file_), g, name, values.data(), dims, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, units);
  H5Gclose(static_cast<hid_t>(g));
}

void ResultFile::write_int_dataset(const std::string& path, std::span<const std::int32_t> values,
                                   const std::string& units) {
  const auto [parent, name] = split_path(path);
  const long long g = group(parent);
  write_array(static_cast<hid_t>(file_), g, name, values.data(), {values.size()}, H5T_NATIVE_INT32, H5T_STD_I32LE,
              units);
  H5Gclose(static_cast<hid_t>(g));
}

void ResultFile::write_attribute(const std::string& group_path, const std::string& name, const std::string& value) {
  const long long g = group(group_path);
  string_attribute(static_cast<hid_t>(g), name, value);
  H5Gclose(static_cast<hid_t>(g));
}

void ResultFile::write_summary(const Summary& summary) {
  const hid_t g = static_cast<hid_t>(group("/summary"));
  if (!summary.title().empty()) string_attribute(g, "title", summary.title());
  for (const auto& item : summary.items()) {
    std::visit(Overloaded{[&](double v) { number_attribute(g, item.key, v, item.units); },
                          [&](long long v) {
                            scalar_attribute(g, item.key, H5T_NATIVE_LLONG, H5T_STD_I64LE, v);
                            if (!item.units.empty()) string_attribute(g, item.key + ".units", item.units);
                          },
                          [&](bool v) {
                            scalar_attribute(g, item.key, H5T_NATIVE_INT8, H5T_STD_I8LE, static_cast<std::int8_t>(v));
                          },
                          [&](const std::string& v) { string_attribute(g, item.key, v); },
                          [&](const NamedValues& values) {
                            const hid_t sub = static_cast<hid_t>(group("/summary/" + item.key));
                            for (const auto& [name, v] : values) number_attribute(sub, name, v, "");
                            if (!item.units.empty()) string_attribute(sub, "units", item.units);
                            H5Gclose(sub);
                          }},
               item.value);
  }
  H5Gclose(g);
}

void ResultFile::commit() {
  HHV_ASSERT(file_ >= 0);
  std::vector<char> image;
  const hid_t file = static_cast<hid_t>(file_);
  checked_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush");
  const ssize_t size = H5Fget_file_image(file, nullptr, 0);
  checked_status(size < 0 ? -1 : 0, "take the file image");
  image.resize(static_cast<std::size_t>(size));
  checked_status(H5Fget_file_image(file, image.data(), image.size()) == size ? 0 : -1, "take the file image");
  close();
  write_file_atomically(path_, std::string_view(image.data(), image.size()));
}

}  // namespace hhv
