#include "control/ft_feedback.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ftlab {
namespace {

TEST(FtFeedback, ToolWrenchFromSensorByHand) {
  // Sensor frame rotated 90 deg about z; site 0.1 m above the TCP; tool COM 0.05 m above it.
  Mat3 R;
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Vec3 p_S(0, 0, 0.1), p_T(0, 0, 0), c(0, 0, 0.05), g(0, 0, -9.81);
  const double m = 0.5;
  // At rest without contact the sensor carries the weight: +m g up (in W), no torque about c.
  const Vec3 f_S_rest = R.transpose() * Vec3(0, 0, m * 9.81);
  Wrench w = ToolWrenchFromSensor(f_S_rest, Vec3::Zero(), R, p_S, p_T, c, m, g);
  EXPECT_LT(w.f.norm(), 1e-12);
  EXPECT_LT(w.t.norm(), 1e-12);
  // Pressing down on a surface with 10 N at the TCP: the sensor carries 10 N + weight upward,
  // and a 2 N lateral push at the TCP shows as a torque at the site of 0.1 m x 2 N.
  const Vec3 F_env_on_tool(2.0, 0.0, 10.0);  // reaction from the surface
  const Vec3 f_parent_W = -F_env_on_tool - m * g;
  const Vec3 tau_parent_site_W = -(p_T - p_S).cross(F_env_on_tool) - (c - p_S).cross(m * g);
  w = ToolWrenchFromSensor(R.transpose() * f_parent_W, R.transpose() * tau_parent_site_W, R, p_S,
                           p_T, c, m, g);
  EXPECT_LT((w.f - (-F_env_on_tool)).norm(), 1e-12);  // tool on environment
  EXPECT_LT(w.t.norm(), 1e-12);                       // point force at the TCP: no torque about it
  // And back.
  Vec3 f_S, tau_S;
  SensorFromToolWrench(w, R, p_S, p_T, c, m, g, &f_S, &tau_S);
  EXPECT_LT((R * f_S - f_parent_W).norm(), 1e-12);
  EXPECT_LT((R * tau_S - tau_parent_site_W).norm(), 1e-12);
}

TEST(FtFeedback, WrenchFromJointTorquesIsTheInverseTransposeAwayFromSingularities) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n;
  for (int k = 0; k < 20; ++k) {
    Mat6 J;
    for (int i = 0; i < 36; ++i) J(i) = n(rng);
    const Vec6 W = Vec6::NullaryExpr([&](Eigen::Index) { return n(rng); });
    const Vec6 Q = J.transpose() * W;
    if (Eigen::JacobiSVD<Mat6>(J).singularValues()(5) < 0.05) continue;
    const Wrench w = WrenchFromJointTorques(J, Q);
    EXPECT_LT((w.f - W.head<3>()).norm() + (w.t - W.tail<3>()).norm(), 1e-9);
  }
  // At a singularity the damped inverse stays bounded.
  Mat6 J = Mat6::Identity();
  J(5, 5) = 0.0;
  const Wrench w = WrenchFromJointTorques(J, Vec6::Ones());
  EXPECT_TRUE(w.f.allFinite() && w.t.allFinite());
  EXPECT_LT(w.t.norm(), 10.0);
}

// J = U diag(s) V^T with a known smallest singular value on both sides of eps (and inside the band
// where the cheap bound cannot decide): the map must equal the documented damped formula computed
// from that known s_min, and the exact map must be J^-T.
TEST(FtFeedback, WrenchMapMatchesTheDampedFormulaForKnownSingularValues) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n;
  const double eps = 0.02, lambda_max = 0.05;
  for (double s_min : {1e-5, 1e-3, 0.01, 0.019, 0.021, 0.03, 0.045, 0.06, 0.5}) {
    const Mat6 U = Mat6::NullaryExpr([&](Eigen::Index, Eigen::Index) { return n(rng); }).householderQr().householderQ();
    const Mat6 V = Mat6::NullaryExpr([&](Eigen::Index, Eigen::Index) { return n(rng); }).householderQr().householderQ();
    Vec6 sv;
    sv << 2.0, 1.5, 1.0, 0.7, 0.6, s_min;
    const Mat6 J = U * sv.asDiagonal() * V.transpose();
    const Vec6 Q = Vec6::NullaryExpr([&](Eigen::Index) { return n(rng); });
    const double lambda2 =
        s_min < eps ? lambda_max * lambda_max * (1 - (s_min / eps) * (s_min / eps)) : 0.0;
    const Vec6 ref = J * (J.transpose() * J + lambda2 * Mat6::Identity()).inverse() * Q;
    const WrenchMap map(J, eps, lambda_max);
    EXPECT_NEAR(map.lambda2(), lambda2, 1e-12) << "s_min " << s_min;
    const Wrench w = map.Damped(Q);
    Vec6 got;
    got << w.f, w.t;
    EXPECT_LT((got - ref).norm(), 1e-9 * std::max(1.0, ref.norm())) << "s_min " << s_min;
    const Wrench w2 = WrenchFromJointTorques(J, Q, eps, lambda_max);
    EXPECT_EQ(w2.f, w.f);
    EXPECT_EQ(w2.t, w.t);
    if (s_min >= 1e-3) {
      const Wrench e = map.Exact(Q);
      Vec6 exact;
      exact << e.f, e.t;
      EXPECT_LT((J.transpose() * exact - Q).norm(), 1e-9 / s_min) << "s_min " << s_min;
    }
  }
}

TEST(FtFeedback, SensorModelBiasFilterAndHold) {
  FtSensorSpec spec;
  spec.force_bias = Vec3(0.5, 0, 0);
  spec.filter_time_constant = 0.01;
  spec.sample_time = 0.002;
  FtSensorModel s(spec);
  Wrench raw;
  raw.f = Vec3(10, 0, 0);
  // First sample passes (bias included), then the low-pass holds it: constant input stays.
  EXPECT_NEAR(s.Measure(raw, 0.0, 0.001).f.x(), 10.5, 1e-12);
  raw.f = Vec3(20, 0, 0);  // step
  const double a = 1 - std::exp(-0.001 / 0.01);
  EXPECT_NEAR(s.Measure(raw, 0.001, 0.001).f.x(), 10.5, 1e-12);  // held until t = 0.002
  const double y2 = 10.5 + a * (20.5 - 10.5);
  const double y3 = y2 + a * (20.5 - y2);
  EXPECT_NEAR(s.Measure(raw, 0.002, 0.001).f.x(), y3, 1e-12);  // filtered twice, then sampled
  // Noise is seeded: two models with one seed agree, and its spread is as specified.
  FtSensorSpec noisy;
  noisy.force_noise = 0.2;
  FtSensorModel a1(noisy), a2(noisy);
  double sum2 = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x = a1.Measure(Wrench{}, k * 1e-3, 1e-3).f.y();
    EXPECT_EQ(x, a2.Measure(Wrench{}, k * 1e-3, 1e-3).f.y());
    sum2 += x * x;
  }
  EXPECT_NEAR(std::sqrt(sum2 / 20000), 0.2, 0.005);
}

// Scale error, misalignment and drift by hand: a 90 deg misalignment about z reads the x axis's
// 10 N on the sensor's -y, scaled 1.1, plus 0.1 N/s of drift along x for 2 s.
TEST(FtFeedback, SensorModelScaleMisalignmentAndDrift) {
  FtSensorSpec spec;
  spec.scale_error_pct = 10;
  spec.misalignment = Vec3(0, 0, M_PI / 2);
  spec.force_drift = Vec3(0.1, 0, 0);
  spec.torque_drift = Vec3(0, 0, -0.05);
  FtSensorModel s(spec);
  Wrench raw;
  raw.f = Vec3(10, 0, 0);
  raw.t = Vec3(0, 2, 0);
  const Wrench m = s.Measure(raw, 2.0, 0.001);
  EXPECT_NEAR(m.f.x(), 0.2, 1e-12);
  EXPECT_NEAR(m.f.y(), -11.0, 1e-12);
  EXPECT_NEAR(m.f.z(), 0.0, 1e-12);
  EXPECT_NEAR(m.t.x(), 2.2, 1e-12);  // (0, 2, 0) seen from axes turned +90 deg about z
  EXPECT_NEAR(m.t.y(), 0.0, 1e-12);
  EXPECT_NEAR(m.t.z(), -0.1, 1e-12);
  // The modulus is only scaled by a misalignment alone.
  FtSensorSpec tilt;
  tilt.misalignment = Vec3(0.01, -0.02, 0.005);
  FtSensorModel t(tilt);
  raw.f = Vec3(3, -4, 12);
  EXPECT_NEAR(t.Measure(raw, 0.0, 0.001).f.norm(), 13.0, 1e-12);
}

TEST(FtRegulator, FeedforwardInvertsTheModelAndSettlesToTheSetpoint) {
  FtRegulatorGains g;
  g.force.ts = g.torque.ts = 1e-3;
  g.force.ki = g.torque.ki = 0.0;  // the feed-forward alone
  g.reference_time_constant = 0.01;
  g.response_time_constant = 0.005;
  ForceTorqueRegulator reg(g);
  Vec3 U_F, U_T;
  // Step of 10 N: the first command is the shaped feed-forward, by hand from the cascade states
  // after one sample, x1 = a*10, x2 = a*x1 (a = 1 - exp(-ts/tau_d)).
  const double a = 1 - std::exp(-1e-3 / 0.005), x1 = a * 10, x2 = a * x1;
  const double u0 = x2 + 2 * 0.01 * (x1 - x2) / 0.005 + 1e-4 * (10 - 2 * x1 + x2) / 2.5e-5;
  reg.Update(Vec3(10, 0, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), &U_F, &U_T, false);
  EXPECT_NEAR(U_F.x(), u0, 1e-9);
  // Driving the ideal environment 1/(tau_c s + 1)^2 with it gives the desired response (and no
  // integral action is needed): after 10 tau_d it is at the setpoint without overshoot.
  ForceTorqueRegulator reg2(g);
  double y1 = 0, y2 = 0, peak = 0;
  const double ac = 1 - std::exp(-1e-4 / 0.01);
  for (int k = 0; k < 100; ++k) {
    reg2.Update(Vec3(10, 0, 0), Vec3::Zero(), Vec3(y2, 0, 0), Vec3::Zero(), &U_F, &U_T, true);
    for (int sub = 0; sub < 10; ++sub) {
      y1 += ac * (U_F.x() - y1);
      y2 += ac * (y1 - y2);
    }
    peak = std::max(peak, y2);
  }
  EXPECT_NEAR(y2, 10.0, 0.05);
  EXPECT_LT(peak, 10.0 * 1.01);
  // Without the model, the command is the setpoint plus the PID (here: feed-forward only).
  FtRegulatorGains plain;
  plain.force.ts = plain.torque.ts = 1e-3;
  plain.reference_time_constant = plain.response_time_constant = 0.0;
  ForceTorqueRegulator reg3(plain);
  reg3.Update(Vec3(1, 2, 3), Vec3(4, 5, 6), Vec3::Zero(), Vec3::Zero(), &U_F, &U_T, false);
  EXPECT_EQ(U_F, Vec3(1, 2, 3));
  EXPECT_EQ(U_T, Vec3(4, 5, 6));
}

// With force_directions = n n^T only the error along n is integrated, by hand: k samples of a
// constant error e give ki ts k (n . e) n on top of the feed-forward, and nothing across n.
// Without it the error across n winds up too (the case that became a bias on a turning axis).
TEST(FtRegulator, ForceDirectionsIntegrateOnlyTheErrorAlongTheAxis) {
  FtRegulatorGains g;
  g.force.ts = g.torque.ts = 1e-3;
  g.force.ki = 500.0;
  g.torque.ki = 0.0;
  g.reference_time_constant = g.response_time_constant = 0.0;  // F_m = F_p
  const Vec3 n = Vec3(1, 0, 1).normalized();
  const Mat3 P = n * n.transpose();
  const Vec3 F_p = 20.0 * n;
  const Vec3 F_r = F_p - 0.3 * n + Vec3(0, 0.7, 0) + 0.2 * Vec3(1, 0, -1).normalized();
  ForceTorqueRegulator along(g), full(g);
  Vec3 U_F, U_T, U_full;
  const int k = 40;
  for (int i = 0; i < k; ++i) {
    along.Update(F_p, Vec3::Zero(), F_r, Vec3::Zero(), &U_F, &U_T, true, &P);
    full.Update(F_p, Vec3::Zero(), F_r, Vec3::Zero(), &U_full, &U_T, true);
  }
  const double I = 500.0 * 1e-3 * k;  // ki ts k
  const Vec3 want = F_p + I * 0.3 * n;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(U_F[i], want[i], 1e-12) << i;
  const Vec3 want_full = F_p + I * (F_p - F_r);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(U_full[i], want_full[i], 1e-12) << i;
  // Along n both agree: the projection removes only what lies across it.
  EXPECT_NEAR(n.dot(U_F), n.dot(U_full), 1e-12);
  EXPECT_GT((U_full - U_F).norm(), 0.5 * I * 0.7);
}

}  // namespace
}  // namespace ftlab
