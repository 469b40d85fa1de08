// The /points table of a sweep result file: one 1-D dataset per column under /points (each with
// its `units`), the column order in the group's `columns` attribute (comma-separated), the study
// fingerprint in its `fingerprint` attribute. Readable by h5py/pandas as
// {name: f["points"][name][:] for name in f["points"].attrs["columns"].split(",")}.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/result_file.hpp"

namespace hhv::design {

/// One point of a sweep as a row: its index in the study (Study::point), the /points values
/// (Evaluator::row, without the index) and the /timing values (Evaluator::timing_row).
struct PointRecord {
  std::size_t index = 0;
  std::vector<double> row, timing;
};

struct PointTable {
  std::vector<std::string> columns, units;
  std::vector<std::vector<double>> values;  ///< per column
  std::string fingerprint;
  std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
  /// Index of a column; columns.size() when absent.
  std::size_t column(const std::string& name) const;
};

/// Writes `t` as the group `group` ("/points").
void write_point_table(ResultFile& f, const std::string& group, const PointTable& t);

/// Reads a table written by write_point_table. @throws InputError when the file or group is
/// missing or malformed.
PointTable read_point_table(const std::filesystem::path& file, const std::string& group = "/points");

/// A string attribute of an object in an HDF5 file; empty when absent.
std::string read_string_attribute(const std::filesystem::path& file, const std::string& object,
                                  const std::string& name);

}  // namespace hhv::design
