#include "commands/study_command.h"

#include <unistd.h>

#include <cstdio>
#include <memory>

#include "commands/plot_script.h"
#include "commands/text.h"
#include "common/errors.h"
#include "common/interrupt.h"
#include "common/progress.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "io/output_path.h"
#include "io/run_folder.h"

namespace ftlab {
namespace {

// The variants shard K of N runs of every operation.
long ShardVariants(const Study& st, const Shard& shard) {
  long mine = 0;
  for (const auto& op : st.operations) {
    mine += ShardSize(SweepSize(op.axes), shard);
  }
  return mine;
}

// A variant that is bad input (a combination no single value shows) stops the study: no
// results at all. Else the number of variants that failed to run.
size_t CountFailed(const std::string& file, const Study& st, const StudyRows& rows) {
  size_t failed = 0;
  for (size_t o = 0; o < rows.size(); ++o) {
    for (const auto& r : rows[o]) {
      if (r.exit_code == 2) {
        throw ScenarioError(file + ": operation '" + st.operations[o].name + "', variant " +
                            std::to_string(r.index) + ": " + r.message);
      }
      if (r.exit_code != 0 && !(r.exit_code == 1 && r.message.empty())) ++failed;
    }
  }
  return failed;
}

// Each operation's rows of this shard into DIR/parts/<operation>/part-K-of-N.json.
void WriteParts(const Study& st, const StudyRows& rows, const std::string& dir,
                const Shard& shard) {
  for (size_t o = 0; o < rows.size(); ++o) {
    const std::string parts = StudyPartsDir(dir, st.operations[o].name);
    MakeDirectories(parts);
    const auto& op = st.operations[o];
    WriteFileAtomic(parts + "/" + SweepPartName(shard),
                    SweepPartJson(op.scenario, op.axes, op.sets, shard, rows[o]));
  }
}

}  // namespace

bool StudyCommandOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (study.empty()) return fail("study: a study file is required");
  if (!merge_dir.empty() && (shard || !out_dir.empty())) {
    return fail("study --merge DIR takes no --shard or --out (it writes into DIR)");
  }
  if (jobs < 1) return fail("study: jobs " + std::to_string(jobs) + ": expected at least 1");
  if (shard && !ShardProblem(*shard).empty()) return fail(ShardProblem(*shard));
  return true;
}

int StudyCommandResult::ExitCode() const {
  if (shard) return 0;
  bool all_hold = true;
  for (const ClaimOutcome& o : outcomes) all_hold = all_hold && o.holds();
  return all_hold && failed == 0 ? 0 : 1;
}

std::string StudyCommandResult::BriefReport() const {
  if (shard) {
    return Format("results: %s/parts/*/%s (%zu of %zu variants; join the parts with ftlab study %s "
                  "--merge %s)\n",
                  dir.c_str(), SweepPartName(*shard).c_str(), variants, total, study.c_str(),
                  dir.c_str());
  }
  std::string out;
  for (size_t c = 0; c < outcomes.size(); ++c) {
    out += Format("claim %zu %s: %zu of %zu variants meet every goal (%s)\n", c + 1,
                  outcomes[c].holds() ? "holds" : "does NOT hold", outcomes[c].passing,
                  outcomes[c].variants, claims[c].c_str());
  }
  return out + Format("results: %s/{report.md,study.csv%s} (%zu variants, %zu failed to run)\n",
                      dir.c_str(), figures ? ",figures/" : "", variants, failed);
}

StudyCommandResult RunStudyCommand(
    const StudyCommandOptions& o, bool progress,
    const std::function<void(const StudyCommandResult&)>& before_publish) {
  if (std::string why; !o.IsValid(&why)) throw ScenarioError(why);
  const Study st = LoadStudy(o.study);
  const Shard shard = o.shard.value_or(Shard{});
  StudyCommandResult r;
  r.study = o.study;
  r.name = st.name;
  r.dir = !o.merge_dir.empty() ? o.merge_dir
          : o.out_dir.empty()  ? "runs/" + st.name + "_study"
                               : o.out_dir;
  r.total = StudySize(st);
  r.figures = o.figures;
  r.shard = o.shard;
  // A whole study (or a merge) publishes one result set: its folder is held from now.
  std::unique_ptr<RunFolderTransaction> tx;
  if (!o.shard) {
    tx = std::make_unique<RunFolderTransaction>(
        r.dir, "ftlab study " + o.study,
        std::vector<std::string>{"study.csv", "report.md", "study.json", "study.yaml", "figures",
                                 "manifest.json"});
  } else {
    ClaimOutputFolder(r.dir, {"parts"}, "study --out");
    for (const auto& op : st.operations) {  // each shard's part, before any run
      ClaimOutputFile(StudyPartsDir(r.dir, op.name) + "/" + SweepPartName(shard),
                      MadeFile::kSweepPart, "study --shard");
    }
  }
  StudyRows rows;
  if (!o.merge_dir.empty()) {
    rows = MergeStudyParts(st, o.merge_dir);
  } else {
    Progress bar("study", ShardVariants(st, shard), stderr, progress && isatty(fileno(stderr)));
    rows = RunStudy(st, o.jobs, shard, &bar);
    bar.Done();
    if (InterruptRequested()) throw Interrupted("study interrupted (no results written)");
  }
  r.failed = CountFailed(o.study, st, rows);
  for (const auto& op_rows : rows) r.variants += op_rows.size();
  if (o.shard) {
    WriteParts(st, rows, r.dir, shard);
    if (before_publish) before_publish(r);
    return r;
  }
  const std::string& staging = tx->staging();
  WriteFileAtomic(staging + "/study.csv", StudyCsv(st, rows));
  WriteFileAtomic(staging + "/report.md", StudyReport(st, rows, o.figures));
  WriteFileAtomic(staging + "/study.json", StudySpecJson(st).dump(1) + "\n");
  WriteFileAtomic(staging + "/study.yaml", ReadInputFile(o.study, kMiB, "study"));
  if (o.figures && RunPlotScript("plot_study.py", "FTLAB_STUDY_PLOT_SCRIPT", staging) != 0) {
    throw IoError("plotting the study failed: no results published");
  }
  for (const StudyClaim& c : st.claims) {
    r.claims.push_back(c.statement);
    r.outcomes.push_back(JudgeClaim(st, c, rows));
  }
  if (before_publish) before_publish(r);  // the report reached its reader, or nothing is published
  // A merge keeps the parts it joined (they are ftlab's and listed with the results).
  tx->Publish({{"kind", "study"},
               {"name", st.name},
               {"study_file", o.study},
               {"status", o.merge_dir.empty() ? "complete" : "merged"}},
              o.merge_dir.empty() ? std::vector<std::string>{} : std::vector<std::string>{"parts"});
  return r;
}

}  // namespace ftlab
