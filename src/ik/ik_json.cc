#include "ik/ik_json.h"

#include <cmath>

namespace ftlab {

nlohmann::json IkResultJson(const IkResult& r, const ArmModel& arm, const IkOptions& options) {
  nlohmann::json j;
  std::vector<double> q(r.q.data(), r.q.data() + kArmDof), q_deg;
  for (double x : q) q_deg.push_back(x * 180.0 / M_PI);
  std::vector<std::string> active;
  for (int i = 0; i < kArmDof; ++i) {
    if (r.at_lower[i]) active.push_back(arm.joint_names()[i] + ":lower");
    if (r.at_upper[i]) active.push_back(arm.joint_names()[i] + ":upper");
  }
  j["q"] = q;
  j["q_deg"] = q_deg;
  j["converged"] = r.converged;
  j["position_error"] = r.position_error_m;
  j["orientation_error"] = r.orientation_error_rad;
  j["iterations"] = r.iterations;
  j["restarts"] = r.restarts;
  j["time_ms"] = r.time_s * 1e3;
  j["active_limits"] = active;
  j["residual"] = IkResidualFormName(options.form);
  j["mode"] = IkDerivativesName(options.derivatives);
  if (!r.message.empty()) j["message"] = r.message;
  if (!r.note.empty()) j["note"] = r.note;
  return j;
}

}  // namespace ftlab
