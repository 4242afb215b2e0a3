// Search a loop's gains and write a scenario fragment (ftlab tune).
#include "app/cli.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands/tune_command.h"
#include "common/errors.h"

namespace ftlab::cli {
namespace {

struct TuneCli {
  explicit TuneCli(Shared& s) : sets(s.sets), jobs(s.jobs) {}
  std::vector<std::string>& sets;
  int& jobs;
  std::string tune_path, tune_loop = "force", tune_out;
  std::vector<std::string> tune_keys, tune_gains, tune_plants;
  double tune_span = 16.0;
  bool tune_truth = false;

  int Run() {
    ftlab::TuneCommandOptions c;
    c.scenario = tune_path;
    ftlab::TuneOptions& o = c.tune;
    o.loop = ftlab::ParseTuneLoop(tune_loop);
    o.sets = sets;
    o.keys = tune_keys;
    o.jobs = jobs;
    o.span = tune_span;
    o.truth = tune_truth;
    o.progress = isatty(fileno(stderr));
    auto split = [](const std::string& text, char sep) {
      std::vector<std::string> out;
      for (size_t a = 0, b; a <= text.size(); a = b + 1) {
        b = std::min(text.find(sep, a), text.size());
        if (b > a) out.push_back(text.substr(a, b - a));
      }
      return out;
    };
    for (const auto& p : tune_plants) {
      o.plants.push_back(split(p, ';'));
      if (o.plants.back().empty()) throw ftlab::ScenarioError("tune --plant '" + p + "': expected KEY=V[;KEY=V...]");
      for (const auto& x : o.plants.back()) {
        if (x.find('=') == std::string::npos) {
          throw ftlab::ScenarioError("tune --plant '" + p + "': '" + x + "' is no KEY=VALUE");
        }
      }
    }
    for (const auto& g : tune_gains) c.gains.push_back(split(g, ','));
    c.out = tune_out;
    ftlab::RunTuneCommand(c, [](const ftlab::TuneCommandResult& r) {
      std::fputs(r.BriefReport().c_str(), stdout);
      CheckStandardStreams();  // before the fragment replaces the old one
    });
    return 0;
  }
};

}  // namespace

Command AddTuneCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<TuneCli>(shared);
  CLI::App* tune = app.add_subcommand(
      "tune", "Search a loop's gain for no overshoot and fastest settling; write a scenario fragment");
  tune->add_option("scenario", c->tune_path, "Scenario YAML file")->required();
  tune->add_option("--loop", c->tune_loop, "position | force | torque (required: which loop to tune)")
      ->required()
      ->check(CLI::IsMember({"position", "force", "torque"}));
  tune->add_option("--set", shared.sets, "Override a value in every candidate: key.path=value");
  tune->add_option("--key", c->tune_keys,
                   "Tune this scenario key instead of the loop's gain (repeatable: one gain "
                   "set to all; e.g. phases.0.law.params.force_ki)");
  tune->add_option("--gain", c->tune_gains,
                   "KEY[,KEY2...]: one gain of several tuned at once (repeatable; coordinate "
                   "descent, the others held; not with --key)");
  tune->add_option("--plant", c->tune_plants,
                   "KEY=V[;KEY=V...]: also score every candidate on this plant (repeatable); "
                   "the cost is the worst plant's");
  tune->add_option("--jobs", shared.jobs, "Parallel runs (default: cores)")->check(kJobs);
  tune->add_flag("--truth", c->tune_truth,
                 "Judge the criteria on the ground-truth contact wrench (contact_* metrics) "
                 "instead of the regulated feedback");
  tune->add_option("--span", c->tune_span, "Search [v/SPAN, v*SPAN] around the scenario's gain")
      ->check(NumberIn(1.0, 1e6, false, false));
  tune->add_option("--out", c->tune_out, "Fragment file (default: runs/<name>_tune/<loop>_gains.yaml)");
  AddSetFileOption(tune, shared);
  return {tune, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
