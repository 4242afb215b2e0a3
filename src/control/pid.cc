#include "control/pid.h"

#include <algorithm>
#include <cmath>

namespace ftlab {

bool PidGains::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!std::isfinite(kp) || !std::isfinite(ki) || !std::isfinite(kd)) return fail("gains must be finite");
  if (kp < 0 || ki < 0 || kd < 0) return fail("gains must be >= 0");
  if (!(tf >= 0)) return fail("tf must be >= 0");
  if (!(ts > 0)) return fail("ts must be > 0");
  if (!(u_min < u_max)) return fail("u_min must be < u_max");
  return true;
}

double DiscretePid::Update(double r, double y, double ff) {
  const double e = r - y;
  const double x = g_.derivative_on_measurement ? y : -e;
  if (has_prev_) {
    derivative_ = (g_.tf * derivative_ - g_.kd * (x - prev_x_)) / (g_.tf + g_.ts);
  }
  prev_x_ = x;
  has_prev_ = true;
  const double candidate = integral_ + g_.ki * g_.ts * e;
  const double u_free = g_.kp * e + candidate + derivative_ + ff;
  const bool pushes_out = (u_free > g_.u_max && e > 0) || (u_free < g_.u_min && e < 0);
  if (!pushes_out) integral_ = candidate;
  const double u = g_.kp * e + integral_ + derivative_ + ff;
  saturated_ = u > g_.u_max || u < g_.u_min;
  return std::clamp(u, g_.u_min, g_.u_max);
}

}  // namespace ftlab
