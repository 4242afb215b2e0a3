// Joint-space PD regulator with optional gravity/bias feed-forward (pure math; no MuJoCo).
#pragma once

#include <Eigen/Core>

#include "common/types.h"

namespace ftlab {

// (Vec6 from common/types.h)

/// Gains of JointPd, per joint.
struct JointPdGains {
  Vec6 kp = Vec6::Constant(2000.0);  ///< N*m/rad
  Vec6 kd = Vec6::Constant(100.0);   ///< N*m*s/rad
  bool bias_compensation = true;     ///< add the model's gravity + Coriolis torques
};

/// tau = clamp(kp .* (q_ref - q) - kd .* qd + [bias], -tau_max, tau_max)   (N*m)
///
/// q, q_ref in rad; qd in rad/s; bias = MuJoCo's qfrc_bias at (q, qd) (N*m); tau_max >= 0 (N*m).
/// The derivative acts on the measurement (no kick when q_ref steps).
Vec6 JointPdTorque(const JointPdGains& gains, const Vec6& q_ref, const Vec6& q, const Vec6& qd,
                   const Vec6& bias, const Vec6& tau_max);

}  // namespace ftlab
