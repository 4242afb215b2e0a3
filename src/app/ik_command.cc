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
  ftlab::IkCommandOptions o;        // the options CLI11 fills (all but the orientation's)
  std::vector<std::string> orient;  // --orient FORM VALUES...: the form, then numbers

  int Run() {
    o.form = orient[0];
    for (size_t i = 1; i < orient.size(); ++i) o.values.push_back(ParseNumber(orient[i]));
    o.degrees = degrees;
    o.extrinsic = extrinsic;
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
  ik->add_option("--model", c->o.model, "MJCF file")->required();
  ik->add_option("--site", c->o.site, "TCP site name")->required();
  ik->add_option("--pos", c->o.position, "Target position X Y Z in the base frame (m)")
      ->expected(3)->required()
      ->check(kFinite);
  ik->add_option("--orient", c->orient, "FORM VALUES...: target orientation (" + FormNames() + ")")
      ->expected(2, 10)->required()->allow_extra_args(false)->type_name("FORM V1 [V2..V9]");
  ik->add_flag("--deg", shared.degrees, "Angles (orientation and --seed) in degrees");
  ik->add_flag("--extrinsic", shared.extrinsic, "euler-/cardan- sequences about fixed axes");
  ik->add_option("--seed", c->o.seed, "Initial joint positions q1..q6")->expected(6)->check(kFinite);
  ik->add_option("--mode", c->o.mode, "jacobian-free | analytic")
      ->check(CLI::IsMember({"jacobian-free", "analytic"}));
  ik->add_option("--residual", c->o.residual,
                 "oa | axis-angle | rpy | rotvec (default: follows the --orient form)")
      ->check(CLI::IsMember({"oa", "axis-angle", "rpy", "rotvec"}));
  ik->add_option("--budget-ms", c->o.budget_ms, "Time budget for restarts (ms)")
      ->check(kPositive);
  return {ik, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
