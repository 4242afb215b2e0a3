// ftlab command line: thin CLI11 front end over the library. Exit codes: 0 success, 1 an expect:
// bound failed, 2 bad input or usage, 3 simulation diverged.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "scenario/scenario.h"
#include "sim/arm_model.h"
#include "sim/mujoco_errors.h"
#include "sim/runner.h"

namespace {

constexpr int kExitBadInput = 2;

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

std::string BoundText(const ftlab::Bound& b) {
  std::string out;
  if (b.min) out += ">= " + Num(*b.min);
  if (b.max) out += std::string(out.empty() ? "" : ", ") + "<= " + Num(*b.max);
  return out;
}

void PrintSummary(const ftlab::Scenario& s, const ftlab::RunResult& r) {
  std::printf("%s: %.3f s simulated in %ld steps, %.2f s wall (%.0fx realtime)\n", s.name.c_str(),
              r.sim_time_s, r.steps, r.wall_time_s, r.sim_time_s / std::max(r.wall_time_s, 1e-9));
  if (r.status == ftlab::RunResult::Status::kDiverged) {
    std::printf("DIVERGED: %s\n", r.diagnostic.c_str());
    return;
  }
  for (const auto& [name, value] : r.metrics.items()) {
    if (value.is_null()) {
      std::printf("  %-28s null\n", name.c_str());
    } else {
      std::printf("  %-28s %.6g\n", name.c_str(), value.get<double>());
    }
  }
  for (const auto& c : r.checks) {
    const std::string value = c.value ? Num(*c.value) : "null";
    std::printf("  expect %-24s %-14s %-24s %s\n", c.bound.metric.c_str(), value.c_str(),
                BoundText(c.bound).c_str(), c.pass ? "pass" : "FAIL");
  }
}

}  // namespace

int main(int argc, char** argv) {
  ftlab::InstallMujocoHandlers();
  CLI::App app{"ftlab: robot force-torque testbed on MuJoCo"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ftlab 0.1.0");

  std::string scenario_path, out_dir;
  std::vector<std::string> sets;
  auto* run = app.add_subcommand("run", "Simulate a scenario headlessly and write its results");
  run->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  run->add_option("--out", out_dir, "Output folder (default: outputs.dir, runs/<name>)");
  run->add_option("--set", sets, "Override a scenario value: key.path=value (repeatable)");

  std::vector<std::string> validate_paths;
  auto* validate = app.add_subcommand("validate", "Check scenarios (and their models) without running");
  validate->add_option("scenarios", validate_paths, "Scenario YAML files")->required();
  validate->add_option("--set", sets, "Override a scenario value: key.path=value (repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (*run) {
      const ftlab::Scenario s = ftlab::LoadScenario(scenario_path, sets);
      const ftlab::ArmModel arm = ftlab::LoadScenarioModel(s);
      ftlab::RunOptions options;
      options.out_dir = out_dir;
      const ftlab::RunResult r = ftlab::RunScenario(s, arm, options);
      PrintSummary(s, r);
      if (r.status == ftlab::RunResult::Status::kDiverged) {
        std::fprintf(stderr, "ftlab: %s: simulation diverged: %s (no results written)\n",
                     scenario_path.c_str(), r.diagnostic.c_str());
      } else {
        std::printf("results: %s/{timeseries.csv,metrics.json,scenario.yaml}\n", r.out_dir.c_str());
        for (const auto& c : r.checks) {
          if (!c.pass) {
            std::fprintf(stderr, "ftlab: %s: expect %s failed: value %s, bound %s\n",
                         c.bound.where.c_str(), c.bound.metric.c_str(),
                         c.value ? Num(*c.value).c_str() : "null (does not apply)",
                         BoundText(c.bound).c_str());
          }
        }
      }
      return r.ExitCode();
    }
    if (*validate) {
      for (const auto& p : validate_paths) {
        const ftlab::Scenario s = ftlab::LoadScenario(p, sets);
        ftlab::LoadScenarioModel(s);
        std::printf("%s: ok (%s, %zu phases, %zu loads, %zu expect bounds)\n", p.c_str(),
                    s.name.c_str(), s.phases.size(), s.loads.size(), s.expect.size());
      }
      return 0;
    }
  } catch (const ftlab::ScenarioError& e) {
    std::fprintf(stderr, "ftlab: %s\n", e.what());
    return kExitBadInput;
  } catch (const ftlab::ModelError& e) {
    std::fprintf(stderr, "ftlab: %s\n", e.what());
    return kExitBadInput;
  } catch (const ftlab::IoError& e) {
    std::fprintf(stderr, "ftlab: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ftlab: internal error: %s\n", e.what());
    return kExitBadInput;
  }
  return 0;
}
