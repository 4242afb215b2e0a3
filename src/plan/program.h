// Planned joint programs q_p(t): joint-space or Cartesian straight-line moves, sampled at the
// controller period (uses the IK, so MuJoCo).
#pragma once

#include <string>
#include <vector>

#include "common/types.h"
#include "ik/ik_solver.h"
#include "plan/profile.h"

namespace ftlab {

/// Limits a move must respect (commented defaults are cautious for a UR5e near a workpiece).
struct MoveLimits {
  double linear_velocity = 0.25;       ///< m/s (Cartesian moves)
  double linear_acceleration = 1.0;    ///< m/s^2
  double angular_velocity = 1.0;       ///< rad/s
  double angular_acceleration = 4.0;   ///< rad/s^2
  Vec6 joint_velocity = Vec6::Constant(1.5);      ///< rad/s (UR5e: 3.14)
  Vec6 joint_acceleration = Vec6::Constant(6.0);  ///< rad/s^2
};

/// q_p, dq_p, ddq_p at t_k = k * ts (k = 0..n-1) from the move's start, and the planned TCP
/// positions (for contour errors). Rest to rest: velocity and acceleration are 0 at both ends.
struct JointProgram {
  double ts = 1e-3;
  std::vector<Vec6> q, qd, qdd;
  std::vector<Vec3> p_BT;  ///< planned TCP position in B at each sample
  Mat3 R_end = Mat3::Identity();  ///< planned final TCP orientation in B

  double duration() const { return q.empty() ? 0.0 : (q.size() - 1) * ts; }
  /// Sample index for time t from the start (clamped).
  size_t Index(double t) const;
  /// Appends `next` (which must start where this ends), dropping its first sample.
  void Append(const JointProgram& next);
};

/// Joint-space move q0 -> q1 on one synchronised profile within the joint limits of `limits`.
JointProgram PlanJointMove(IkSolver& kin, const Vec6& q0, const Vec6& q1, Profile::Kind kind,
                           const MoveLimits& limits, double ts);

/// Straight line p0 -> p1 with the orientation interpolated on SO(3) (R0 exp(s log(R0^T R1))),
/// one profile for both, within the Cartesian and joint limits (the duration is stretched until
/// the sampled joint velocities and accelerations respect theirs). IK per sample, warm-started
/// from the previous one (no restarts: the branch is kept). Returns false with *error if the
/// line leaves the workspace or crosses a singularity.
bool PlanCartesianMove(IkSolver& ik, const Vec6& q0, const Vec3& p1, const Mat3& R1,
                       Profile::Kind kind, const MoveLimits& limits, double ts,
                       JointProgram* out, std::string* error);

}  // namespace ftlab
