// JSON description of a rotation in every orientation form (for `ftlab orient`).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "orientation/rotation.h"

namespace ftlab {

/// {"matrix": [[..],[..],[..]], "quat": [w,x,y,z], "oa": {"o","a","n"}, "axis-angle": {"angle",
/// "axis"}, "rpy": [...], "euler-zyz": {"angles": [...], "gimbal_lock": bool}, ..., "units": ...,
/// "convention": "intrinsic"|"extrinsic"}. Only form `only` if it is not empty.
nlohmann::json OrientationReport(const Mat3& R, bool degrees, bool extrinsic,
                                 const std::string& only = "");

}  // namespace ftlab
