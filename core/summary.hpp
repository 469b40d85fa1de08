// The scalar results of a run: an ordered list of named values with units. Every command that
// computes prints one (a one-line human summary, or JSON with --json) and stores it in its result
// file as attributes of /summary (DESIGN.md "Results").
#pragma once

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace hhv {

/// A named group of fractions or values, e.g. the share of time per mode {"hpm_only": 0.31, ...}.
using NamedValues = std::vector<std::pair<std::string, double>>;

struct SummaryItem {
  using Value = std::variant<double, long long, bool, std::string, NamedValues>;
  std::string key;  // e.g. "fuel_g": the unit is part of the key where it is not a plain number
  Value value;
  std::string units;  // e.g. "g", "kWh", "1" for fractions; empty for text
};

class Summary {
 public:
  explicit Summary(std::string title = {}) : title_(std::move(title)) {}
  Summary& add(std::string key, double value, std::string units) {
    items_.push_back({std::move(key), value, std::move(units)});
    return *this;
  }
  Summary& add(std::string key, long long value, std::string units = "1") {
    items_.push_back({std::move(key), value, std::move(units)});
    return *this;
  }
  Summary& add(std::string key, int value, std::string units = "1") {
    return add(std::move(key), static_cast<long long>(value), std::move(units));
  }
  Summary& add(std::string key, bool value) {
    items_.push_back({std::move(key), value, ""});
    return *this;
  }
  Summary& add(std::string key, std::string value) {
    items_.push_back({std::move(key), std::move(value), ""});
    return *this;
  }
  Summary& add(std::string key, const char* value) { return add(std::move(key), std::string(value)); }
  Summary& add(std::string key, NamedValues values, std::string units) {
    items_.push_back({std::move(key), std::move(values), std::move(units)});
    return *this;
  }

  const std::string& title() const { return title_; }
  const std::vector<SummaryItem>& items() const { return items_; }
  /// The item with this key, or nullptr.
  const SummaryItem* find(const std::string& key) const {
    for (const auto& item : items_) {
      if (item.key == key) return &item;
    }
    return nullptr;
  }

 private:
  std::string title_;
  std::vector<SummaryItem> items_;
};

}  // namespace hhv
