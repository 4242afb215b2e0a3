// Run variants of a scenario and tabulate their metrics (ftlab sweep), sharded and merged.
#include "app/cli.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/interrupt.h"
#include "common/progress.h"
#include "io/atomic_file.h"
#include "io/output_path.h"
#include "io/run_folder.h"
#include "scenario/scenario.h"
#include "schema/yaml_reader.h"
#include "sim/batch.h"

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
    auto print_rows = [](const std::vector<ftlab::SweepAxis>& axes,
                         const std::vector<ftlab::SweepRow>& rows) {
      int worst = 0;
      for (const auto& r : rows) {
        std::string label;
        for (size_t k = 0; k < axes.size(); ++k) label += axes[k].key + "=" + r.values[k] + " ";
        std::printf("%-50s exit %d %s\n", label.c_str(), r.exit_code, r.message.c_str());
        worst = std::max(worst, r.exit_code == 2 ? 2 : 0);
      }
      return worst;
    };
    if (!merge_dir.empty()) {
      if (!sweep_path.empty() || !vary.empty() || !shard_spec.empty()) {
        throw ftlab::ScenarioError("sweep --merge DIR takes no scenario, --vary or --shard");
      }
      ftlab::ClaimOutputFolder(merge_dir, {"sweep.csv", "manifest.json"}, "sweep --merge");
      const ftlab::FolderLock lock(merge_dir, "ftlab sweep --merge");
      ftlab::CheckManifest(merge_dir);
      const ftlab::SweepTable t = ftlab::MergeSweepParts(merge_dir);
      const int worst = print_rows(t.axes, t.rows);
      std::printf("results: %s/sweep.csv (%zu variants, merged)\n", merge_dir.c_str(), t.rows.size());
      CheckStandardStreams();
      ftlab::WriteFileAtomic(merge_dir + "/sweep.csv", ftlab::SweepCsv(t.axes, t.rows));
      ftlab::UpdateManifest(merge_dir, {"sweep.csv"},
                            {{"kind", "sweep"}, {"status", "merged"}, {"scenario", t.scenario}});
      return worst;
    }
    if (sweep_path.empty()) throw ftlab::ScenarioError("sweep: a scenario file is required (or --merge DIR)");
    if (vary.empty()) throw ftlab::ScenarioError("sweep: at least one --vary KEY=V1,V2,... is required");
    std::vector<ftlab::SweepAxis> axes;
    for (const auto& v : vary) axes.push_back(ftlab::ParseSweepAxis(v));
    const ftlab::Shard shard = shard_spec.empty() ? ftlab::Shard{} : ftlab::ParseShard(shard_spec);
    const ftlab::Scenario base = ftlab::LoadScenario(sweep_path, sets);  // fail early on bad input
    const std::string dir = out_dir.empty() ? "runs/" + base.name + "_sweep" : out_dir;
    const size_t total = ftlab::SweepSize(axes);
    const long mine = static_cast<long>(
        total > static_cast<size_t>(shard.k - 1) ? (total - shard.k + shard.n) / shard.n : 0);
    // An unsharded sweep holds its folder; the shards of one sweep share theirs (each writes
    // its own part).
    std::unique_ptr<ftlab::FolderLock> lock;
    const std::string part = dir + "/" + ftlab::SweepPartName(shard);
    if (shard_spec.empty()) {
      ftlab::ClaimOutputFolder(dir, {"sweep.csv", "manifest.json"}, "sweep --out");
      lock = std::make_unique<ftlab::FolderLock>(dir, "ftlab sweep " + sweep_path);
      ftlab::CheckManifest(dir);
    } else {
      ftlab::ClaimOutputFolder(dir, {ftlab::SweepPartName(shard)}, "sweep --out");
      ftlab::ClaimOutputFile(part, ftlab::MadeFile::kSweepPart, "sweep --shard");
    }
    ftlab::Progress progress("sweep", mine);
    const auto rows = ftlab::RunSweep(sweep_path, axes, sets, jobs, shard, &progress);
    progress.Done();
    if (ftlab::InterruptRequested()) throw ftlab::Interrupted("sweep interrupted (no table written)");
    ftlab::MakeDirectories(dir);
    const int worst = print_rows(axes, rows);
    if (shard_spec.empty()) {
      std::printf("results: %s/sweep.csv (%zu variants)\n", dir.c_str(), rows.size());
      CheckStandardStreams();
      ftlab::WriteFileAtomic(dir + "/sweep.csv", ftlab::SweepCsv(axes, rows));
      ftlab::UpdateManifest(dir, {"sweep.csv"},
                            {{"kind", "sweep"}, {"status", "complete"}, {"scenario", base.name},
                             {"scenario_file", sweep_path}});
    } else {
      std::printf("results: %s (%zu of %zu variants; join the parts with ftlab sweep --merge %s)\n",
                  part.c_str(), rows.size(), total, dir.c_str());
      CheckStandardStreams();
      ftlab::WriteFileAtomic(part, ftlab::SweepPartJson(sweep_path, axes, sets, shard, rows));
    }
    return worst;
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
