#include "control/position_regulator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ftlab {
namespace {

// Closed loop on an ideal rigid plant M qdd = tau - bias + tau_d (exact integration between
// samples of 0.1 ms, controller at 1 ms), independent of MuJoCo.
struct Plant {
  Mat6 M = Mat6::Identity();
  Vec6 q = Vec6::Zero(), qd = Vec6::Zero();
  void Step(const Vec6& tau, const Vec6& tau_d, double h) {
    const Vec6 qdd = M.ldlt().solve(tau + tau_d);
    q += h * qd + 0.5 * h * h * qdd;
    qd += h * qdd;
  }
};

TEST(JointPositionRegulator, LoadStepResponseReturnsWithoutCrossingZero) {
  PositionGains g;
  g.bandwidth = 40;
  JointPositionRegulator reg(g, 1e-3);
  Plant plant;
  plant.M = Vec6(4.0, 3.0, 1.0, 0.2, 0.2, 0.1).asDiagonal();
  const Vec6 tau_max = Vec6::Constant(1e9), zero = Vec6::Zero();
  const Vec6 tau_d = Vec6::Constant(10.0);  // load step at t = 0
  Vec6 peak = Vec6::Zero(), min_after_peak = Vec6::Constant(1e9);
  std::array<double, 6> t_peak{};
  for (int k = 0; k < 1000; ++k) {  // 1 s
    const Vec6 tau = reg.Update(zero, zero, zero, plant.q, plant.M, zero, tau_max);
    for (int s = 0; s < 10; ++s) plant.Step(tau, tau_d, 1e-4);
    for (int j = 0; j < 6; ++j) {
      if (plant.q[j] > peak[j]) peak[j] = plant.q[j], t_peak[j] = k * 1e-3;
      min_after_peak[j] = std::min(min_after_peak[j], plant.q[j]);
    }
  }
  for (int j = 0; j < 6; ++j) {
    EXPECT_GT(peak[j], 0.0);
    // Triple pole: e(t) = (d/2) t^2 exp(-w t) for an ideal continuous loop: one hump, no undershoot.
    EXPECT_GT(min_after_peak[j], -1e-3 * peak[j]) << j;
    EXPECT_LT(std::abs(plant.q[j]), 1e-3 * peak[j]) << j;  // back to the setpoint
    // The continuous hump peaks at t = 2/w = 50 ms; the digital loop is close.
    EXPECT_NEAR(t_peak[j], 2.0 / g.bandwidth, 0.01) << j;
  }
}

TEST(JointPositionRegulator, InertiaCompensationGivesIdenticalDynamicsPerJoint) {
  // A coupled inertia with very different joint inertias: with M(q) feed-forward every joint's
  // error follows the same response to the same relative setpoint step.
  Mat6 M = Vec6(5.0, 3.0, 1.0, 0.3, 0.2, 0.1).asDiagonal();
  M(0, 1) = M(1, 0) = 0.8;
  PositionGains g;
  g.bandwidth = 30;
  JointPositionRegulator reg(g, 1e-3);
  Plant plant;
  plant.M = M;
  const Vec6 target = Vec6::Constant(0.1), zero = Vec6::Zero(), tau_max = Vec6::Constant(1e9);
  double spread = 0;
  for (int k = 0; k < 800; ++k) {
    const Vec6 tau = reg.Update(target, zero, zero, plant.q, M, zero, tau_max);
    for (int s = 0; s < 10; ++s) plant.Step(tau, zero, 1e-4);
    spread = std::max(spread, plant.q.maxCoeff() - plant.q.minCoeff());
  }
  EXPECT_LT(spread, 1e-9);  // identical to rounding
  EXPECT_NEAR(plant.q[3], 0.1, 1e-4);
}

TEST(JointPositionRegulator, GainsFromBandwidth) {
  PositionGains g;
  g.bandwidth = 20;
  JointPositionRegulator reg(g, 1e-3);
  EXPECT_DOUBLE_EQ(reg.pid_gains(0).kp, 3 * 400.0);
  EXPECT_DOUBLE_EQ(reg.pid_gains(0).ki, 8000.0);
  EXPECT_DOUBLE_EQ(reg.pid_gains(0).kd, 60.0);
}

}  // namespace
}  // namespace ftlab
