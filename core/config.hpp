// Reading and writing parameter structs as TOML with one list of fields (STYLE.md lesson 11).
//
// A parameter struct's fields are listed once, in a `bind(V& v, Params& p)` function template:
//     v.number("vehicle.mass_kg", p.mass, 1.0, config::positive());
// TomlReader fills the fields from a document (keys absent keep their defaults), converting the
// external unit to SI (`to_si`: the factor from the key's unit to SI) and checking the rule;
// TomlWriter writes the resolved values back in the external units, so `hhv vehicle show` and
// the config stored in every result file are the same text. Unknown keys, wrong types and values
// that break a rule are InputErrors naming file:line (or "override key=value") and the key.
// A key bound without a rule only has to be a finite number (an int for integer()): for the fields
// of a struct whose validate() holds their ranges, which the loader reports at where(key).
// field_count<T>() in a static_assert beside a bind() list stops the build when the struct gains a
// field the list does not know of.
//
// Nothing is defaulted silently: a configuration file either gives every key its bind() list reads
// (require_every_key) or says what it inherits the rest from, with a top-level `base = "NAME"`
// (a preset, or a file relative to the including file's folder) that is read first (take_base,
// resolve_base); the file's keys and then the overrides replace the base's, and the file gives
// what its base has not (the hydraulics of a PHHV on an 'original' base).
#pragma once

#include <toml++/toml.h>

#include <cstddef>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/data_path.hpp"
#include "core/range.hpp"

namespace hhv::config {

/// Allowed range of a value in its external unit.
using Rule = Range;
inline Rule positive() { return Range::above(0.0); }
inline Rule non_negative() { return Range::at_least(0.0); }
inline Rule fraction() { return Range::closed(0.0, 1.0); }
inline Rule efficiency() { return Range::open_closed(0.0, 1.0); }
inline Rule between(double lo, double hi) { return Range::closed(lo, hi); }
inline Rule any_finite() { return {}; }

/// A TOML number as a double: a float, or an integer (rounded to the nearest double where it has
/// more digits than a double holds; toml++'s value<double>() refuses those); nullopt for any other
/// node. Every reader of a number goes through it (fuzzing found `= 47036225477280639` aborting one
/// that called value<double>().value()).
inline std::optional<double> toml_number(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) return f->get();
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

/// Reads a TOML document into parameter structs.
class TomlReader {
 public:
  /// @param source file name for messages; @param overrides `key=value` strings applied first.
  /// @throws InputError for a malformed override.
  TomlReader(toml::table root, std::string source, const std::vector<std::string>& overrides = {});

  void number(std::string_view key, double& si_value, double to_si, const Rule& rule = any_finite());
  void numbers(std::string_view key, std::vector<double>& si_values, double to_si, const Rule& rule = any_finite());
  void integer(std::string_view key, int& value, int min = std::numeric_limits<int>::min(),
               int max = std::numeric_limits<int>::max());
  void text(std::string_view key, std::string& value, const std::vector<std::string>& allowed = {});
  /// An array of strings (possibly empty).
  void texts(std::string_view key, std::vector<std::string>& values);
  void flag(std::string_view key, bool& value);
  /// A number that may be absent: set when the key is given, left as it is otherwise.
  void optional_number(std::string_view key, std::optional<double>& si_value, double to_si,
                       const Rule& rule = any_finite());
  /// True if the document (or an override) sets the key.
  bool has(std::string_view key) const;
  /// True if an override sets the key.
  bool overridden(std::string_view key) const { return override_origin_.count(key) > 0; }
  /// Lets finish() pass over a key of the document that no bind() reads (one an override made moot).
  void drop(std::string_view key) { dropped_.insert(std::string(key)); }

  /// @throws InputError naming the first key that no bind() read.
  void finish() const;

  /// "file:line" (or "override key=value") of a key, for messages of later consistency checks.
  std::string where(std::string_view key) const;

 private:
  const toml::node* find(std::string_view key);
  std::string where(std::string_view key, const toml::node& node) const;

  toml::table root_;
  std::string source_;
  std::map<std::string, std::string, std::less<>> override_origin_;
  std::set<std::string, std::less<>> consumed_;
  std::set<std::string, std::less<>> dropped_;
};

/// Every key a bind() list names, whatever its kind, in list order.
struct KeyLister {
  void number(std::string_view key, double&, double, const Rule& = any_finite()) { add(key); }
  void numbers(std::string_view key, std::vector<double>&, double, const Rule& = any_finite()) { add(key); }
  void integer(std::string_view key, int&, int = 0, int = 0) { add(key); }
  void text(std::string_view key, std::string&, const std::vector<std::string>& = {}) { add(key); }
  void texts(std::string_view key, std::vector<std::string>&) { add(key); }
  void flag(std::string_view key, bool&) { add(key); }
  void optional_number(std::string_view key, std::optional<double>&, double, const Rule& = any_finite()) {
    add(key);
  }
  bool has(std::string_view) const { return true; }
  void add(std::string_view key) { keys.emplace_back(key); }
  std::vector<std::string> keys;
};

/// Takes the top-level `base` key out of a document: "" when there is none.
/// @throws InputError naming file:line when it is not a non-empty string.
std::string take_base(toml::table& root, const std::string& source);

/// The file a `base` names: a path (containing '/' or ending in `lookup.extension`) relative to the
/// folder of `source`, a name along the data path. @throws InputError as find_data_file does, and
/// after `depth` > 8 bases (a base that includes itself).
std::filesystem::path resolve_base(const std::string& base, const std::string& source, const DataLookup& lookup,
                                   int depth);

/// @throws InputError "<source>: N keys not given (k1, k2, k3, ...): ..." unless the reader's
/// document (or an override) gives every key of `keys`.
void require_every_key(const TomlReader& reader, const std::vector<std::string>& keys, const std::string& source);

/// Writes parameter structs as a TOML document in external units.
class TomlWriter {
 public:
  void number(std::string_view key, const double& si_value, double to_si, const Rule& rule = any_finite());
  /// Writes nothing for an empty array, which the reader refuses (absent, the key keeps its default).
  void numbers(std::string_view key, const std::vector<double>& si_values, double to_si,
               const Rule& rule = any_finite());
  void integer(std::string_view key, const int& value, int min = std::numeric_limits<int>::min(),
               int max = std::numeric_limits<int>::max());
  void text(std::string_view key, const std::string& value, const std::vector<std::string>& allowed = {});
  void texts(std::string_view key, const std::vector<std::string>& values);
  void flag(std::string_view key, const bool& value);
  /// Writes nothing for an absent value (which reads back as absent).
  void optional_number(std::string_view key, const std::optional<double>& si_value, double to_si,
                       const Rule& rule = any_finite());
  bool has(std::string_view) const { return true; }

  /// The document: sections in the order first written, keys in bind() order.
  std::string str() const;

 private:
  void put(std::string_view key, std::string value_text);
  struct Section {
    std::string name;
    std::vector<std::pair<std::string, std::string>> entries;  // key, TOML value text
  };
  std::vector<Section> sections_;
};

namespace detail {
struct AnyField {  // converts to any field's type, in unevaluated contexts only
  template <class T>
  operator T() const;
};
}  // namespace detail

/// Number of fields of an aggregate struct (the most initializers T{...} takes), for a
/// static_assert beside a bind() list: a field added to the struct then stops the build until the
/// list (or its note of the fields it leaves out) says what becomes of it.
template <class T, class... Fields>
constexpr std::size_t field_count() {
  if constexpr (requires { T{Fields{}..., detail::AnyField{}}; })
    return field_count<T, Fields..., detail::AnyField>();
  else
    return sizeof...(Fields);
}

/// Parses a TOML file. @throws InputError "file:line: TOML syntax error: ..." or a missing file.
toml::table parse_toml_file(const std::string& path);
/// Parses TOML text read from `source` (named in messages). @throws InputError "source:line: TOML
/// syntax error: ...".
toml::table parse_toml(const std::string& text, const std::string& source);

}  // namespace hhv::config
