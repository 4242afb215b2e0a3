#include "commands/check_command.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "commands/text.h"
#include "common/errors.h"
#include "common/interrupt.h"
#include "common/progress.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "io/output_path.h"

namespace ftlab {
namespace {

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The stored baseline of `scenario` at `file` (null if there is none). Throws IoError.
nlohmann::json ReadBaseline(const std::string& file, const std::string& scenario) {
  nlohmann::json previous;
  if (!std::filesystem::exists(file)) return previous;
  try {
    previous = nlohmann::json::parse(ReadInputFile(file, 64 * kMiB, "baseline"));
  } catch (const nlohmann::json::exception& e) {
    throw IoError(file + ": not a baseline (JSON): " + e.what());
  }
  if (const std::string bad = CheckBaseline(previous, scenario); !bad.empty()) {
    throw IoError(file + ": " + bad);
  }
  return previous;
}

// One baseline file per scenario name: two scenarios of one name would share it.
void RefuseSharedBaselines(const std::vector<CheckOutcome>& outcomes, const std::string& dir) {
  for (size_t i = 0; i < outcomes.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (!outcomes[i].scenario.empty() && outcomes[i].scenario == outcomes[j].scenario) {
        throw ScenarioError("check --baseline: " + outcomes[j].file + " and " + outcomes[i].file +
                            " are both named '" + outcomes[i].scenario + "' and would share " +
                            dir + "/" + outcomes[i].scenario +
                            ".json; give one of them another name");
      }
    }
  }
}

}  // namespace

std::string ReportNumber(double x) { return Format("%.6g", x); }

std::string BoundText(const Bound& b) {
  std::string out;
  if (b.min) out += ">= " + ReportNumber(*b.min);
  if (b.max) out += std::string(out.empty() ? "" : ", ") + "<= " + ReportNumber(*b.max);
  return out;
}

bool CheckCommandOptions::IsValid(std::string* why) const {
  std::string w;
  if (update_baseline && baseline_dir.empty()) w = "check: --update-baseline needs --baseline DIR";
  if (jobs < 1) w = "check: --jobs " + std::to_string(jobs) + ": expected a whole number >= 1";
  if (why) *why = w;
  return w.empty();
}

int CheckCommandResult::ExitCode() const {
  int worst = 0;
  for (const auto& o : outcomes) worst = std::max(worst, o.exit_code);
  return worst;
}

int CheckCommandResult::Failed() const {
  int failed = 0;
  for (const auto& o : outcomes) failed += o.exit_code != 0;
  return failed;
}

std::string CheckCommandResult::ChecksTable() const {
  std::string t =
      Format("%-34s %-34s %-14s %-24s %s\n", "scenario", "metric", "value", "bound", "result");
  for (const auto& o : outcomes) {
    for (const auto& c : o.checks) {
      t += Format("%-34s %-34s %-14s %-24s %s\n", o.file.c_str(), c.bound.metric.c_str(),
                  c.value ? ReportNumber(*c.value).c_str() : "null", BoundText(c.bound).c_str(),
                  c.pass ? "pass" : "FAIL");
    }
    if (!o.message.empty()) t += Format("%-34s %s\n", o.file.c_str(), o.message.c_str());
  }
  return t;
}

std::string CheckCommandResult::BaselineReport() const {
  std::string t;
  for (size_t i = 0; i < outcomes.size(); ++i) {
    if (i >= notes.size() || notes[i].empty()) continue;
    t += Format("%-34s %s\n", outcomes[i].file.c_str(), notes[i].c_str());
    if (diffs[i].empty()) continue;
    t += Format("  %-44s %-14s %-14s %s\n", "metric", "baseline", "now", "change");
    for (const auto& d : diffs[i]) {
      t += Format("  %-44s %-14s %-14s %s\n", d.metric.c_str(), d.baseline.c_str(), d.now.c_str(),
                  d.change.c_str());
    }
  }
  return t;
}

std::string CheckCommandResult::Summary() const {
  return Format("%zu scenarios: %zu passed, %d failed\n", outcomes.size(),
                outcomes.size() - static_cast<size_t>(Failed()), Failed());
}

std::string CheckCommandResult::JunitXml() const {
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n";
  x += "  <testsuite name=\"ftlab check\" tests=\"" + std::to_string(outcomes.size()) +
       "\" failures=\"" + std::to_string(Failed()) + "\">\n";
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
        text += "expect " + c.bound.metric + ": " + (c.value ? ReportNumber(*c.value) : "null") +
                ", bound " + BoundText(c.bound) + "\n";
      }
    }
    if (!o.message.empty()) text += o.message + "\n";
    if (!notes[i].empty()) text += notes[i] + "\n";
    for (const auto& d : diffs[i]) {
      text +=
          "  " + d.metric + ": baseline " + d.baseline + ", now " + d.now + " (" + d.change + ")\n";
    }
    const std::string first = text.substr(0, text.find('\n'));
    x += ">\n      <failure message=\"" + XmlEscape(first) + "\" type=\"exit " +
         std::to_string(o.exit_code) + "\">" + XmlEscape(text) + "</failure>\n    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

CheckCommandResult RunCheckCommand(const CheckCommandOptions& options, bool progress) {
  const auto files = CollectScenarios(options.paths, options.default_dir);
  if (files.empty()) {
    throw ScenarioError("check: no scenario files (*.yaml) in " +
                        (options.paths.empty() ? options.default_dir : options.paths[0]) +
                        ": nothing to check");
  }
  if (std::string why; !options.IsValid(&why)) throw ScenarioError(why);
  if (!options.junit_path.empty())
    ClaimOutputFile(options.junit_path, MadeFile::kJunit, "check --junit");
  Progress bar("check", static_cast<long>(files.size()), stderr,
               progress && isatty(fileno(stderr)));
  CheckCommandResult r;
  r.outcomes = RunChecks(files, options.sets, options.jobs, &bar);
  bar.Done();
  if (InterruptRequested()) throw Interrupted("check interrupted");
  r.diffs.resize(r.outcomes.size());
  r.notes.resize(r.outcomes.size());
  return r;
}

void CompareCheckBaselines(const CheckCommandOptions& options, CheckCommandResult* result) {
  if (options.baseline_dir.empty()) return;
  std::vector<CheckOutcome>& outcomes = result->outcomes;
  RefuseSharedBaselines(outcomes, options.baseline_dir);
  for (size_t i = 0; i < outcomes.size(); ++i) {
    auto& o = outcomes[i];
    if (o.scenario.empty() || o.metrics.is_null()) continue;  // did not run: already failed
    const std::string file = options.baseline_dir + "/" + o.scenario + ".json";
    const nlohmann::json previous = ReadBaseline(file, o.scenario);
    if (options.update_baseline) {
      ClaimOutputFile(file, MadeFile::kBaseline, "check --update-baseline");
      WriteFileAtomic(file, MakeBaseline(o.scenario, o.file, o.metrics, previous).dump(2) + "\n");
      result->notes[i] = "baseline written: " + file;
      continue;
    }
    if (previous.is_null()) {
      result->notes[i] = "no baseline " + file + " (write it with --update-baseline)";
      o.exit_code = std::max(o.exit_code, 1);
      continue;
    }
    result->diffs[i] = CompareWithBaseline(previous, o.metrics);
    if (!result->diffs[i].empty()) {
      o.exit_code = std::max(o.exit_code, 1);
      result->notes[i] = std::to_string(result->diffs[i].size()) + " metrics differ from " + file;
    }
  }
}

void WriteCheckJunit(const CheckCommandOptions& options, const CheckCommandResult& result) {
  if (options.junit_path.empty()) return;
  ClaimOutputFile(options.junit_path, MadeFile::kJunit, "check --junit");  // again, just before
  WriteFileAtomic(options.junit_path, result.JunitXml());
}

}  // namespace ftlab
