#include "commands/orient_command.h"

#include <cmath>

#include "common/errors.h"
#include "orientation/orientation_json.h"
#include "orientation/rotation.h"

namespace ftlab {

bool OrientCommandOptions::IsValid(std::string* why) const {
  std::string w;
  for (double x : values) {
    if (!std::isfinite(x)) w = "orient: values has a non-finite value";
  }
  try {
    OrientationForm::Parse(from, extrinsic);
    if (!to.empty()) OrientationForm::Parse(to, extrinsic);
  } catch (const OrientationError& e) {
    if (w.empty()) w = e.what();
  }
  if (why) *why = w;
  return w.empty();
}

nlohmann::json RunOrientCommand(const OrientCommandOptions& o) {
  const OrientationForm f = OrientationForm::Parse(o.from, o.extrinsic);
  if (!o.to.empty()) OrientationForm::Parse(o.to, o.extrinsic);  // check the name
  for (double x : o.values) {
    if (!std::isfinite(x)) throw InputError("orient: values has a non-finite value");
  }
  const Mat3 R = FormToMatrix(f, o.values, o.degrees);
  return OrientationReport(R, o.degrees, o.extrinsic, o.to);
}

}  // namespace ftlab
