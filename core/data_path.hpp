// Finding named data files (driving cycles, engine maps, example tables) along the data path.
//
// A name such as `udds` or `wltc_class3b` resolves to NAME.csv in the first directory of:
//   1. an explicit directory (the CLI's --data-dir), if given;
//   2. each entry of the HHV_DATA_PATH environment variable (colon-separated, empty entries skipped);
//   3. the project's own data/ folder in the source tree hhv was built from (project_data_dir());
//   4. the reference data beside the project, project_data_dir()/../../shared/data, when it exists;
// and, in each of these roots, the root itself first, then each of the caller's sub-folders
// (e.g. {"cycles", "drive_cycles"}). A name containing '/' or ending in the extension is a file path
// and is returned as is. An unknown name is an InputError that lists the places searched and the
// names available there (DESIGN.md "Errors").
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace hhv {

struct DataLookup {
  /// What is looked for, for messages: "cycle", "engine map", ...
  std::string kind = "data file";
  /// Sub-folders tried in every root after the root itself, e.g. {"cycles", "drive_cycles"}.
  std::vector<std::string> subfolders;
  /// File extension appended to a bare name.
  std::string extension = ".csv";
  /// An explicit directory searched first (--data-dir); empty for none.
  std::filesystem::path data_dir;
  /// Names the caller provides itself (built-in cycles), listed among the available names.
  std::vector<std::string> builtin_names;
  /// Optional filter for the names *listed* as available (e.g. "has a time_s column"); files it
  /// rejects can still be found by name.
  std::function<bool(const std::filesystem::path&)> listable;
};

/// Why `path` cannot be read as an input file, in a few words ("no such file", "a directory, not a
/// file", "a FIFO, not a file", "a device, not a file", "a symbolic-link loop", ...), or "" when it
/// is a regular file. The one wording every reader of an input file uses.
std::string not_a_regular_file(const std::filesystem::path& path);

/// The data/ folder of the source tree this library was built from (it need not exist any more).
std::filesystem::path project_data_dir();

/// True when `name` is to be taken as a file path: it contains '/' or ends in `extension`.
bool looks_like_path(std::string_view name, std::string_view extension = ".csv");

/// The directories searched, in order, that exist (see the header comment). No duplicates.
std::vector<std::filesystem::path> data_search_dirs(const DataLookup& lookup);

/// Names (file stems with `lookup.extension`) found in the search dirs plus the built-in names,
/// sorted, without duplicates.
std::vector<std::string> available_data_names(const DataLookup& lookup);

/// Resolves a name or a path to an existing file path.
/// @throws InputError "unknown cycle 'x': no x.csv in DIR, DIR, ...; available: a, b, ..."
///         for an unknown name or a name that is not a plain file name ([A-Za-z0-9_.+-]).
std::filesystem::path find_data_file(std::string_view name, const DataLookup& lookup);

}  // namespace hhv
