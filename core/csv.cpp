#include "core/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/data_path.hpp"
#include "core/error.hpp"

namespace hhv {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// Splits one line into fields; returns false (with `error`) on an unterminated quote.
bool split_line(std::string_view line, std::vector<std::string>& fields, std::string& error) {
  fields.clear();
  std::string field;
  bool quoted = false;
  bool was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && trim(field).empty()) {
      quoted = true;
      was_quoted = true;
      field.clear();
    } else if (c == ',') {
      fields.push_back(was_quoted ? field : std::string(trim(field)));
      field.clear();
      was_quoted = false;
    } else {
      field += c;
    }
  }
  if (quoted) {
    error = "unterminated quoted field";
    return false;
  }
  fields.push_back(was_quoted ? field : std::string(trim(field)));
  return true;
}

}  // namespace

bool parse_finite_double(std::string_view field, double& value) {
  field = trim(field);
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);
  const auto* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

CsvTable CsvTable::read(const std::filesystem::path& file, const CsvOptions& options) {
  const std::string name = file.string();
  std::error_code ec;
  if (const std::string why = not_a_regular_file(file); !why.empty()) throw InputError(name + ": " + why);
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(name + ": cannot read file size: " + ec.message());
  if (size > options.max_bytes) {
    throw InputError(name + ": file is " + std::to_string(size) + " bytes, more than the limit of " +
                     std::to_string(options.max_bytes) + " bytes for a CSV table");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name + ": cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), name);
}

CsvTable CsvTable::parse(std::string_view text, std::string source_name) {
  CsvTable table;
  table.source_ = std::move(source_name);
  const std::string& name = table.source_;
  if (text.find('\0') != std::string_view::npos) {
    throw InputError(name + ": contains NUL bytes; not a text CSV file");
  }
  // A UTF-8 byte-order mark (spreadsheets write one) is not part of the first column's name.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::vector<std::string> fields;
  std::string error;
  std::size_t line_number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    auto next = text.find('\n', pos);
    if (next == std::string_view::npos) next = text.size();
    std::string_view line = text.substr(pos, next - pos);
    pos = next + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (trim(line).empty() || trim(line).front() == '#') {
      if (next == text.size()) break;
      continue;
    }
    const std::string where = name + ":" + std::to_string(line_number);
    if (!split_line(line, fields, error)) throw InputError(where + ": " + error);
    if (table.header_.empty()) {
      for (const auto& f : fields) {
        double unused = 0.0;
        if (f.empty()) throw InputError(where + ": empty column name in header");
        if (parse_finite_double(f, unused)) {
          throw InputError(where + ": missing header line (first line is numeric: '" + f + "')");
        }
      }
      table.header_ = fields;
    } else {
      if (fields.size() != table.header_.size()) {
        throw InputError(where + ": " + std::to_string(fields.size()) + " fields, header has " +
                         std::to_string(table.header_.size()));
      }
      table.cells_.push_back(fields);
      table.line_of_row_.push_back(line_number);
    }
    if (next == text.size()) break;
  }
  if (table.header_.empty()) throw InputError(name + ": empty file (no header, no data)");
  if (table.cells_.empty()) throw InputError(name + ": header only, no data rows");
  return table;
}

bool CsvTable::has_column(std::string_view name) const {
  for (const auto& h : header_) {
    if (h == name) return true;
  }
  return false;
}

std::size_t CsvTable::column_index(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  std::string have;
  for (const auto& h : header_) have += (have.empty() ? "" : ", ") + h;
  throw InputError(source_ + ": missing column '" + std::string(name) + "' (have " + have + ")");
}

std::vector<double> CsvTable::numeric_column(std::string_view name) const {
  const std::size_t col = column_index(name);
  std::vector<double> values(cells_.size());
  for (std::size_t r = 0; r < cells_.size(); ++r) {
    if (!parse_finite_double(cells_[r][col], values[r])) {
      throw InputError(where(r) + ": column '" + std::string(name) + "': '" + cells_[r][col] +
                       "' is not a finite number");
    }
  }
  return values;
}

std::string CsvTable::where(std::size_t row) const { return source_ + ":" + std::to_string(line_of_row_.at(row)); }

}  // namespace hhv
