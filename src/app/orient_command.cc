// A rotation in every orientation form (ftlab orient).
#include "app/cli.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands/orient_command.h"

namespace ftlab::cli {
namespace {

struct OrientCli {
  explicit OrientCli(Shared& s) : degrees(s.degrees), extrinsic(s.extrinsic) {}
  bool& degrees;
  bool& extrinsic;
  ftlab::OrientCommandOptions o;  // the options CLI11 fills

  int Run() {
    o.degrees = degrees;
    o.extrinsic = extrinsic;
    std::printf("%s\n", ftlab::RunOrientCommand(o).dump(2).c_str());
    return 0;
  }
};

}  // namespace

Command AddOrientCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<OrientCli>(shared);
  CLI::App* orient = app.add_subcommand("orient", "Print a rotation in every orientation form (JSON)");
  orient->add_option("--from", c->o.from, "Form of VALUES: " + FormNames())->required();
  orient->add_option("--to", c->o.to, "Print only this form");
  orient->add_flag("--deg", shared.degrees, "Angles in degrees (input and output)");
  orient->add_flag("--extrinsic", shared.extrinsic, "euler-/cardan- sequences about fixed axes");
  orient->add_option("values", c->o.values, "The rotation's values in --from form")
      ->required()
      ->check(kFinite);
  return {orient, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
