// `ftlab orient` and ftlab.orient as one library function: a rotation in every form.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ftlab {

struct OrientCommandOptions {
  std::string from;            ///< the form of `values` (rpy, oa, quat, euler-zyz, ...)
  std::vector<double> values;  ///< the rotation's values
  bool degrees = false;        ///< angles in degrees, given and printed
  bool extrinsic = false;      ///< euler-/cardan- sequences about fixed axes
  std::string to;              ///< print only this form ("" = every form)

  /// True if the options name forms and finite values; else *why (may be null) says which.
  bool IsValid(std::string* why) const;
};

/// The rotation in every form (or in `to`), as `ftlab orient` prints it. Throws InputError (an
/// OrientationError) for an unknown form or values that are no rotation.
nlohmann::json RunOrientCommand(const OrientCommandOptions& options);

}  // namespace ftlab
