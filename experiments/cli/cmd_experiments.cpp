// `hhv experiments [NAME] [--json]`: the study registry (experiments/experiment.hpp): each thesis study
// and cross-check with the command that runs it and the figures its source reports.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "experiments/cli/cli.hpp"
#include "experiments/experiment.hpp"

namespace hhv::cli {
namespace {

std::string command_text(const experiments::Experiment& e) {
  std::string s = "hhv";
  for (const auto& a : e.command) s += " " + a;
  return s;
}

nlohmann::ordered_json to_json(const experiments::Experiment& e) {
  nlohmann::ordered_json j;
  j["name"] = e.name;
  j["reference"] = e.reference;
  j["summary"] = e.summary;
  j["command"] = e.command;
  j["inputs_note"] = e.inputs_note;
  j["expected"] = nlohmann::ordered_json::array();
  for (const auto& f : e.expected) j["expected"].push_back({{"key", f.key}, {"value", f.value}, {"source", f.source}});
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
      std::cout << e->name << "  (" << e->reference << ")\n  " << e->summary << "\n  run: " << command_text(*e)
                << " --json\n";
      if (!e->inputs_note.empty()) std::cout << "  inputs: " << e->inputs_note << "\n";
      for (const auto& f : e->expected)
        std::printf("  expected %s = %g  [%s]\n", f.key.c_str(), f.value, f.source.c_str());
      std::fflush(stdout);
    }
  });
}

}  // namespace hhv::cli
