// Run scenarios and check their bounds and baselines (ftlab check), with a JUnit report.
#include "app/cli.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/interrupt.h"
#include "common/progress.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "io/output_path.h"
#include "metrics/baseline.h"
#include "schema/yaml_reader.h"
#include "sim/batch.h"

namespace ftlab::cli {
namespace {

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// `ftlab check`'s outcomes as JUnit XML: one test case per scenario, a failure naming every
// failed bound, failure that is no bound, and baseline difference.
std::string JunitXml(const std::vector<ftlab::CheckOutcome>& outcomes,
                     const std::vector<std::vector<ftlab::BaselineDiff>>& diffs,
                     const std::vector<std::string>& notes) {
  int failures = 0;
  for (const auto& o : outcomes) failures += o.exit_code != 0;
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n";
  x += "  <testsuite name=\"ftlab check\" tests=\"" + std::to_string(outcomes.size()) +
       "\" failures=\"" + std::to_string(failures) + "\">\n";
  for (size_t i = 0; i < outcomes.size(); ++i) {
    const auto& o = outcomes[i];
    x += "    <testcase classname=\"ftlab.check\" name=\"" + XmlEscape(o.file) + "\"";
    if (o.exit_code == 0) {
      x += "/>\n";
      continue;
    }
    std::string text;
    for (const auto& c : o.checks) {
      if (!c.pass) {
        text += "expect " + c.bound.metric + ": " + (c.value ? Num(*c.value) : "null") + ", bound " +
                BoundText(c.bound) + "\n";
      }
    }
    if (!o.message.empty()) text += o.message + "\n";
    if (!notes[i].empty()) text += notes[i] + "\n";
    for (const auto& d : diffs[i]) {
      text += "  " + d.metric + ": baseline " + d.baseline + ", now " + d.now + " (" + d.change + ")\n";
    }
    const std::string first = text.substr(0, text.find('\n'));
    x += ">\n      <failure message=\"" + XmlEscape(first) + "\" type=\"exit " +
         std::to_string(o.exit_code) + "\">" + XmlEscape(text) + "</failure>\n    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

struct CheckCli {
  explicit CheckCli(Shared& s) : sets(s.sets), jobs(s.jobs) {}
  std::vector<std::string>& sets;
  int& jobs;
  std::vector<std::string> check_paths;
  std::string baseline_dir, junit_path;
  bool update_baseline = false;

  // Each outcome against its baseline DIR/<scenario>.json (or that file rewritten, with
  // --update-baseline): the differences and a note per scenario; a difference fails it.
  void CompareBaselines(std::vector<ftlab::CheckOutcome>* outcomes_in,
                        std::vector<std::vector<ftlab::BaselineDiff>>* diffs_out,
                        std::vector<std::string>* notes_out) const {
    std::vector<ftlab::CheckOutcome>& outcomes = *outcomes_in;
    std::vector<std::vector<ftlab::BaselineDiff>>& diffs = *diffs_out;
    std::vector<std::string>& baseline_notes = *notes_out;
    // One baseline file per scenario name: two scenarios of one name would share it.
    for (size_t i = 0; i < outcomes.size(); ++i) {
      for (size_t j = 0; j < i; ++j) {
        if (!outcomes[i].scenario.empty() && outcomes[i].scenario == outcomes[j].scenario) {
          throw ftlab::ScenarioError("check --baseline: " + outcomes[j].file + " and " +
                                     outcomes[i].file + " are both named '" + outcomes[i].scenario +
                                     "' and would share " + baseline_dir + "/" + outcomes[i].scenario +
                                     ".json; give one of them another name");
        }
      }
    }
    for (size_t i = 0; i < outcomes.size(); ++i) {
      auto& o = outcomes[i];
      if (o.scenario.empty() || o.metrics.is_null()) continue;  // did not run: already failed
      const std::string file = baseline_dir + "/" + o.scenario + ".json";
      nlohmann::json previous;
      if (std::filesystem::exists(file)) {
        try {
          previous = nlohmann::json::parse(ftlab::ReadInputFile(file, 64 * ftlab::kMiB, "baseline"));
        } catch (const nlohmann::json::exception& e) {
          throw ftlab::IoError(file + ": not a baseline (JSON): " + e.what());
        }
        if (const std::string bad = ftlab::CheckBaseline(previous, o.scenario); !bad.empty()) {
          throw ftlab::IoError(file + ": " + bad);
        }
      }
      if (update_baseline) {
        ftlab::ClaimOutputFile(file, ftlab::MadeFile::kBaseline, "check --update-baseline");
        ftlab::WriteFileAtomic(file, ftlab::MakeBaseline(o.scenario, o.file, o.metrics, previous).dump(2) + "\n");
        baseline_notes[i] = "baseline written: " + file;
        continue;
      }
      if (previous.is_null()) {
        baseline_notes[i] = "no baseline " + file + " (write it with --update-baseline)";
        o.exit_code = std::max(o.exit_code, 1);
        continue;
      }
      diffs[i] = ftlab::CompareWithBaseline(previous, o.metrics);
      if (!diffs[i].empty()) {
        o.exit_code = std::max(o.exit_code, 1);
        baseline_notes[i] = std::to_string(diffs[i].size()) + " metrics differ from " + file;
      }
    }
  }

  int Run() {
    // Without arguments: scenarios/ here, else the shipped scenarios of this build's source.
    std::string default_dir = "scenarios";
    if (check_paths.empty() && !std::filesystem::is_directory(default_dir)) {
      default_dir = std::string(FTLAB_SOURCE_DIR) + "/scenarios";
      if (!std::filesystem::is_directory(default_dir)) {
        std::fprintf(stderr, "ftlab: check: no scenarios/ folder here and none at %s; pass "
                             "scenario files or folders: ftlab check SCENARIO|DIR...\n",
                     default_dir.c_str());
        return kExitBadInput;
      }
    }
    const auto files = ftlab::CollectScenarios(check_paths, default_dir);
    if (files.empty()) {
      throw ftlab::ScenarioError("check: no scenario files (*.yaml) in " +
                                 (check_paths.empty() ? default_dir : check_paths[0]) +
                                 ": nothing to check");
    }
    if (update_baseline && baseline_dir.empty()) {
      throw ftlab::ScenarioError("check: --update-baseline needs --baseline DIR");
    }
    if (!junit_path.empty()) ftlab::ClaimOutputFile(junit_path, ftlab::MadeFile::kJunit, "check --junit");
    ftlab::Progress progress("check", static_cast<long>(files.size()));
    auto outcomes = ftlab::RunChecks(files, sets, jobs, &progress);
    progress.Done();
    if (ftlab::InterruptRequested()) throw ftlab::Interrupted("check interrupted");
    int worst = 0;
    std::printf("%-34s %-34s %-14s %-24s %s\n", "scenario", "metric", "value", "bound", "result");
    for (const auto& o : outcomes) {
      for (const auto& c : o.checks) {
        std::printf("%-34s %-34s %-14s %-24s %s\n", o.file.c_str(), c.bound.metric.c_str(),
                    c.value ? Num(*c.value).c_str() : "null", BoundText(c.bound).c_str(),
                    c.pass ? "pass" : "FAIL");
      }
      if (!o.message.empty()) std::printf("%-34s %s\n", o.file.c_str(), o.message.c_str());
      worst = std::max(worst, o.exit_code);
    }
    // Baselines: every metric against the stored run, within the tolerances stored with it.
    std::vector<std::vector<ftlab::BaselineDiff>> diffs(outcomes.size());
    std::vector<std::string> baseline_notes(outcomes.size());
    if (!baseline_dir.empty()) CompareBaselines(&outcomes, &diffs, &baseline_notes);
    for (size_t i = 0; i < outcomes.size(); ++i) {
      if (baseline_notes[i].empty()) continue;
      std::printf("%-34s %s\n", outcomes[i].file.c_str(), baseline_notes[i].c_str());
      if (diffs[i].empty()) continue;
      std::printf("  %-44s %-14s %-14s %s\n", "metric", "baseline", "now", "change");
      for (const auto& d : diffs[i]) {
        std::printf("  %-44s %-14s %-14s %s\n", d.metric.c_str(), d.baseline.c_str(),
                    d.now.c_str(), d.change.c_str());
      }
    }
    worst = 0;
    for (const auto& o : outcomes) worst = std::max(worst, o.exit_code);
    int failed = 0;
    for (const auto& o : outcomes) failed += o.exit_code != 0;
    std::printf("%zu scenarios: %zu passed, %d failed\n", outcomes.size(),
                outcomes.size() - failed, failed);
    if (!junit_path.empty()) {
      CheckStandardStreams();
      ftlab::ClaimOutputFile(junit_path, ftlab::MadeFile::kJunit, "check --junit");  // again
      ftlab::WriteFileAtomic(junit_path, JunitXml(outcomes, diffs, baseline_notes));
    }
    return worst;
  }
};

}  // namespace

Command AddCheckCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<CheckCli>(shared);
  CLI::App* check = app.add_subcommand("check", "Run scenarios and check their expect: bounds (regression)");
  check->add_option("scenarios", c->check_paths, "Scenario files or folders (default: scenarios/)");
  check->add_option("--set", shared.sets, "Override a value in every scenario: key.path=value");
  check->add_option("--jobs", shared.jobs, "Parallel runs (default: cores)")->check(kJobs);
  check->add_option("--baseline", c->baseline_dir,
                    "Also compare every metric with DIR/<scenario>.json (per-metric tolerances)");
  check->add_flag("--update-baseline", c->update_baseline,
                  "Rewrite the --baseline files from this run (keeping their tolerances)");
  check->add_option("--junit", c->junit_path, "Write a JUnit XML report to FILE");
  AddSetFileOption(check, shared);
  return {check, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
