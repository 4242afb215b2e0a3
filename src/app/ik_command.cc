// Inverse kinematics of a TCP pose (ftlab ik).
#include "app/cli.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands/ik_command.h"

namespace ftlab::cli {
namespace {

struct IkCli {
  explicit IkCli(Shared& s) : degrees(s.degrees), extrinsic(s.extrinsic) {}
  bool& degrees;
  bool& extrinsic;
  std::string ik_model, ik_site, ik_mode = "analytic", ik_residual;
  std::vector<double> ik_pos, ik_seed;
  std::vector<std::string> ik_orient;
  double ik_budget_ms = 50.0;

  int Run() {
    ftlab::IkCommandOptions o;
    o.model = ik_model;
    o.site = ik_site;
    o.position = ik_pos;
    o.form = ik_orient[0];
    for (size_t i = 1; i < ik_orient.size(); ++i) o.values.push_back(ParseNumber(ik_orient[i]));
    o.degrees = degrees;
    o.extrinsic = extrinsic;
    o.seed = ik_seed;
    o.mode = ik_mode;
    o.residual = ik_residual;
    o.budget_ms = ik_budget_ms;
    const ftlab::IkCommandResult r = ftlab::RunIkCommand(o);
    std::printf("%s\n", r.json.dump(2).c_str());
    std::fflush(stdout);
    if (!r.result.converged) std::fprintf(stderr, "ftlab: ik: %s\n", r.result.message.c_str());
    return r.result.converged ? 0 : 1;
  }
};

}  // namespace

Command AddIkCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<IkCli>(shared);
  CLI::App* ik = app.add_subcommand("ik", "Solve inverse kinematics for a TCP pose (JSON)");
  ik->add_option("--model", c->ik_model, "MJCF file")->required();
  ik->add_option("--site", c->ik_site, "TCP site name")->required();
  ik->add_option("--pos", c->ik_pos, "Target position X Y Z in the base frame (m)")
      ->expected(3)->required()
      ->check(kFinite);
  ik->add_option("--orient", c->ik_orient, "FORM VALUES...: target orientation (" + FormNames() + ")")
      ->expected(2, 10)->required()->allow_extra_args(false)->type_name("FORM V1 [V2..V9]");
  ik->add_flag("--deg", shared.degrees, "Angles (orientation and --seed) in degrees");
  ik->add_flag("--extrinsic", shared.extrinsic, "euler-/cardan- sequences about fixed axes");
  ik->add_option("--seed", c->ik_seed, "Initial joint positions q1..q6")->expected(6)->check(kFinite);
  ik->add_option("--mode", c->ik_mode, "jacobian-free | analytic")
      ->check(CLI::IsMember({"jacobian-free", "analytic"}));
  ik->add_option("--residual", c->ik_residual,
                 "oa | axis-angle | rpy | rotvec (default: follows the --orient form)")
      ->check(CLI::IsMember({"oa", "axis-angle", "rpy", "rotvec"}));
  ik->add_option("--budget-ms", c->ik_budget_ms, "Time budget for restarts (ms)")
      ->check(kPositive);
  return {ik, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
