// Run a study file and publish its results (ftlab study), sharded and merged.
#include "app/cli.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands/study_command.h"

namespace ftlab::cli {
namespace {

struct StudyCli {
  explicit StudyCli(Shared& s) : jobs(s.jobs) {}
  int& jobs;
  std::string study_path, shard_spec, merge_dir, out_dir;
  bool no_figures = false;

  int Run() {
    ftlab::StudyCommandOptions o;
    o.study = study_path;
    o.jobs = jobs;
    o.merge_dir = merge_dir;
    o.out_dir = out_dir;
    o.figures = !no_figures;
    if (!shard_spec.empty()) o.shard = ftlab::ParseShard(shard_spec);
    return ftlab::RunStudyCommand(o, true, [](const ftlab::StudyCommandResult& r) {
             std::fputs(r.BriefReport().c_str(), stdout);
             if (!r.shard) CheckStandardStreams();  // before the set is published
           }).ExitCode();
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
