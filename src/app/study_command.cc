// Run a study file and publish its results (ftlab study), sharded and merged.
#include "app/cli.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/interrupt.h"
#include "common/progress.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "io/output_path.h"
#include "io/run_folder.h"
#include "schema/yaml_reader.h"
#include "sim/batch.h"
#include "study/study.h"

namespace ftlab::cli {
namespace {

struct StudyCli {
  explicit StudyCli(Shared& s) : jobs(s.jobs) {}
  int& jobs;
  std::string study_path, shard_spec, merge_dir, out_dir;
  bool no_figures = false;

  int Run() {
    if (!merge_dir.empty() && (!shard_spec.empty() || !out_dir.empty())) {
      throw ftlab::ScenarioError("study --merge DIR takes no --shard or --out (it writes into DIR)");
    }
    const ftlab::Study st = ftlab::LoadStudy(study_path);
    const ftlab::Shard shard = shard_spec.empty() ? ftlab::Shard{} : ftlab::ParseShard(shard_spec);
    const std::string dir = !merge_dir.empty() ? merge_dir
                            : out_dir.empty()  ? "runs/" + st.name + "_study"
                                               : out_dir;
    // An unsharded study (or a merge) publishes one result set: its folder is held from now.
    std::unique_ptr<ftlab::RunFolderTransaction> tx;
    if (shard_spec.empty()) {
      tx = std::make_unique<ftlab::RunFolderTransaction>(
          dir, "ftlab study " + study_path,
          std::vector<std::string>{"study.csv", "report.md", "study.json", "study.yaml", "figures",
                                   "manifest.json"});
    } else {
      ftlab::ClaimOutputFolder(dir, {"parts"}, "study --out");
      for (const auto& op : st.operations) {  // each shard's part, before any run
        ftlab::ClaimOutputFile(ftlab::StudyPartsDir(dir, op.name) + "/" + ftlab::SweepPartName(shard),
                               ftlab::MadeFile::kSweepPart, "study --shard");
      }
    }
    ftlab::StudyRows rows;
    if (!merge_dir.empty()) {
      rows = ftlab::MergeStudyParts(st, merge_dir);
    } else {
      long mine = 0;
      for (const auto& op : st.operations) {
        const size_t n = ftlab::SweepSize(op.axes);
        if (n > static_cast<size_t>(shard.k - 1)) mine += static_cast<long>((n - shard.k + shard.n) / shard.n);
      }
      ftlab::Progress progress("study", mine);
      rows = ftlab::RunStudy(st, jobs, shard, &progress);
      progress.Done();
      if (ftlab::InterruptRequested()) throw ftlab::Interrupted("study interrupted (no results written)");
    }
    // A variant that is bad input (a combination no single value shows): no results at all.
    size_t failed = 0;
    for (size_t o = 0; o < rows.size(); ++o) {
      for (const auto& r : rows[o]) {
        if (r.exit_code == 2) {
          throw ftlab::ScenarioError(study_path + ": operation '" + st.operations[o].name +
                                     "', variant " + std::to_string(r.index) + ": " + r.message);
        }
        if (r.exit_code != 0 && !(r.exit_code == 1 && r.message.empty())) ++failed;
      }
    }
    if (!shard_spec.empty()) {
      size_t n = 0;
      for (size_t o = 0; o < rows.size(); ++o) {
        const std::string parts = ftlab::StudyPartsDir(dir, st.operations[o].name);
        ftlab::MakeDirectories(parts);
        const auto& op = st.operations[o];
        ftlab::WriteFileAtomic(parts + "/" + ftlab::SweepPartName(shard),
                               ftlab::SweepPartJson(op.scenario, op.axes, op.sets, shard, rows[o]));
        n += rows[o].size();
      }
      std::printf("results: %s/parts/*/%s (%zu of %zu variants; join the parts with ftlab study %s "
                  "--merge %s)\n", dir.c_str(), ftlab::SweepPartName(shard).c_str(), n,
                  ftlab::StudySize(st), study_path.c_str(), dir.c_str());
      return 0;
    }
    const std::string& staging = tx->staging();
    ftlab::WriteFileAtomic(staging + "/study.csv", ftlab::StudyCsv(st, rows));
    ftlab::WriteFileAtomic(staging + "/report.md", ftlab::StudyReport(st, rows, !no_figures));
    ftlab::WriteFileAtomic(staging + "/study.json", ftlab::StudySpecJson(st).dump(1) + "\n");
    ftlab::WriteFileAtomic(staging + "/study.yaml", ftlab::ReadInputFile(study_path, ftlab::kMiB, "study"));
    if (!no_figures && RunPlotScript("plot_study.py", "FTLAB_STUDY_PLOT_SCRIPT", staging) != 0) {
      throw ftlab::IoError("plotting the study failed: no results published");
    }
    bool all_hold = true;
    for (size_t c = 0; c < st.claims.size(); ++c) {
      const ftlab::ClaimOutcome out = ftlab::JudgeClaim(st, st.claims[c], rows);
      all_hold = all_hold && out.holds();
      std::printf("claim %zu %s: %zu of %zu variants meet every goal (%s)\n", c + 1,
                  out.holds() ? "holds" : "does NOT hold", out.passing, out.variants,
                  st.claims[c].statement.c_str());
    }
    size_t total = 0;
    for (const auto& r : rows) total += r.size();
    std::printf("results: %s/{report.md,study.csv%s} (%zu variants, %zu failed to run)\n", dir.c_str(),
                no_figures ? "" : ",figures/", total, failed);
    CheckStandardStreams();  // the report reached its reader, or nothing is published
    // A merge keeps the parts it joined (they are ftlab's and listed with the results).
    tx->Publish({{"kind", "study"}, {"name", st.name}, {"study_file", study_path},
                 {"status", merge_dir.empty() ? "complete" : "merged"}},
                merge_dir.empty() ? std::vector<std::string>{} : std::vector<std::string>{"parts"});
    return all_hold && failed == 0 ? 0 : 1;
  }
};

}  // namespace

Command AddStudyCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<StudyCli>(shared);
  CLI::App* study = app.add_subcommand(
      "study", "Run a study file: its operations' variants, study.csv, report.md, figures/");
  study->add_option("study", c->study_path, "Study YAML file (studies/*.yaml)")->required();
  study->add_option("--shard", c->shard_spec,
                    "K/N: run only the K-th of N slices of every operation; writes "
                    "DIR/parts/<operation>/part-K-of-N.json");
  study->add_option("--merge", c->merge_dir,
                    "Join DIR/parts/*/part-*-of-N.json into DIR's study.csv, report.md, figures/ "
                    "(no runs)");
  study->add_option("--out", c->out_dir, "Output folder (default: runs/<name>_study)");
  study->add_option("--jobs", shared.jobs, "Parallel runs (default: cores)")->check(kJobs);
  study->add_flag("--no-figures", c->no_figures, "Skip figures/ (no Python needed)");
  return {study, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
