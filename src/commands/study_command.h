// `ftlab study` as a library function: a study's operations run (whole, or one shard of N) or
// the shards' parts merged, its claims judged, and its result set (study.csv, report.md,
// study.json, study.yaml, figures/) published whole. Options are checked once (IsValid).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/batch.h"
#include "study/study.h"

namespace ftlab {

struct StudyCommandOptions {
  std::string study;           ///< the study file
  int jobs = 1;                ///< parallel runs, >= 1
  std::optional<Shard> shard;  ///< run only shard K of N of every operation (parts, no report)
  std::string merge_dir;       ///< join DIR's parts into DIR's results instead of running
  std::string out_dir;         ///< "" = runs/<study name>_study
  bool figures = true;         ///< figures/ (scripts/plot_study.py, needs matplotlib)

  /// True if the options can be run; else *why (may be null) names the option.
  bool IsValid(std::string* why) const;
};

struct StudyCommandResult {
  std::string study;                   ///< the study file
  std::string name;                    ///< the study's name
  std::string dir;                     ///< its folder
  std::vector<std::string> claims;     ///< the claims' statements
  std::vector<ClaimOutcome> outcomes;  ///< one per claim (none for a shard)
  size_t variants = 0;                 ///< run (or merged) here
  size_t total = 0;                    ///< of the whole study
  size_t failed = 0;                   ///< variants that failed to run
  bool figures = true;
  std::optional<Shard> shard;

  /// 0 if every claim holds and every variant ran, else 1 (a shard: 0).
  int ExitCode() const;
  /// One line per claim and where the results are.
  std::string BriefReport() const;
};

/// Runs (or merges) the study. Bad input (the file, the options, a variant that is bad input)
/// fails with nothing written; the folder is claimed (and, unless sharded, held) before any run.
/// `before_publish`, if set, is called with the result before the set replaces the old one (the
/// CLI prints it there; a throw publishes nothing). Throws Interrupted if interrupted.
StudyCommandResult RunStudyCommand(
    const StudyCommandOptions& options, bool progress = false,
    const std::function<void(const StudyCommandResult&)>& before_publish = nullptr);

}  // namespace ftlab
