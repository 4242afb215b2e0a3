#include "control/position_regulator.h"

namespace ftlab {

JointPositionRegulator::JointPositionRegulator(const PositionGains& gains, double ts)
    : gains_(gains) {
  const double w = gains.bandwidth;
  PidGains g;
  g.kp = 3 * w * w;
  g.ki = w * w * w;
  g.kd = 3 * w;
  g.tf = gains.derivative_filter;
  g.ts = ts;
  g.derivative_on_measurement = true;
  for (auto& p : pid_) p = DiscretePid(g);
}

void JointPositionRegulator::Reset() {
  for (auto& p : pid_) p.Reset();
}

Vec6 JointPositionRegulator::Update(const Vec6& q_p, const Vec6& qd_p, const Vec6& qdd_p,
                                    const Vec6& q, const Mat6& M, const Vec6& bias,
                                    const Vec6& tau_max) {
  Vec6 u;
  for (int i = 0; i < 6; ++i) {
    u[i] = pid_[i].Update(q_p[i], q[i], qdd_p[i] + pid_[i].gains().kd * qd_p[i]);
  }
  const Vec6 tau = (gains_.inertia_compensation ? Vec6(M * u) : Vec6(M.diagonal().cwiseProduct(u))) + bias;
  return tau.cwiseMax(-tau_max).cwiseMin(tau_max);
}

}  // namespace ftlab
