#include "design/point_table.hpp"

#include <hdf5.h>

#include <sstream>

#include "core/error.hpp"

namespace hhv::design {
namespace {

std::string attr_string(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return {};
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return {};
  const hid_t type = H5Aget_type(a);
  std::string v(H5Tget_size(type), '\0');
  H5Aread(a, type, v.data());
  H5Tclose(type);
  H5Aclose(a);
  while (!v.empty() && v.back() == '\0') v.pop_back();
  return v;
}

struct SilenceHdf5 {  // failed opens of a missing group must not print HDF5's error stack
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  SilenceHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, func, data); }
};

}  // namespace

std::size_t PointTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  return columns.size();
}

void write_point_table(ResultFile& f, const std::string& group, const PointTable& t) {
  std::string cols;
  for (std::size_t i = 0; i < t.columns.size(); ++i) {
    f.write_dataset(group + "/" + t.columns[i], t.values[i], {t.values[i].size()}, t.units[i]);
    cols += (i ? "," : "") + t.columns[i];
  }
  f.write_attribute(group, "columns", cols);
  if (!t.fingerprint.empty()) f.write_attribute(group, "fingerprint", t.fingerprint);
}

std::string read_string_attribute(const std::filesystem::path& file, const std::string& object,
                                  const std::string& name) {
  SilenceHdf5 quiet;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return {};
  std::string v;
  const hid_t o = H5Oopen(f, object.c_str(), H5P_DEFAULT);
  if (o >= 0) {
    v = attr_string(o, name.c_str());
    H5Oclose(o);
  }
  H5Fclose(f);
  return v;
}

PointTable read_point_table(const std::filesystem::path& file, const std::string& group) {
  SilenceHdf5 quiet;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  HHV_THROW_UNLESS(f >= 0, file.string() + ": not an HDF5 file");
  const hid_t g = H5Gopen2(f, group.c_str(), H5P_DEFAULT);
  if (g < 0) {
    H5Fclose(f);
    throw InputError(file.string() + ": no " + group + " table");
  }
  PointTable t;
  t.fingerprint = attr_string(g, "fingerprint");
  std::stringstream cols(attr_string(g, "columns"));
  std::string name;
  bool ok = true;
  while (ok && std::getline(cols, name, ',')) {
    const hid_t d = H5Dopen2(g, name.c_str(), H5P_DEFAULT);
    if (d < 0) {
      ok = false;
      break;
    }
    const hid_t space = H5Dget_space(d);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    std::vector<double> v(static_cast<std::size_t>(n > 0 ? n : 0));
    if (n > 0 && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) ok = false;
    t.units.push_back(attr_string(d, "units"));
    H5Sclose(space);
    H5Dclose(d);
    t.columns.push_back(name);
    t.values.push_back(std::move(v));
  }
  H5Gclose(g);
  H5Fclose(f);
  HHV_THROW_UNLESS(ok && !t.columns.empty(), file.string() + ": " + group + " is not a point table");
  for (const auto& v : t.values)
    HHV_THROW_UNLESS(v.size() == t.rows(), file.string() + ": " + group + " has ragged columns");
  return t;
}

}  // namespace hhv::design
