// `ftlab tune` as a library function: one loop's gain (or several gains at once) searched for no
// overshoot and fastest settling, written as a scenario fragment. Options are checked once
// (IsValid); the result carries the summary the CLI prints.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tune/tune.h"

namespace ftlab {

struct TuneCommandOptions {
  std::string scenario;  ///< the scenario file
  TuneOptions tune;      ///< loop, --set overrides, --key, plants, truth, jobs, span
  /// --gain: several gains tuned at once, each a group of keys set to one value (not with
  /// tune.keys).
  std::vector<std::vector<std::string>> gains;
  std::string out;  ///< the fragment ("" = runs/<name>_tune/<loop>_gains.yaml)

  /// True if the options can be run; else *why (may be null) names the option.
  bool IsValid(std::string* why) const;
};

struct TuneCommandResult {
  std::vector<TuneResult> results;  ///< one search, or each gain's last search with --gain
  bool several = false;             ///< --gain
  std::string fragment;             ///< the scenario fragment written
  std::string out;                  ///< where

  /// The before/after tables, the runs and keys, and where the fragment is (as ftlab tune).
  std::string BriefReport() const;
};

/// Tunes. Bad input (the scenario, a plant's key, the options) fails before any run, and the
/// fragment's file is claimed then (a user's file there stops it). `before_write`, if set, is
/// called with the result before the fragment is written (the CLI prints it there).
TuneCommandResult RunTuneCommand(
    const TuneCommandOptions& options,
    const std::function<void(const TuneCommandResult&)>& before_write = nullptr);

}  // namespace ftlab
