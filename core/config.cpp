#include "core/config.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

namespace hhv::config {
namespace {

// Collects the dotted paths of every leaf value (arrays count as leaves).
void collect_leaves(const toml::table& table, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [k, node] : table) {
    const std::string path = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      collect_leaves(*sub, path, out);
    } else {
      out.push_back(path);
    }
  }
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}

}  // namespace

std::string take_base(toml::table& root, const std::string& source) {
  const toml::node* node = root.get("base");
  if (node == nullptr) return "";
  const auto value = node->value<std::string>();
  HHV_THROW_UNLESS(node->is_string() && value && !value->empty(),
                   source + ":" + std::to_string(node->source().begin.line) +
                       ": base must name the preset or file this one inherits from (base = \"phhv\")");
  std::string base = *value;
  root.erase("base");
  return base;
}

std::filesystem::path resolve_base(const std::string& base, const std::string& source, const DataLookup& lookup,
                                   int depth) {
  HHV_THROW_UNLESS(depth <= 8, source + ": base = '" + base + "': more than 8 bases in a row (one includes itself?)");
  const std::filesystem::path folder = std::filesystem::path(source).parent_path();
  const bool relative_path = looks_like_path(base, lookup.extension) && std::filesystem::path(base).is_relative();
  try {
    return find_data_file(relative_path && !folder.empty() ? (folder / base).string() : base, lookup);
  } catch (const InputError& e) {
    throw InputError(source + ": base = '" + base + "': " + e.what());
  }
}

void require_every_key(const TomlReader& reader, const std::vector<std::string>& keys, const std::string& source) {
  std::vector<std::string> missing;
  for (const auto& key : keys)
    if (!reader.has(key)) missing.push_back(key);
  if (missing.empty()) return;
  std::string listed;
  for (std::size_t i = 0; i < missing.size() && i < 4; ++i) listed += (i ? ", " : "") + missing[i];
  if (missing.size() > 4) listed += ", ...";
  throw InputError(source + ": " + std::to_string(missing.size()) + " key" + (missing.size() > 1 ? "s" : "") +
                   " not given (" + listed +
                   "): a vehicle file gives every key of its kind, or inherits those it leaves out from "
                   "base = \"NAME\" (a preset or a file that has them) at its top");
}

toml::table parse_toml_file(const std::string& path) {
  std::error_code ec;
  const std::string why = not_a_regular_file(path);
  HHV_THROW_UNLESS(why.empty(), path + ": " + why);
  const auto size = std::filesystem::file_size(path, ec);
  HHV_THROW_UNLESS(!ec && size <= (1u << 20), path + ": a TOML file larger than 1 MiB is refused");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return parse_toml(text.str(), path);
}

toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
}

TomlReader::TomlReader(toml::table root, std::string source, const std::vector<std::string>& overrides)
    : root_(std::move(root)), source_(std::move(source)) {
  for (const auto& item : overrides) {
    // a control character (a newline from $'...' quoting, say) would hide the rest of the value
    // from the parser and split the message: refused, and shown escaped
    for (const char ch : item)
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
        std::string shown;
        for (const char c2 : item) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c2)));
          shown += (static_cast<unsigned char>(c2) < 0x20 || c2 == 0x7f) ? std::string(escaped) : std::string(1, c2);
        }
        throw InputError("override " + shown + ": contains a control character (a newline?); give one key=value per override");
      }
    const auto eq = item.find('=');
    HHV_THROW_UNLESS(eq != std::string::npos && eq > 0, "override " + item + ": expected section.key=value");
    const std::string key = item.substr(0, eq);
    const std::string value = item.substr(eq + 1);
    HHV_THROW_UNLESS(key.find('.') != std::string::npos, "override " + item + ": key must be section.key");
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      parsed = toml::table{{"v", value}};  // a bare word is a string: --set engine.map=maps/x.csv
    }
    // Walk/create the tables of the dotted key, then set the leaf.
    toml::table* table = &root_;
    std::size_t start = 0;
    for (std::size_t dot; (dot = key.find('.', start)) != std::string::npos; start = dot + 1) {
      const std::string part = key.substr(start, dot - start);
      auto* node = table->get(part);
      if (node == nullptr) {
        table->insert(part, toml::table{});
        node = table->get(part);
      }
      HHV_THROW_UNLESS(node->is_table(), "override " + item + ": '" + part + "' is not a section");
      table = node->as_table();
    }
    table->insert_or_assign(key.substr(start), *parsed.get("v"));
    override_origin_[key] = "override " + item;
  }
}

const toml::node* TomlReader::find(std::string_view key) {
  consumed_.insert(std::string(key));
  return root_.at_path(key).node();
}

bool TomlReader::has(std::string_view key) const { return root_.at_path(key).node() != nullptr; }

std::string TomlReader::where(std::string_view key, const toml::node& node) const {
  if (const auto it = override_origin_.find(key); it != override_origin_.end()) return it->second;
  return source_ + ":" + std::to_string(node.source().begin.line);
}

std::string TomlReader::where(std::string_view key) const {
  const auto* node = root_.at_path(key).node();
  return node ? where(key, *node) : source_;
}

void TomlReader::number(std::string_view key, double& si_value, double to_si, const Rule& rule) {
  const auto* node = find(key);
  if (node == nullptr) return;
  const auto value = toml_number(*node);
  HHV_THROW_UNLESS(value,
                   where(key, *node) + ": " + std::string(key) + " must be a number, got " + type_name(*node));
  HHV_THROW_UNLESS(rule.admits(*value),
                   where(key, *node) + ": " + std::string(key) + " = " + format_number(*value) + " " + rule.describe());
  si_value = *value * to_si;
}

void TomlReader::numbers(std::string_view key, std::vector<double>& si_values, double to_si, const Rule& rule) {
  const auto* node = find(key);
  if (node == nullptr) return;
  const auto* array = node->as_array();
  HHV_THROW_UNLESS(
      array != nullptr && !array->empty(),
      where(key, *node) + ": " + std::string(key) + " must be a non-empty array of numbers, got " + type_name(*node));
  std::vector<double> values;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto& element = *array->get(i);
    const auto v = toml_number(element);
    const std::string name = std::string(key) + "[" + std::to_string(i) + "]";
    HHV_THROW_UNLESS(v,
                     where(key, *node) + ": " + name + " must be a number, got " + type_name(element));
    HHV_THROW_UNLESS(rule.admits(*v),
                     where(key, *node) + ": " + name + " = " + format_number(*v) + " " + rule.describe());
    values.push_back(*v * to_si);
  }
  si_values = std::move(values);
}

void TomlReader::integer(std::string_view key, int& value, int min, int max) {
  const auto* node = find(key);
  if (node == nullptr) return;
  HHV_THROW_UNLESS(node->is_integer(),
                   where(key, *node) + ": " + std::string(key) + " must be an integer, got " + type_name(*node));
  const auto v = *node->value<long long>();
  HHV_THROW_UNLESS(v >= min && v <= max, where(key, *node) + ": " + std::string(key) + " = " + std::to_string(v) +
                                             " must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  value = static_cast<int>(v);
}

void TomlReader::text(std::string_view key, std::string& value, const std::vector<std::string>& allowed) {
  const auto* node = find(key);
  if (node == nullptr) return;
  HHV_THROW_UNLESS(node->is_string(),
                   where(key, *node) + ": " + std::string(key) + " must be a string, got " + type_name(*node));
  const std::string v = *node->value<std::string>();
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == v;
      list += (list.empty() ? "" : ", ") + a;
    }
    HHV_THROW_UNLESS(ok, where(key, *node) + ": " + std::string(key) + " = '" + v + "' must be one of " + list);
  }
  value = v;
}

void TomlReader::texts(std::string_view key, std::vector<std::string>& values) {
  const auto* node = find(key);
  if (node == nullptr) return;
  const auto* array = node->as_array();
  HHV_THROW_UNLESS(array != nullptr, where(key, *node) + ": " + std::string(key) +
                                         " must be an array of strings, got " + type_name(*node));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto& element = *array->get(i);
    HHV_THROW_UNLESS(element.is_string(), where(key, *node) + ": " + std::string(key) + "[" + std::to_string(i) +
                                              "] must be a string, got " + type_name(element));
    out.push_back(*element.value<std::string>());
  }
  values = std::move(out);
}

void TomlReader::optional_number(std::string_view key, std::optional<double>& si_value, double to_si,
                                 const Rule& rule) {
  if (!has(key)) return;
  double v = 0.0;
  number(key, v, to_si, rule);
  si_value = v;
}

void TomlReader::flag(std::string_view key, bool& value) {
  const auto* node = find(key);
  if (node == nullptr) return;
  HHV_THROW_UNLESS(node->is_boolean(),
                   where(key, *node) + ": " + std::string(key) + " must be true or false, got " + type_name(*node));
  value = *node->value<bool>();
}

void TomlReader::finish() const {
  std::vector<std::string> leaves;
  collect_leaves(root_, "", leaves);
  for (const auto& leaf : leaves) {
    if (consumed_.count(leaf) || dropped_.count(leaf)) continue;
    // List the known keys of the same section to help with typos.
    const auto dot = leaf.rfind('.');
    const std::string section = dot == std::string::npos ? "" : leaf.substr(0, dot + 1);
    std::string known;
    for (const auto& k : consumed_) {
      if (k.rfind(section, 0) == 0 && k.find('.', section.size()) == std::string::npos) {
        known += (known.empty() ? "" : ", ") + k.substr(section.size());
      }
    }
    throw InputError(where(leaf) + ": unknown key '" + leaf + "'" +
                     (known.empty() ? std::string(" (no such section)") : " (known keys there: " + known + ")"));
  }
}

void TomlWriter::put(std::string_view key, std::string value_text) {
  const auto dot = key.rfind('.');
  const std::string section = dot == std::string_view::npos ? "" : std::string(key.substr(0, dot));
  const std::string leaf(key.substr(dot == std::string_view::npos ? 0 : dot + 1));
  for (auto& s : sections_) {
    if (s.name == section) {
      s.entries.emplace_back(leaf, std::move(value_text));
      return;
    }
  }
  sections_.push_back({section, {{leaf, std::move(value_text)}}});
}

void TomlWriter::number(std::string_view key, const double& si_value, double to_si, const Rule&) {
  put(key, format_number(si_value / to_si));
}

void TomlWriter::numbers(std::string_view key, const std::vector<double>& si_values, double to_si, const Rule&) {
  if (si_values.empty()) return;
  std::string text = "[";
  for (std::size_t i = 0; i < si_values.size(); ++i) text += (i ? ", " : "") + format_number(si_values[i] / to_si);
  put(key, text + "]");
}

void TomlWriter::integer(std::string_view key, const int& value, int, int) { put(key, std::to_string(value)); }

void TomlWriter::text(std::string_view key, const std::string& value, const std::vector<std::string>&) {
  std::ostringstream quoted;
  quoted << toml::value<std::string>(value);  // toml++ writes a correctly escaped string literal
  put(key, quoted.str());
}

void TomlWriter::texts(std::string_view key, const std::vector<std::string>& values) {
  std::ostringstream text;
  text << "[";
  for (std::size_t i = 0; i < values.size(); ++i) text << (i ? ", " : "") << toml::value<std::string>(values[i]);
  put(key, text.str() + "]");
}

void TomlWriter::flag(std::string_view key, const bool& value) { put(key, value ? "true" : "false"); }

void TomlWriter::optional_number(std::string_view key, const std::optional<double>& si_value, double to_si,
                                 const Rule& rule) {
  if (si_value) number(key, *si_value, to_si, rule);
}

std::string TomlWriter::str() const {
  std::string out;
  for (const auto& s : sections_) {
    if (!s.name.empty()) {
      if (!out.empty()) out += '\n';
      out.append("[").append(s.name).append("]\n");
    }
    for (const auto& [k, v] : s.entries) out.append(k).append(" = ").append(v).append("\n");
  }
  return out;
}

}  // namespace hhv::config
