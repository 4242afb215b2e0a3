// Force control with motion (the seed's M mode; a force phase's `motion:`): from the touch (or
// the phase's start in contact) the TCP holds its position in the directions normal to the force
// axis, and `start_after` later follows the path there, while the force is regulated along the
// axis. The path is in the force direction's frame, from the TCP at the touch; with `surface:
// sensed` the surface's normal is estimated and the force, the path's tangent and the tool turn
// with it. Record: path_s, path_v, path_cruise, tcp_ref_roll/pitch/yaw; the motion's start ends
// the force step's window. Metrics: motion_* (force error at cruise speed, path and orientation
// errors, time out of contact, friction, the normal's angle).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "control/surface_normal.h"
#include "ops/force_part.h"
#include "plan/path.h"

namespace ftlab::ops {

/// `motion:` as read.
struct MotionSpec : PartSpec {
  std::vector<PathSegment> path;
  double speed = 0.02;          ///< m/s, cruise
  double acceleration = 0.2;    ///< m/s^2
  double start_after = 0.1;     ///< s after the touch
  bool turn_with_path = false;  ///< the orientation turns with the path's tangent about the
                                ///< surface normal (false: held)
  /// `surface: sensed`: the surface may curve; its normal is estimated from the sensed force with
  /// the friction removed (SurfaceNormalEstimator), the force acts along it, and the path's
  /// tangent and the tool's orientation turn with it (false, `plane`: the force axis is fixed).
  bool sensed_surface = false;
  SurfaceNormalOptions normal;  ///< the estimator's `normal_time_constant`
  /// m: `normal_length`, the arclength the estimator's tau at least spans: tau = max(
  /// normal_time_constant, normal_length / speed) (the measured normal's noise grows as 1/speed)
  double normal_length = 0.001;
  /// `force_program`: F_p's magnitude as a program along the path. When the planned arclength
  /// reaches `at` (the motion has started), the magnitude ramps (quintic) from its value then to
  /// `magnitude` over `ramp_time`; entries in increasing `at`, within the path's length.
  struct ProgramStep {
    double at = 0.0;         ///< m of arclength
    double magnitude = 0.0;  ///< N, > 0
    double ramp_time = 0.0;  ///< s (default: force.ramp_time)
  };
  std::vector<ProgramStep> force_program;
};

/// The part (ops/registry.cc lists it).
const ForcePart& MotionPart();

/// The motion's program over one phase.
class MotionProgram : public PartProgram {
 public:
  explicit MotionProgram(const MotionSpec& spec) : spec_(spec) {}
  void Start(const ForceStart& start) override;
  void Finish(ForceStep* step) override;

 private:
  void Plan(const LawInput& in);
  void ForceProgram(const PathSample& ps, bool moving, ForceStep* step);
  void FollowSensedSurface(const PathSample& ps, bool moving, ForceStep* step);

  MotionSpec spec_;
  ForceStart start_;
  // The path from the TCP at the touch, in B; the motion directions are normal to dir_F.
  std::unique_ptr<PathProgram> path_;
  // A sensed surface: the normal's estimate, and the planned position advanced along the path's
  // tangent turned with it (the path is planned in the plane tangent at the touch).
  SurfaceNormalEstimator normal_;
  Vec3 p_sensed_ = Vec3::Zero(), line_dir_ = Vec3::UnitX();
  double sigma_sensed_ = 0.0;
  // The force program along the path: the next step's index, and the running step's start.
  size_t next_step_ = 0;
  long k_step_ = 0, step_samples_ = 0;
  double F_step_from_ = 0.0;
};

struct MotionMetrics {
  std::optional<double> force_error_rms_pct, force_error_max_pct;  ///< at cruise speed
  /// The same on the ground truth (along the force axis) and along the contact's normal.
  std::optional<double> contact_force_error_rms_pct, contact_force_error_max_pct;
  std::optional<double> contact_normal_force_error_rms_pct, contact_normal_force_error_max_pct;
  std::optional<double> path_error_max_m, path_error_rms_m;        ///< while moving
  std::optional<double> orientation_error_max_rad;                 ///< while moving
  std::optional<double> contact_lost_s;                            ///< while moving
  std::optional<double> friction_force_mean_N, friction_ratio;     ///< at cruise speed
  std::optional<double> normal_angle_max_rad;                      ///< while moving in contact
};

class MotionAccumulator : public PartAccumulator {
 public:
  /// n_samples: the run's samples (the storage is sized once from them).
  explicit MotionAccumulator(long n_samples) : n_samples_(n_samples) {}
  void Add(const Sample& s, const double* record, double ts) override;
  void Put(nlohmann::json* out) const override;
  MotionMetrics Result() const;

 private:
  long n_samples_;
  double ts_ = 1e-3;
  long cruise_ = 0;
  // A force error relative to |F_p| over the cruise samples: its RMS and max, in %.
  struct RelError {
    double sq = 0, max = 0;
    void Add(double e, double F) {
      sq += e * e / (F * F);
      max = std::max(max, std::abs(e) / F);
    }
    double RmsPct(long n) const { return 100 * std::sqrt(sq / n); }
    double MaxPct() const { return 100 * max; }
  };
  RelError f_err_, truth_err_, normal_err_;  // F_r and F_true along the axis; F_n along the normal
  double ft_sum_ = 0, fn_sum_ = 0;
  double orient_max_ = 0;
  long lost_ = 0;  // moving samples out of contact
  bool moved_ = false, normal_seen_ = false;
  double normal_max_ = 0;
  // Moving samples: TCP and planned positions, and the force axis (unit) whose normal plane is
  // the surface's there.
  std::vector<Vec3> tcp_, ref_, axis_;
};

}  // namespace ftlab::ops
