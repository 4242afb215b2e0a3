// `ftlab check` and ftlab.check as library functions: scenarios run against their expect:
// bounds and, optionally, their stored baselines, with a JUnit report. Options are checked once
// (IsValid); the result carries the tables both front ends print.
#pragma once

#include <string>
#include <vector>

#include "metrics/baseline.h"
#include "sim/batch.h"

namespace ftlab {

struct CheckCommandOptions {
  std::vector<std::string> paths;         ///< scenario files or folders (empty: default_dir)
  std::string default_dir = "scenarios";  ///< the folder checked without paths
  std::vector<std::string> sets;          ///< key.path=value overrides for every scenario
  int jobs = 1;                           ///< parallel runs, >= 1
  std::string baseline_dir;               ///< compare every metric with DIR/<scenario>.json
  bool update_baseline = false;           ///< rewrite those files instead (needs baseline_dir)
  std::string junit_path;                 ///< write a JUnit XML report there ("" none)

  /// True if the options can be run; else *why (may be null) names the option.
  bool IsValid(std::string* why) const;
};

struct CheckCommandResult {
  std::vector<CheckOutcome> outcomes;            ///< one per scenario, in order
  std::vector<std::vector<BaselineDiff>> diffs;  ///< per scenario: its baseline's differences
  std::vector<std::string> notes;                ///< per scenario: its baseline's note ("")

  int ExitCode() const;  ///< the worst scenario's
  int Failed() const;    ///< scenarios that did not pass
  /// The bound table: one line per bound, and each scenario's message.
  std::string ChecksTable() const;
  /// The baselines' notes and difference tables.
  std::string BaselineReport() const;
  /// "N scenarios: P passed, F failed".
  std::string Summary() const;
  /// All three, as `ftlab check` prints them.
  std::string BriefReport() const { return ChecksTable() + BaselineReport() + Summary(); }
  /// One test case per scenario, a failure naming every failed bound, failure that is no bound
  /// and baseline difference.
  std::string JunitXml() const;
};

/// Collects the scenarios and runs them against their bounds (claiming junit_path first, so a
/// file ftlab did not make stops the check before it runs), with a progress line on a terminal's
/// stderr if `progress`. Throws InputError for invalid options (IsValid's message) or no
/// scenario; Interrupted if interrupted.
CheckCommandResult RunCheckCommand(const CheckCommandOptions& options, bool progress = true);

/// Compares each outcome with its baseline (or rewrites it, with update_baseline): fills diffs
/// and notes; a difference or a missing baseline fails the scenario. No-op without baseline_dir.
/// Throws ScenarioError for two scenarios of one name, IoError for a bad baseline.
void CompareCheckBaselines(const CheckCommandOptions& options, CheckCommandResult* result);

/// Writes the JUnit report to options.junit_path (atomically, claimed as ftlab's).
void WriteCheckJunit(const CheckCommandOptions& options, const CheckCommandResult& result);

/// A number as the check tables print it (%.6g), and a bound (">= a, <= b").
std::string ReportNumber(double x);
std::string BoundText(const Bound& b);

}  // namespace ftlab
