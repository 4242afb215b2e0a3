// Run variants of a scenario and tabulate their metrics (ftlab sweep), sharded and merged.
#include "app/cli.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands/sweep_command.h"

namespace ftlab::cli {
namespace {

struct SweepCli {
  explicit SweepCli(Shared& s) : sets(s.sets), jobs(s.jobs) {}
  std::vector<std::string>& sets;
  int& jobs;
  std::string sweep_path;
  std::vector<std::string> vary;
  std::string shard_spec, merge_dir, out_dir;

  int Run() {
    ftlab::SweepCommandOptions o;
    o.scenario = sweep_path;
    for (const auto& v : vary) o.axes.push_back(ftlab::ParseSweepAxis(v));
    o.sets = sets;
    o.jobs = jobs;
    if (!shard_spec.empty()) o.shard = ftlab::ParseShard(shard_spec);
    o.merge_dir = merge_dir;
    o.out_dir = out_dir;
    const ftlab::SweepCommandResult r =
        ftlab::RunSweepCommand(o, true, [](const ftlab::SweepCommandResult& done) {
          std::fputs(done.BriefReport().c_str(), stdout);
          CheckStandardStreams();  // before the table replaces the old one
        });
    return r.ExitCode();
  }
};

}  // namespace

Command AddSweepCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<SweepCli>(shared);
  CLI::App* sweep = app.add_subcommand("sweep", "Run variants of a scenario and tabulate their metrics");
  sweep->add_option("scenario", c->sweep_path, "Scenario YAML file (not with --merge)");
  sweep->add_option("--vary", c->vary, "KEY.PATH=V1,V2,... (repeatable: the Cartesian product)");
  sweep->add_option("--shard", c->shard_spec,
                    "K/N: run only the K-th of N disjoint slices and write DIR/part-K-of-N.json");
  sweep->add_option("--merge", c->merge_dir,
                    "Join DIR/part-*-of-N.json into DIR/sweep.csv (no runs)");
  sweep->add_option("--set", shared.sets, "Override a value in every variant: key.path=value");
  sweep->add_option("--out", c->out_dir, "Output folder (default: runs/<name>_sweep)");
  sweep->add_option("--jobs", shared.jobs, "Parallel runs (default: cores)")->check(kJobs);
  AddSetFileOption(sweep, shared);
  return {sweep, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
