#include "experiments/cli/sweep_files.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <system_error>

#include "core/error.hpp"
#include "core/result_file.hpp"
#include "core/vehicle_config.hpp"
#include "design/checkpoint.hpp"
#include "design/sweep_table.hpp"

namespace hhv::cli {
namespace {

// The rows of an earlier result file of the same study; none when there is no such file.
void add_rows_of_result_file(const design::Evaluator& ev, const std::filesystem::path& output,
                             std::map<std::size_t, design::PointRecord>& done) {
  std::error_code ec;
  if (!std::filesystem::exists(output, ec)) return;
  if (design::read_string_attribute(output, "/points", "fingerprint") != ev.study().fingerprint()) return;
  const std::vector<std::string> columns = ev.columns();
  const std::size_t width = columns.size(), timing_width = ev.timing_columns().size();
  const design::PointTable t = design::read_point_table(output);
  bool same = t.columns.size() == width + 1 && t.column("point") == 0;
  for (std::size_t c = 0; same && c < width; ++c) same = t.columns[c + 1] == columns[c];
  if (!same) return;
  design::PointTable timing;
  try {
    timing = design::read_point_table(output, "/timing");
  } catch (const InputError&) {
    // a file without /timing: its points keep NaN seconds
  }
  const bool has_timing = timing.rows() == t.rows() && timing.columns.size() == timing_width + 1;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    design::PointRecord r;
    r.index = static_cast<std::size_t>(t.values[0][i]);
    for (std::size_t c = 0; c < width; ++c) r.row.push_back(t.values[c + 1][i]);
    for (std::size_t c = 0; c < timing_width; ++c) r.timing.push_back(has_timing ? timing.values[c + 1][i] : NAN);
    if (r.index < ev.study().num_points()) done[r.index] = std::move(r);
  }
}

}  // namespace

std::vector<design::PointRecord> finished_points(const design::Evaluator& ev, const std::filesystem::path& output,
                                                 const std::map<std::size_t, design::PointRecord>& checkpointed) {
  std::map<std::size_t, design::PointRecord> done;
  add_rows_of_result_file(ev, output, done);
  const std::size_t total = ev.study().num_points();
  for (const auto& [i, r] : checkpointed) {
    if (i >= total) continue;
    const auto earlier = done.find(i);
    HHV_THROW_UNLESS(earlier == done.end() || std::memcmp(earlier->second.row.data(), r.row.data(),
                                                           r.row.size() * sizeof(double)) == 0,
                     design::Checkpoint::path_for(output).string() + ": point " + std::to_string(i) +
                         " has other results than in " + output.string() +
                         ": they are of two studies; remove the checkpoint to start afresh");
    done[i] = r;
  }
  std::vector<design::PointRecord> out;
  for (auto& [i, r] : done) out.push_back(std::move(r));
  return out;
}

void write_sweep_result(const std::filesystem::path& output, const std::string& command_line,
                        const design::Evaluator& ev, const design::SweepResult& result, const Summary& summary) {
  ResultFile f(output, command_line, to_toml(ev.base_vehicle()));
  write_point_table(f, "/points", design::points_table(ev, result));
  write_point_table(f, "/timing", design::timing_table(ev, result));
  f.write_attribute("/study", "study_toml", ev.study().text);
  f.write_attribute("/study", "fingerprint", ev.study().fingerprint());
  f.write_summary(summary);
  f.commit();
}

}  // namespace hhv::cli
