// `ftlab sweep` and ftlab.sweep as library functions: variants of a scenario (the Cartesian
// product of its axes) run and tabulated, whole or as one shard of N, or the shards' parts
// merged. Options are checked once (IsValid); the result carries the table both front ends print.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/batch.h"

namespace ftlab {

struct SweepCommandOptions {
  std::string scenario;           ///< the scenario file ("" with merge_dir)
  std::vector<SweepAxis> axes;    ///< at least one (none with merge_dir)
  std::vector<std::string> sets;  ///< key.path=value overrides of every variant
  int jobs = 1;                   ///< parallel runs, >= 1
  std::optional<Shard> shard;     ///< run only shard K of N and write its part file
  std::string merge_dir;          ///< join DIR's part files instead of running
  std::string out_dir;            ///< "" = runs/<scenario name>_sweep
  bool write_outputs = true;      ///< false: the table is only returned (ftlab.sweep)

  /// True if the options can be run; else *why (may be null) names the option.
  bool IsValid(std::string* why) const;
};

struct SweepCommandResult {
  std::vector<SweepAxis> axes;
  std::vector<SweepRow> rows;
  std::string scenario;  ///< the scenario's name
  size_t total = 0;      ///< variants of the whole sweep (all shards)
  std::string dir;       ///< the sweep's folder (the merged one with merge_dir)
  std::string written;   ///< the table's file: DIR/sweep.csv or the part ("" if none)
  bool merged = false, sharded = false;

  /// 2 if a variant was bad input, else 0 (diverged or failed variants are rows, not errors).
  int ExitCode() const;
  /// One line per variant: its values, its exit code and message.
  std::string RowsTable() const;
  /// Where the results are ("results: DIR/sweep.csv (N variants)").
  std::string Summary() const;
  std::string BriefReport() const { return RowsTable() + Summary(); }
  std::string Csv() const { return SweepCsv(axes, rows); }
};

/// Runs (or merges) the sweep, with a progress line on a terminal's stderr if `progress`. Bad
/// input fails before any variant runs (InputError, IsValid's message or the scenario's); the
/// output folder is claimed and, for a whole sweep, locked first. `before_write`, if given, is
/// called with the finished table before its files are written (the CLI prints it there).
/// Throws Interrupted if interrupted (nothing written).
SweepCommandResult RunSweepCommand(
    const SweepCommandOptions& options, bool progress = false,
    const std::function<void(const SweepCommandResult&)>& before_write = nullptr);

}  // namespace ftlab
