#include "control/joint_pd.h"

#include <gtest/gtest.h>

namespace ftlab {
namespace {

TEST(JointPd, HandComputedTorqueWithBiasAndClamp) {
  JointPdGains g;
  g.kp = Vec6::Constant(100.0);
  g.kd = Vec6::Constant(10.0);
  g.bias_compensation = true;
  Vec6 q_ref = Vec6::Zero(), q = Vec6::Zero(), qd = Vec6::Zero(), bias = Vec6::Zero();
  q_ref[0] = 0.1;   // 100 * 0.1 = 10
  qd[1] = 0.5;      // -10 * 0.5 = -5
  bias[2] = 3.0;    // +3
  q_ref[3] = 10.0;  // 1000, clamped to 28
  const Vec6 tau_max = Vec6::Constant(28.0);
  const Vec6 tau = JointPdTorque(g, q_ref, q, qd, bias, tau_max);
  EXPECT_DOUBLE_EQ(tau[0], 10.0);
  EXPECT_DOUBLE_EQ(tau[1], -5.0);
  EXPECT_DOUBLE_EQ(tau[2], 3.0);
  EXPECT_DOUBLE_EQ(tau[3], 28.0);
  g.bias_compensation = false;
  EXPECT_DOUBLE_EQ(JointPdTorque(g, q_ref, q, qd, bias, tau_max)[2], 0.0);
}

}  // namespace
}  // namespace ftlab
