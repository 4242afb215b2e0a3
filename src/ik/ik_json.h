// JSON form of an IK result (for `ftlab ik` and reports).
#pragma once

#include <nlohmann/json.hpp>

#include "ik/ik_solver.h"

namespace ftlab {

/// {"q": [6], "q_deg": [6], "converged", "position_error", "orientation_error", "iterations",
/// "restarts", "time_ms", "active_limits": [names], "residual", "mode", "message"?, "note"?}.
/// Errors in m and rad.
nlohmann::json IkResultJson(const IkResult& r, const ArmModel& arm, const IkOptions& options);

}  // namespace ftlab
