// Digital PID joint position regulators with inverse-dynamics feed-forward (pure math).
#pragma once

#include <array>

#include "common/types.h"
#include "control/pid.h"

namespace ftlab {

/// Tuning of JointPositionRegulator.
struct PositionGains {
  /// rad/s: every joint's error dynamics get a triple real pole at -bandwidth,
  /// kd = 3 w, kp = 3 w^2, ki = w^3 (acceleration per unit error), so the response to a load step
  /// returns without crossing zero and all joints (hence X, Y, Z) share one dynamics.
  double bandwidth = 30.0;
  double derivative_filter = 0.0;   ///< s, low-pass on the derivative (0 = none)
  bool inertia_compensation = true; ///< tau = M(q) u + bias; false: tau = diag(M(q)) u + bias
};

/// Per joint, at sample time ts:
///   u_i = PID_i(q_p - q)  with the derivative on the measurement and feed-forward
///         ddq_p + kd dq_p (so the derivative acts on the velocity error),
///   tau* = M(q) u + bias(q, dq), clamped to +-tau_max.
/// M is the joint-space inertia (N*m*s^2/rad, MuJoCo's qM with armature), bias MuJoCo's
/// qfrc_bias (gravity + Coriolis, N*m). Units: rad, rad/s, rad/s^2, N*m.
class JointPositionRegulator {
 public:
  JointPositionRegulator() = default;
  JointPositionRegulator(const PositionGains& gains, double ts);

  Vec6 Update(const Vec6& q_p, const Vec6& qd_p, const Vec6& qdd_p, const Vec6& q, const Mat6& M,
              const Vec6& bias, const Vec6& tau_max);
  void Reset();
  const PidGains& pid_gains(int joint) const { return pid_[joint].gains(); }

 private:
  PositionGains gains_;
  std::array<DiscretePid, 6> pid_;
};

}  // namespace ftlab
