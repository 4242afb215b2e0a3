#include "control/ft_feedback.h"

#include <Eigen/Geometry>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

namespace ftlab {

Wrench ToolWrenchFromSensor(const Vec3& f_S, const Vec3& tau_S, const Mat3& R_WS,
                            const Vec3& p_WS, const Vec3& p_WT, const Vec3& c_W, double m,
                            const Vec3& g_W) {
  const Vec3 f = R_WS * f_S;
  Wrench w;
  w.f = f + m * g_W;
  w.t = R_WS * tau_S + (p_WS - p_WT).cross(f) + (c_W - p_WT).cross(m * g_W);
  return w;
}

void SensorFromToolWrench(const Wrench& W, const Mat3& R_WS, const Vec3& p_WS, const Vec3& p_WT,
                          const Vec3& c_W, double m, const Vec3& g_W, Vec3* f_S, Vec3* tau_S) {
  const Vec3 f = W.f - m * g_W;
  const Vec3 tau = W.t - (p_WS - p_WT).cross(f) - (c_W - p_WT).cross(m * g_W);
  *f_S = R_WS.transpose() * f;
  *tau_S = R_WS.transpose() * tau;
}

Wrench WrenchFromJointTorques(const Mat6& J, const Vec6& Q, double eps, double lambda_max) {
  return WrenchMap(J, eps, lambda_max).Damped(Q);
}

WrenchMap::WrenchMap(const Mat6& J, double eps, double lambda_max) : J_(J) {
  J_inv_T_ = J.transpose().partialPivLu().inverse();
  if (lambda_max <= 0) return;  // undamped
  const double inv_norm = J_inv_T_.norm();  // ||J^-1||_F >= ||J^-1||_2 = 1 / s_min
  if (std::isfinite(inv_norm) && inv_norm * eps <= 1.0) return;  // s_min >= eps for sure
  const Eigen::JacobiSVD<Mat6> svd(J);
  const double s_min = svd.singularValues()(5);
  if (s_min >= eps) return;
  lambda2_ = lambda_max * lambda_max * (1.0 - (s_min / eps) * (s_min / eps));
  damped_ = J * (J.transpose() * J + lambda2_ * Mat6::Identity()).ldlt().solve(Mat6::Identity());
}

Wrench WrenchMap::Exact(const Vec6& Q) const {
  const Vec6 W = J_inv_T_ * Q;
  return {W.head<3>(), W.tail<3>()};
}

Wrench WrenchMap::Damped(const Vec6& Q) const {
  if (lambda2_ <= 0) return Exact(Q);
  const Vec6 W = damped_ * Q;
  return {W.head<3>(), W.tail<3>()};
}

FtSensorModel::FtSensorModel(const FtSensorSpec& spec) : spec_(spec), rng_(spec.seed) {
  axes_exact_ = spec.misalignment.isZero(0) && spec.scale_error_pct == 0;
  if (!axes_exact_) {
    const double angle = spec.misalignment.norm();
    const Mat3 R = angle > 0 ? Mat3(Eigen::AngleAxisd(angle, spec.misalignment / angle))
                             : Mat3::Identity();
    axes_ = R;
    gain_ = 1.0 + 0.01 * spec.scale_error_pct;
  }
}

Wrench FtSensorModel::Measure(const Wrench& raw, double t, double dt) {
  Wrench x = raw;
  if (!axes_exact_) {  // the sensing axes turned by the misalignment, scaled by the gain error
    x.f = gain_ * (axes_.transpose() * raw.f);
    x.t = gain_ * (axes_.transpose() * raw.t);
  }
  x.f += spec_.force_bias + t * spec_.force_drift;
  x.t += spec_.torque_bias + t * spec_.torque_drift;
  for (int i = 0; i < 3; ++i) {
    if (spec_.force_noise > 0) x.f[i] += spec_.force_noise * normal_(rng_);
    if (spec_.torque_noise > 0) x.t[i] += spec_.torque_noise * normal_(rng_);
  }
  if (!started_ || spec_.filter_time_constant <= 0) {
    filtered_ = x;
  } else {
    const double a = 1.0 - std::exp(-dt / spec_.filter_time_constant);
    filtered_.f += a * (x.f - filtered_.f);
    filtered_.t += a * (x.t - filtered_.t);
  }
  if (!started_ || spec_.sample_time <= 0 || t >= next_sample_ - 1e-12) {
    held_ = filtered_;
    next_sample_ = t + spec_.sample_time;
  }
  started_ = true;
  return held_;
}

ForceTorqueRegulator::ForceTorqueRegulator(const FtRegulatorGains& gains) : gains_(gains) {
  for (auto& p : pid_f_) p = DiscretePid(gains.force);
  for (auto& p : pid_t_) p = DiscretePid(gains.torque);
}

void ForceTorqueRegulator::Reset(const Vec3& F, const Vec3& T) {
  for (auto& p : pid_f_) p.Reset();
  for (auto& p : pid_t_) p.Reset();
  mf_[0] = mf_[1] = F;
  mt_[0] = mt_[1] = T;
}

void ForceTorqueRegulator::Update(const Vec3& F_p, const Vec3& T_p, const Vec3& F_r,
                                  const Vec3& T_r, Vec3* U_F, Vec3* U_T, bool regulate,
                                  const Mat3* force_directions) {
  const double tau_c = gains_.reference_time_constant;
  const double tau_d = gains_.response_time_constant > 0 ? gains_.response_time_constant : tau_c;
  const double ff = gains_.feedforward ? 1.0 : 0.0;
  Vec3 ff_F = F_p, ff_T = T_p;
  if (tau_c > 0) {
    // Desired response 1/(tau_d s + 1)^2: two cascaded lags (exact discretisation), and the
    // inverse of the environment's 1/(tau_c s + 1)^2 applied to it, from the cascade's states:
    // dF_d = (x1 - x2)/tau_d, ddF_d = (F_p - 2 x1 + x2)/tau_d^2.
    const double a = 1.0 - std::exp(-gains_.force.ts / tau_d);
    auto shape = [&](const Vec3& r, Vec3* x) {
      x[0] += a * (r - x[0]);
      x[1] += a * (x[0] - x[1]);
      return Vec3(x[1] + 2 * tau_c * (x[0] - x[1]) / tau_d +
                  tau_c * tau_c * (r - 2 * x[0] + x[1]) / (tau_d * tau_d));
    };
    ff_F = shape(F_p, mf_);
    ff_T = shape(T_p, mt_);
  } else {
    mf_[0] = mf_[1] = F_p;
    mt_[0] = mt_[1] = T_p;
  }
  if (!regulate) {
    *U_F = ff * ff_F;
    *U_T = ff * ff_T;
    return;
  }
  // The measurement whose error from F_m is P (F_m - F_r).
  const Vec3 y_F = force_directions ? Vec3(mf_[1] - *force_directions * (mf_[1] - F_r)) : F_r;
  for (int i = 0; i < 3; ++i) {
    (*U_F)[i] = pid_f_[i].Update(mf_[1][i], y_F[i], ff * ff_F[i]);
    (*U_T)[i] = pid_t_[i].Update(mt_[1][i], T_r[i], ff * ff_T[i]);
  }
}

}  // namespace ftlab
