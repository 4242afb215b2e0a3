// Metrics of force control with motion (a force phase's `motion:`), in the style of
// docs/metrics.md (listed in docs/reference/metrics.md): the force along its axis at cruise speed,
// the path error in the surface, the orientation error, time out of contact and the friction.
// Pure math: it reads the samples' records.
#pragma once

#include <optional>
#include <vector>

#include "common/sample.h"

namespace ftlab {

struct MotionMetrics {
  std::optional<double> force_error_rms_pct, force_error_max_pct;  ///< at cruise speed
  std::optional<double> path_error_max_m, path_error_rms_m;        ///< while moving
  std::optional<double> orientation_error_max_rad;                 ///< while moving
  std::optional<double> contact_lost_s;        ///< while moving
  std::optional<double> friction_force_mean_N, friction_ratio;  ///< at cruise speed
  std::optional<double> normal_angle_max_rad;  ///< while moving in contact
};

class MotionAccumulator {
 public:
  /// Samples of a force phase with motion (finite path_sigma); ts: the controller period;
  /// samples_left: the run's samples from this one on (the storage is sized once from it).
  void Add(const Sample& s, double ts, long samples_left);
  MotionMetrics Result() const;

 private:
  double ts_ = 1e-3;
  long cruise_ = 0;
  double f_err_sq_ = 0, f_err_max_ = 0, ft_sum_ = 0, fn_sum_ = 0;
  double orient_max_ = 0;
  long lost_ = 0;  // moving samples out of contact
  bool moved_ = false, normal_seen_ = false;
  double normal_max_ = 0;
  // Moving samples: TCP and planned positions, and the force axis (unit) whose normal plane is
  // the surface's there.
  std::vector<Vec3> tcp_, ref_, axis_;
};

}  // namespace ftlab
