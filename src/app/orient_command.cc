// A rotation in every orientation form (ftlab orient).
#include "app/cli.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/types.h"
#include "orientation/orientation_json.h"
#include "orientation/rotation.h"

namespace ftlab::cli {
namespace {

struct OrientCli {
  explicit OrientCli(Shared& s) : degrees(s.degrees), extrinsic(s.extrinsic) {}
  bool& degrees;
  bool& extrinsic;
  std::string from_form, to_form;
  std::vector<double> orient_values;

  int Run() {
    const ftlab::OrientationForm f = ftlab::OrientationForm::Parse(from_form, extrinsic);
    if (!to_form.empty()) ftlab::OrientationForm::Parse(to_form, extrinsic);  // check the name
    const ftlab::Mat3 R = ftlab::FormToMatrix(f, orient_values, degrees);
    std::printf("%s\n", ftlab::OrientationReport(R, degrees, extrinsic, to_form).dump(2).c_str());
    return 0;
  }
};

}  // namespace

Command AddOrientCommand(CLI::App& app, Shared& shared) {
  auto c = std::make_shared<OrientCli>(shared);
  CLI::App* orient = app.add_subcommand("orient", "Print a rotation in every orientation form (JSON)");
  orient->add_option("--from", c->from_form, "Form of VALUES: " + FormNames())->required();
  orient->add_option("--to", c->to_form, "Print only this form");
  orient->add_flag("--deg", shared.degrees, "Angles in degrees (input and output)");
  orient->add_flag("--extrinsic", shared.extrinsic, "euler-/cardan- sequences about fixed axes");
  orient->add_option("values", c->orient_values, "The rotation's values in --from form")
      ->required()
      ->check(kFinite);
  return {orient, [c] { return c->Run(); }};
}

}  // namespace ftlab::cli
