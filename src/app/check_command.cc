// Run scenarios and check their bounds and baselines (ftlab check), with a JUnit report: the
// options bound into CheckCommandOptions (src/commands/check_command.h), the tables printed.
#include "commands/check_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/cli.h"

namespace ftlab::cli {
namespace {

struct CheckCli {
  explicit CheckCli(Shared& s) : shared(s) {}
  Shared& shared;
  CheckCommandOptions options;

  int Run() {
    options.sets = shared.sets;
    options.jobs = shared.jobs;
    // Without arguments: scenarios/ here, else the shipped scenarios of this build's source.
    if (options.paths.empty() && !std::filesystem::is_directory(options.default_dir)) {
      options.default_dir = std::string(FTLAB_SOURCE_DIR) + "/scenarios";
      if (!std::filesystem::is_directory(options.default_dir)) {
        std::fprintf(stderr,
                     "ftlab: check: no scenarios/ folder here and none at %s; pass "
                     "scenario files or folders: ftlab check SCENARIO|DIR...\n",
                     options.default_dir.c_str());
        return kExitBadInput;
      }
    }
    CheckCommandResult r = RunCheckCommand(options);
    std::fputs(r.ChecksTable().c_str(), stdout);
    CompareCheckBaselines(options, &r);  // after the table: a bad baseline stops here
    std::fputs((r.BaselineReport() + r.Summary()).c_str(), stdout);
    if (!options.junit_path.empty()) {
      CheckStandardStreams();
      WriteCheckJunit(options, r);
    }
    return r.ExitCode();
  }
};

}  // namespace

Command AddCheckCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<CheckCli>(shared);
  CheckCommandOptions& o = c->options;
  CLI::App* check =
      app.add_subcommand("check", "Run scenarios and check their expect: bounds (regression)");
  check->add_option("scenarios", o.paths, "Scenario files or folders (default: scenarios/)");
  check->add_option("--set", shared.sets, "Override a value in every scenario: key.path=value");
  check->add_option("--jobs", shared.jobs, "Parallel runs (default: cores)")->check(kJobs);
  check->add_option("--baseline", o.baseline_dir,
                    "Also compare every metric with DIR/<scenario>.json (per-metric tolerances)");
  check->add_flag("--update-baseline", o.update_baseline,
                  "Rewrite the --baseline files from this run (keeping their tolerances)");
  check->add_option("--junit", o.junit_path, "Write a JUnit XML report to FILE");
  AddSetFileOption(check, shared);
  return {check, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
