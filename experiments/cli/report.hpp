// Printing a Summary: one human line (`title: key value unit, ...`) or, with --json, one JSON
// object whose keys are the summary keys (NamedValues become nested objects).
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>

#include "core/summary.hpp"

namespace hhv::cli {

nlohmann::ordered_json to_json(const Summary& summary);
std::string human_line(const Summary& summary);
/// Prints JSON (json == true) or the human line to `out`.
void print_summary(std::ostream& out, const Summary& summary, bool json);

}  // namespace hhv::cli
