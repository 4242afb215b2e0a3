#include "orientation/orientation_json.h"

namespace ftlab {

nlohmann::json OrientationReport(const Mat3& R, bool degrees, bool extrinsic,
                                 const std::string& only) {
  nlohmann::json out;
  out["units"] = degrees ? "deg" : "rad";
  out["sequence_convention"] = extrinsic ? "extrinsic" : "intrinsic";  // euler-/cardan-
  for (const std::string& name : OrientationForm::AllNames()) {
    if (!only.empty() && name != only) continue;
    const OrientationForm f = OrientationForm::Parse(name, extrinsic);
    bool lock = false;
    const std::vector<double> v = MatrixToForm(f, R, degrees, &lock);
    using K = OrientationForm::Kind;
    switch (f.kind) {
      case K::kMatrix:
        out[name] = {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}};
        break;
      case K::kOa:
        out[name] = {{"o", {v[0], v[1], v[2]}},
                     {"a", {v[3], v[4], v[5]}},
                     {"n", {R(0, 0), R(1, 0), R(2, 0)}}};
        break;
      case K::kAxisAngle:
        out[name] = {{"angle", v[0]}, {"axis", {v[1], v[2], v[3]}}};
        break;
      case K::kQuat:
        out[name] = v;
        break;
      default:  // rpy, euler-*, cardan-*
        out[name] = {{"angles", v}, {"gimbal_lock", lock}};
    }
  }
  return out;
}

}  // namespace ftlab
