#include "experiments/cli/report.hpp"

#include <cstdio>
#include <ostream>

#include "core/format.hpp"

namespace hhv::cli {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};

}  // namespace

nlohmann::ordered_json to_json(const Summary& summary) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& item : summary.items()) {
    std::visit(Overloaded{[&](const NamedValues& values) {
                            auto& obj = j[item.key] = nlohmann::ordered_json::object();
                            for (const auto& [name, v] : values) obj[name] = v;
                          },
                          [&](const auto& v) { j[item.key] = v; }},
               item.value);
  }
  return j;
}

std::string human_line(const Summary& summary) {
  std::string line = summary.title().empty() ? "" : summary.title() + ": ";
  bool first = true;
  for (const auto& item : summary.items()) {
    line += first ? "" : ", ";
    first = false;
    line += item.key + " ";
    std::visit(
        Overloaded{[&](double v) { line += format_number(v, 6); }, [&](long long v) { line += std::to_string(v); },
                   [&](bool v) { line += v ? "true" : "false"; }, [&](const std::string& v) { line += v; },
                   [&](const NamedValues& values) {
                     line += "{";
                     for (std::size_t i = 0; i < values.size(); ++i) {
                       line += (i ? " " : "") + values[i].first + "=" + format_number(values[i].second, 6);
                     }
                     line += "}";
                   }},
        item.value);
  }
  return line;
}

void print_summary(std::ostream& out, const Summary& summary, bool json) {
  if (json) {
    out << to_json(summary).dump(2) << "\n";
  } else {
    out << human_line(summary) << "\n";
  }
}

}  // namespace hhv::cli
