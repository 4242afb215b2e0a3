#include "commands/sweep_command.h"

#include <unistd.h>

#include <cstdio>
#include <memory>

#include "commands/text.h"
#include "common/errors.h"
#include "common/interrupt.h"
#include "common/progress.h"
#include "io/atomic_file.h"
#include "io/output_path.h"
#include "io/run_folder.h"
#include "scenario/scenario.h"

namespace ftlab {
namespace {

// Merges the parts in merge_dir (claimed and locked when the table is written there).
SweepCommandResult MergeParts(const SweepCommandOptions& o,
                              const std::function<void(const SweepCommandResult&)>& before_write) {
  std::unique_ptr<FolderLock> lock;
  if (o.write_outputs) {
    ClaimOutputFolder(o.merge_dir, {"sweep.csv", "manifest.json"}, "sweep --merge");
    lock = std::make_unique<FolderLock>(o.merge_dir, "ftlab sweep --merge");
    CheckManifest(o.merge_dir);
  }
  SweepTable t = MergeSweepParts(o.merge_dir);
  SweepCommandResult r;
  r.axes = std::move(t.axes);
  r.rows = std::move(t.rows);
  r.scenario = t.scenario;
  r.total = r.rows.size();
  r.merged = true;
  r.dir = o.merge_dir;
  if (!o.write_outputs) return r;
  r.written = o.merge_dir + "/sweep.csv";
  if (before_write) before_write(r);
  WriteFileAtomic(r.written, r.Csv());
  UpdateManifest(o.merge_dir, {"sweep.csv"},
                 {{"kind", "sweep"}, {"status", "merged"}, {"scenario", r.scenario}});
  return r;
}

}  // namespace

bool SweepCommandOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!merge_dir.empty()) {
    if (!scenario.empty() || !axes.empty() || shard) {
      return fail("sweep --merge DIR takes no scenario, --vary or --shard");
    }
    return true;
  }
  if (scenario.empty()) return fail("sweep: a scenario file is required (or --merge DIR)");
  if (axes.empty()) {
    return fail(
        "sweep: at least one axis is required (--vary KEY=V1,V2,...; in Python "
        "vary={key: [values]})");
  }
  if (jobs < 1) return fail("sweep: jobs " + std::to_string(jobs) + ": expected at least 1");
  if (shard && !ShardProblem(*shard).empty()) return fail(ShardProblem(*shard));
  return true;
}

int SweepCommandResult::ExitCode() const {
  for (const SweepRow& r : rows) {
    if (r.exit_code == 2) return 2;
  }
  return 0;
}

std::string SweepCommandResult::RowsTable() const {
  std::string out;
  for (const SweepRow& r : rows) {
    std::string label;
    for (size_t k = 0; k < axes.size(); ++k) label += axes[k].key + "=" + r.values[k] + " ";
    out += Format("%-50s exit %d %s\n", label.c_str(), r.exit_code, r.message.c_str());
  }
  return out;
}

std::string SweepCommandResult::Summary() const {
  if (written.empty()) return std::to_string(rows.size()) + " variants\n";
  if (merged)
    return "results: " + written + " (" + std::to_string(rows.size()) + " variants, merged)\n";
  if (!sharded) return "results: " + written + " (" + std::to_string(rows.size()) + " variants)\n";
  return "results: " + written + " (" + std::to_string(rows.size()) + " of " +
         std::to_string(total) + " variants; join the parts with ftlab sweep --merge " + dir +
         ")\n";
}

SweepCommandResult RunSweepCommand(
    const SweepCommandOptions& o, bool progress,
    const std::function<void(const SweepCommandResult&)>& before_write) {
  if (std::string why; !o.IsValid(&why)) throw ScenarioError(why);
  if (!o.merge_dir.empty()) return MergeParts(o, before_write);
  const Shard shard = o.shard.value_or(Shard{});
  const Scenario base = LoadScenario(o.scenario, o.sets);  // fail early on bad input
  SweepCommandResult r;
  r.axes = o.axes;
  r.scenario = base.name;
  r.total = SweepSize(o.axes);
  r.sharded = o.shard.has_value();
  r.dir = o.out_dir.empty() ? "runs/" + base.name + "_sweep" : o.out_dir;
  const std::string& dir = r.dir;
  const std::string part = dir + "/" + SweepPartName(shard);
  // A whole sweep holds its folder; the shards of one sweep share theirs (each writes its own
  // part).
  std::unique_ptr<FolderLock> lock;
  if (o.write_outputs && !r.sharded) {
    ClaimOutputFolder(dir, {"sweep.csv", "manifest.json"}, "sweep --out");
    lock = std::make_unique<FolderLock>(dir, "ftlab sweep " + o.scenario);
    CheckManifest(dir);
  } else if (o.write_outputs) {
    ClaimOutputFolder(dir, {SweepPartName(shard)}, "sweep --out");
    ClaimOutputFile(part, MadeFile::kSweepPart, "sweep --shard");
  }
  {
    Progress bar("sweep", ShardSize(r.total, shard), stderr, progress && isatty(fileno(stderr)));
    r.rows = RunSweep(o.scenario, o.axes, o.sets, o.jobs, shard, &bar);
    bar.Done();
  }
  if (InterruptRequested()) throw Interrupted("sweep interrupted (no table written)");
  if (!o.write_outputs) return r;
  MakeDirectories(dir);
  r.written = r.sharded ? part : dir + "/sweep.csv";
  if (before_write) before_write(r);
  if (!r.sharded) {
    WriteFileAtomic(r.written, r.Csv());
    UpdateManifest(dir, {"sweep.csv"},
                   {{"kind", "sweep"},
                    {"status", "complete"},
                    {"scenario", base.name},
                    {"scenario_file", o.scenario}});
  } else {
    WriteFileAtomic(part, SweepPartJson(o.scenario, o.axes, o.sets, shard, r.rows));
  }
  return r;
}

}  // namespace ftlab
