// Check scenarios and their models without running (ftlab validate).
#include "app/cli.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "scenario/run_plan.h"
#include "scenario/scenario.h"

namespace ftlab::cli {
namespace {

struct ValidateCli {
  explicit ValidateCli(Shared& s) : sets(s.sets) {}
  std::vector<std::string>& sets;
  std::vector<std::string> validate_paths;

  int Run() {
    for (const auto& p : validate_paths) {
      ftlab::Scenario s = ftlab::LoadScenario(p, sets);
      ftlab::PlanScenario(s);
      std::printf("%s: ok (%s, %zu phases, %zu loads, %zu expect bounds)\n", p.c_str(),
                  s.name.c_str(), s.phases.size(), s.loads.size(), s.expect.size());
    }
    return 0;
  }
};

}  // namespace

Command AddValidateCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<ValidateCli>(shared);
  CLI::App* validate = app.add_subcommand("validate", "Check scenarios (and their models) without running");
  validate->add_option("scenarios", c->validate_paths, "Scenario YAML files")->required();
  validate->add_option("--set", shared.sets, "Override a scenario value: key.path=value (repeatable)");
  AddSetFileOption(validate, shared);
  return {validate, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
