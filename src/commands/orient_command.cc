#include "commands/orient_command.h"

#include <cmath>

#include "common/errors.h"
#include "orientation/orientation_json.h"
#include "orientation/rotation.h"

namespace ftlab {

bool OrientCommandOptions::IsValid(std::string* why) const {
  std::string w;
  try {  // the forms' names first, as the CLI has always checked them
    OrientationForm::Parse(from, extrinsic);
    if (!to.empty()) OrientationForm::Parse(to, extrinsic);
  } catch (const OrientationError& e) {
    w = e.what();
  }
  for (double x : values) {
    if (w.empty() && !std::isfinite(x)) w = "orient: values has a non-finite value";
  }
  if (why) *why = w;
  return w.empty();
}

nlohmann::json RunOrientCommand(const OrientCommandOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  const Mat3 R = FormToMatrix(OrientationForm::Parse(o.from, o.extrinsic), o.values, o.degrees);
  return OrientationReport(R, o.degrees, o.extrinsic, o.to);
}

}  // namespace ftlab
