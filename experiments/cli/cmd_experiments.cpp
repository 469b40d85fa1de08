// `hhv experiments [NAME] [--json]`: the study registry (experiments/experiment.hpp): each thesis study
// and cross-check with the command that runs it (and its quick form, for hhv reproduce --quick) and
// the figures its source reports, with the tolerance each is compared within.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/experiment.hpp"

namespace hhv::cli {
namespace {

std::string command_text(const std::vector<std::string>& command, const std::string& name) {
  std::string s = "hhv";
  for (const auto& a : command) s += " " + a;
  return s + " --json -o " + name + ".h5";
}

nlohmann::ordered_json to_json(const experiments::Experiment& e) {
  nlohmann::ordered_json j;
  j["name"] = e.name;
  j["reference"] = e.reference;
  j["summary"] = e.summary;
  j["chapter"] = e.chapter;
  j["thesis_figure"] = e.thesis_figure;
  j["command"] = e.command;
  j["quick_command"] = e.quick_command.empty() ? e.command : e.quick_command;
  j["inputs_note"] = e.inputs_note;
  j["expected"] = nlohmann::ordered_json::array();
  for (const auto& f : e.expected)
    j["expected"].push_back({{"key", f.key},
                             {"value", f.value},  // NaN (a lost value) is written as null
                             {"unit", f.unit},
                             {"label", f.label},
                             {"source", f.source},
                             {"tolerance", f.tolerance},
                             {"tolerance_percent", f.tolerance_percent},
                             {"not_reproducible", f.not_reproducible}});
  return j;
}

}  // namespace

void add_experiments_command(CLI::App& app) {
  auto* c =
      app.add_subcommand("experiments", "The thesis studies and cross-checks hhv reproduces, and how to run each");
  auto name = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  c->add_option("name", *name, "one experiment (default: all)");
  c->add_flag("--json", *json, "print JSON");
  c->callback([name, json] {
    std::vector<const experiments::Experiment*> list;
    if (name->empty()) {
      for (const auto& e : experiments::all_experiments()) list.push_back(&e);
    } else {
      const experiments::Experiment* e = experiments::find_experiment(*name);
      HHV_THROW_UNLESS(e != nullptr, "experiment " + *name + ": not registered (hhv experiments lists them)");
      list.push_back(e);
    }
    if (*json) {
      nlohmann::ordered_json j = nlohmann::ordered_json::array();
      for (const auto* e : list) j.push_back(to_json(*e));
      std::cout << j.dump(2) << "\n";
      return;
    }
    for (const auto* e : list) {
      std::cout << e->name << "  (" << e->reference << ")\n  " << e->summary
                << "\n  run: " << command_text(e->command, e->name) << "\n";
      if (!e->quick_command.empty()) std::cout << "  quick: " << command_text(e->quick_command, e->name) << "\n";
      if (!e->inputs_note.empty()) std::cout << "  inputs: " << e->inputs_note << "\n";
      for (const auto& f : e->expected) {
        if (std::isnan(f.value))
          std::printf("  expected %s: lost  [%s]", f.key.c_str(), f.source.c_str());
        else
          std::printf("  expected %s = %g %s  [%s]", f.key.c_str(), f.value, f.unit.c_str(), f.source.c_str());
        if (!f.not_reproducible.empty())
          std::printf("  not reproducible: %s", f.not_reproducible.c_str());
        else if (f.tolerance_percent > 0)
          std::printf("  within %g %%", f.tolerance_percent);
        else
          std::printf("  within %g", f.tolerance);
        std::printf("\n");
      }
      std::fflush(stdout);
    }
  });
}

}  // namespace hhv::cli
