// `ftlab ik` and ftlab.ik as one library function: options with the CLI's defaults, checked
// once (IsValid), and a typed result with the JSON both print.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ik/ik_solver.h"

namespace ftlab {

/// What to solve: a TCP pose of an MJCF arm.
struct IkCommandOptions {
  std::string model;              ///< MJCF file
  std::string site;               ///< TCP site
  std::vector<double> position;   ///< X, Y, Z in the base frame (m); 3 values
  std::string form;               ///< the orientation's form (rpy, oa, quat, ...)
  std::vector<double> values;     ///< its values (angles in rad unless `degrees`)
  bool degrees = false;           ///< angles of the orientation and of `seed` in degrees
  bool extrinsic = false;         ///< euler-/cardan- sequences about fixed axes
  std::vector<double> seed;       ///< initial joint positions: 6 values, or none
  std::string mode = "analytic";  ///< "analytic" or "jacobian-free" derivatives
  std::string residual;           ///< oa | axis-angle | rpy | rotvec; "" follows the form
  double budget_ms = 50.0;        ///< time budget of the restarts (ms), > 0

  /// True if the options can be solved; else *why (may be null) names the option and the value.
  bool IsValid(std::string* why) const;
};

struct IkCommandResult {
  IkResult result;
  nlohmann::json json;  ///< as `ftlab ik` prints it
  /// One line: converged or not, errors, iterations and time.
  std::string BriefReport() const;
};

/// Loads the model and solves. Throws InputError for invalid options (IsValid's message), a bad
/// model, site or form; a pose the solver does not reach is a result with converged false.
IkCommandResult RunIkCommand(const IkCommandOptions& options);

}  // namespace ftlab
