#include "control/joint_pd.h"

namespace ftlab {

Vec6 JointPdTorque(const JointPdGains& gains, const Vec6& q_ref, const Vec6& q, const Vec6& qd,
                   const Vec6& bias, const Vec6& tau_max) {
  Vec6 tau = gains.kp.cwiseProduct(q_ref - q) - gains.kd.cwiseProduct(qd);
  if (gains.bias_compensation) tau += bias;
  return tau.cwiseMax(-tau_max).cwiseMin(tau_max);
}

}  // namespace ftlab
