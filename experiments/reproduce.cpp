#include "experiments/reproduce.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "experiments/child_process.hpp"

namespace hhv::experiments {
namespace {

const nlohmann::json* find_in(const nlohmann::json& at, const std::string& rest) {
  if (at.is_array()) {
    const std::size_t dot = rest.find('.');
    const std::string part = rest.substr(0, dot);
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) return nullptr;
    const std::size_t i = std::stoul(part);
    if (i >= at.size()) return nullptr;
    return dot == std::string::npos ? &at[i] : find_in(at[i], rest.substr(dot + 1));
  }
  if (!at.is_object()) return nullptr;
  if (at.contains(rest)) return &at[rest];
  // the longest key before a dot first: "best_design" holds "hpa.pressure_min_MPa"
  for (std::size_t dot = rest.rfind('.'); dot != std::string::npos && dot > 0; dot = rest.rfind('.', dot - 1)) {
    const std::string head = rest.substr(0, dot);
    if (at.contains(head))
      if (const nlohmann::json* v = find_in(at[head], rest.substr(dot + 1))) return v;
  }
  return nullptr;
}

double typical_seconds(const Experiment& e, bool quick) { return quick ? e.quick_seconds : e.seconds; }

std::filesystem::path result_file(const ReproduceOptions& o, const Experiment& e) {
  // quick and full runs keep their own files: a sweep's checkpoint of the one is not the other's
  return o.output_dir / "data" / (e.name + (o.quick ? ".quick" : "") + ".h5");
}

nlohmann::ordered_json figure_json(const FigureComparison& c) {
  const ExpectedFigure& f = *c.figure;
  nlohmann::ordered_json j;
  j["key"] = f.key;
  j["label"] = f.label;
  j["unit"] = f.unit;
  j["source"] = f.source;
  j["thesis"] = std::isnan(f.value) ? nlohmann::ordered_json() : nlohmann::ordered_json(f.value);
  j["hhv"] = c.hhv ? nlohmann::ordered_json(*c.hhv) : nlohmann::ordered_json();
  j["tolerance"] = f.tolerance;
  j["tolerance_percent"] = f.tolerance_percent;
  j["not_reproducible"] = f.not_reproducible;
  j["agreement"] = agreement_name(c.agreement);
  return j;
}

}  // namespace

const char* agreement_name(Agreement a) {
  switch (a) {
    case Agreement::kAgrees: return "agrees";
    case Agreement::kDiffers: return "differs";
    case Agreement::kNotReproducible: return "not_reproducible";
    case Agreement::kMissing: break;
  }
  return "missing";
}

const nlohmann::json* find_summary_value(const nlohmann::json& summary, const std::string& dotted) {
  return dotted.empty() ? nullptr : find_in(summary, dotted);
}

FigureComparison compare_figure(const ExpectedFigure& figure, const nlohmann::json* summary) {
  FigureComparison c;
  c.figure = &figure;
  const nlohmann::json* v = summary ? find_summary_value(*summary, figure.key) : nullptr;
  if (v != nullptr && v->is_number()) c.hhv = v->get<double>();
  if (v != nullptr && v->is_boolean()) c.hhv = v->get<bool>() ? 1.0 : 0.0;
  if (!figure.not_reproducible.empty()) {
    c.agreement = Agreement::kNotReproducible;
  } else if (!c.hhv) {
    c.agreement = Agreement::kMissing;
  } else {
    const double allowed = std::max(figure.tolerance, figure.tolerance_percent / 100.0 * std::abs(figure.value));
    c.agreement = std::abs(*c.hhv - figure.value) <= allowed ? Agreement::kAgrees : Agreement::kDiffers;
  }
  return c;
}

std::vector<std::string> child_arguments(const Experiment& e, bool quick, const std::filesystem::path& h5) {
  std::vector<std::string> args = quick && !e.quick_command.empty() ? e.quick_command : e.command;
  for (std::string& a : args) {
    if (!a.starts_with("data/")) continue;
    for (const auto& dir : data_search_dirs(DataLookup{})) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(dir / a.substr(5), ec)) {
        a = (dir / a.substr(5)).string();
        break;
      }
    }
  }
  args.insert(args.end(), {"--json", "-o", h5.string()});
  return args;
}

std::size_t ReproduceResult::count(Agreement a) const {
  std::size_t n = 0;
  for (const auto& o : outcomes)
    for (const auto& f : o.figures) n += f.agreement == a;
  return n;
}

std::size_t ReproduceResult::failed() const {
  std::size_t n = 0;
  for (const auto& o : outcomes) n += o.exit_code != 0;
  return n;
}

std::vector<const Experiment*> selected_experiments(const std::vector<std::string>& only) {
  for (const auto& name : only)
    HHV_THROW_UNLESS(find_experiment(name) != nullptr,
                     "--only " + name + ": not a registered experiment (hhv experiments lists them)");
  std::vector<const Experiment*> list;
  for (const Experiment& e : all_experiments())
    if (only.empty() || std::find(only.begin(), only.end(), e.name) != only.end()) list.push_back(&e);
  return list;
}

ReproduceResult reproduce(const ReproduceOptions& options) {
  const std::vector<const Experiment*> list = selected_experiments(options.only);
  std::filesystem::create_directories(options.output_dir / "data");
  double remaining = 0;
  for (const auto* e : list) remaining += typical_seconds(*e, options.quick);

  ReproduceResult result;
  const auto t0 = std::chrono::steady_clock::now();
  double typical_done = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Experiment& e = *list[i];
    const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    // the typical times scaled by how this machine has done on them so far
    const auto eta = [&] { return std::max(0.0, typical_done > 0 ? remaining * elapsed() / typical_done : remaining); };
    if (options.progress) options.progress({i, list.size(), &e, false, 0, 0, elapsed(), eta()});

    ExperimentOutcome o;
    o.experiment = &e;
    const std::filesystem::path h5 = result_file(options, e);
    o.arguments = child_arguments(e, options.quick, h5);
    const std::filesystem::path stem = h5.parent_path() / h5.stem();
    const ChildResult run =
        run_child(options.hhv_binary, o.arguments, stem.string() + ".json", stem.string() + ".log");
    o.exit_code = run.exit_code;
    o.seconds = run.seconds;
    if (o.exit_code == 0) {
      std::ifstream in(stem.string() + ".json");
      o.summary = nlohmann::json::parse(in, nullptr, false);
      if (o.summary.is_discarded()) {
        o.summary = nullptr;
        o.exit_code = kExitInternal;
        o.error = "its standard output is not JSON";
      }
    } else {
      o.error = last_line(stem.string() + ".log");
      if (o.error.empty()) o.error = "exit " + std::to_string(o.exit_code) + " without a message";
    }
    for (const auto& f : e.expected) o.figures.push_back(compare_figure(f, o.exit_code == 0 ? &o.summary : nullptr));
    result.outcomes.push_back(std::move(o));

    remaining -= typical_seconds(e, options.quick);
    typical_done += typical_seconds(e, options.quick);
    if (options.progress)
      options.progress({i, list.size(), &e, true, result.outcomes.back().exit_code, result.outcomes.back().seconds,
                        elapsed(), eta()});
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

nlohmann::ordered_json results_json(const ReproduceResult& result, const ReproduceOptions& options) {
  nlohmann::ordered_json j;
  j["tool_version"] = kToolVersion;
  j["git_commit"] = git_commit();
  j["quick"] = options.quick;
  j["seconds"] = result.seconds;
  j["experiments_failed"] = result.failed();
  j["agreement_counts"] = {{"agrees", result.count(Agreement::kAgrees)},
                           {"differs", result.count(Agreement::kDiffers)},
                           {"not_reproducible", result.count(Agreement::kNotReproducible)},
                           {"missing", result.count(Agreement::kMissing)}};
  j["experiments"] = nlohmann::ordered_json::array();
  for (const auto& o : result.outcomes) {
    const Experiment& e = *o.experiment;
    const std::filesystem::path h5 = result_file(options, e);
    nlohmann::ordered_json x;
    x["name"] = e.name;
    x["chapter"] = e.chapter;
    x["reference"] = e.reference;
    x["summary"] = e.summary;
    x["thesis_figure"] = e.thesis_figure;
    x["inputs_note"] = e.inputs_note;
    x["command"] = options.quick && !e.quick_command.empty() ? e.quick_command : e.command;
    x["arguments"] = o.arguments;
    x["exit_code"] = o.exit_code;
    x["seconds"] = o.seconds;
    x["error"] = o.error;
    x["result_file"] = std::filesystem::relative(h5, options.output_dir).string();
    x["summary_file"] = std::filesystem::relative(h5.parent_path() / (h5.stem().string() + ".json"), options.output_dir).string();
    x["log_file"] = std::filesystem::relative(h5.parent_path() / (h5.stem().string() + ".log"), options.output_dir).string();
    x["figures"] = nlohmann::ordered_json::array();
    for (const auto& f : o.figures) x["figures"].push_back(figure_json(f));
    j["experiments"].push_back(x);
  }
  return j;
}

}  // namespace hhv::experiments
