// The contact surface's outward normal, estimated from the force the tool exerts while it slides
// (pure math; no MuJoCo). Sliding friction acts along the slip velocity, which is tangent to the
// surface, so the sensed force without its component along the tool's velocity is the normal
// force alone: F = -N n + f v/|v| gives F - (F.v) v/|v|^2 = -N n exactly, for any friction f.
//
// 1. F and v pass through the same first-order low-pass (time constant tau/5) before the
//    friction is removed: the contact's vibration (a normal velocity, forces a sample apart from
//    the velocity) would otherwise tilt the measurement at low speed. A friction proportional to
//    the slip velocity (MuJoCo's soft friction below the cone) stays exactly along the filtered
//    velocity. The velocity is not projected on the estimate's tangent plane: that would make a
//    tilt towards the motion unobservable (the projection confirms whatever the estimate is).
// 2. A second-order tracker (critically damped, natural frequency 1/tau) follows the measured
//    normal with its curvature c = dn/dsigma as the second state, predicting n + c |v| dt: on a
//    surface of constant curvature it has no lag whatever the speed, and its output is advanced
//    by the pre-filter's lag (about tau/5). The force axis and the tool turn with the estimate,
//    and the tool's angular acceleration shows in the sensed force (m a of the tool's mass beyond
//    the quasi-static compensation), which closes a loop through the estimate: tau keeps that
//    loop slow (docs/guide/motion.md: tau <= 0.05 s diverges on the dome at 2 cm/s).
// While the tool sticks or is slow the friction may point anywhere in the tangent plane (static
// friction hides the normal), so the estimate then holds.
#pragma once

#include "common/types.h"

namespace ftlab {

struct SurfaceNormalOptions {
  double time_constant = 0.1;  ///< s: tau, the tracker's 1/natural frequency (pre-filter tau/5)
  double min_speed = 0.002;    ///< m/s: below it (filtered) the tool may stick; the estimate holds
  double min_force = 1.0;      ///< N: the normal force below which the estimate holds
  /// Unit normal of the section plane the estimate is kept in (zero: none). A line on a curved
  /// surface is followed in the plane of its direction and the touch's normal; the normal's tilt
  /// across that plane is left out, since it closes a loop through the across-path friction and
  /// the tool's sway (an across-path oscillation at ~10 Hz that grows, on the dome at 2 cm/s).
  Vec3 plane = Vec3::Zero();
};

/// The unit outward normal -u/|u|, u = F - (F.v) v/|v|^2 (F: the force the tool exerts on the
/// surface; v: the tool's velocity, non-zero); non-finite when u = 0.
Vec3 NormalFromSlidingForce(const Vec3& F, const Vec3& v);

class SurfaceNormalEstimator {
 public:
  SurfaceNormalEstimator() = default;
  /// n0: the first estimate (unit; the approach direction's opposite).
  SurfaceNormalEstimator(const Vec3& n0, const SurfaceNormalOptions& options);
  /// One sample (dt s) of F and v (same frame); returns the estimate. moving = false: the
  /// tool is not meant to slide (its program stands still), so the estimate holds whatever the
  /// measured speed (a tool that sticks and sways has a velocity its friction does not follow).
  const Vec3& Update(const Vec3& F, const Vec3& v, double dt, bool moving = true);
  const Vec3& normal() const { return out_; }
  const Vec3& curvature() const { return c_; }  ///< 1/m: dn/dsigma, tangent to the surface
  bool updated() const { return updated_; }     ///< the last Update measured (did not hold)

 private:
  SurfaceNormalOptions o_;
  Vec3 n_ = Vec3::UnitZ(), out_ = Vec3::UnitZ(), c_ = Vec3::Zero();
  Vec3 F_ = Vec3::Zero(), v_ = Vec3::Zero();  // pre-filtered
  bool started_ = false, updated_ = false;
};

}  // namespace ftlab
