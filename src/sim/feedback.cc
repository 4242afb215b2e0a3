#include "sim/feedback.h"

namespace ftlab {

FeedbackStage::FeedbackStage(const ArmModel& arm, const FtSensorSpec& sensor, bool weld_fixture)
    : arm_(arm),
      weld_fixture_(weld_fixture),
      inertia_compensation_(sensor.inertia_compensation),
      sensor_model_(sensor) {
  for (int b = 1; b < arm.model()->nbody; ++b) {
    if (InSubtree(arm.model(), arm.ft_body(), b)) tool_bodies_.push_back(b);
  }
}

void FeedbackStage::Capture(const mjData* d) {
  read_.R_WS = SiteRotation(d, arm_.ft_site());
  read_.p_WS = Vec3(d->site_xpos + 3 * arm_.ft_site());
  read_.p_WT = Vec3(d->site_xpos + 3 * arm_.tcp_site());
  read_.c_W = Vec3(d->subtree_com + 3 * arm_.ft_body());
}

Wrench FeedbackStage::ToolInertia(const mjData* model_d, const Vec3& v_T, const Vec3& w,
                                  const Vec3& p_WT, double dt) {
  // The model's bodies below the sensor, rigid with the TCP: momentum P = M v_c, and angular
  // momentum about the centre of mass H = I_c w (I_c: the bodies' inertias moved to c).
  const mjModel* m = arm_.model();
  const Vec3 c(model_d->subtree_com + 3 * arm_.ft_body());
  const double M = arm_.tool_mass();
  Mat3 I_c = Mat3::Zero();
  for (int b : tool_bodies_) {
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(model_d->ximat + 9 * b);
    const Vec3 r = Vec3(model_d->xipos + 3 * b) - c;
    I_c += R * Vec3(m->body_inertia + 3 * b).asDiagonal() * R.transpose() +
           m->body_mass[b] * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  const Vec3 P = M * (v_T + w.cross(c - p_WT)), H = I_c * w;
  Wrench out{Vec3::Zero(), Vec3::Zero()};
  if (have_momentum_ && dt > 0) {  // d/dt by the last sample's difference (W is inertial)
    out.f = (P - P_prev_) / dt;
    out.t = (H - H_prev_) / dt + (c - p_WT).cross(out.f);
  }
  have_momentum_ = true;
  P_prev_ = P;
  H_prev_ = H;
  return out;
}

void FeedbackStage::Compute(const mjModel* m, mjData* d, const mjData* model_d,
                            const ArmState& state, const Vec6& tau_act, const Wrench& truth,
                            double t, double dt, FtFeedback* fb) {
  const Mat3 R_WB = BodyRotation(d, arm_.base_body());
  scratch_.resize(6 * static_cast<size_t>(m->nv));
  mjtNum* jp = scratch_.data();
  mjtNum* jr = jp + 3 * m->nv;
  mj_jacSite(m, d, jp, jr, arm_.tcp_site());
  for (int i = 0; i < kArmDof; ++i) {
    const int c = arm_.dof_adr(i);
    fb->J.block<3, 1>(0, i) = R_WB.transpose() * Vec3(jp[c], jp[m->nv + c], jp[2 * m->nv + c]);
    fb->J.block<3, 1>(3, i) = R_WB.transpose() * Vec3(jr[c], jr[m->nv + c], jr[2 * m->nv + c]);
  }
  fb->twist = fb->J * state.qd;
  // The sensor's pose now, and the one its readings (and the truth) were computed at.
  const Mat3 R_WS_now = SiteRotation(d, arm_.ft_site());
  const Vec3 p_WS_now(d->site_xpos + 3 * arm_.ft_site());
  const Vec3 p_WT(d->site_xpos + 3 * arm_.tcp_site());
  const Pose& at = read_;
  // The tool's mass and centre of mass: the plant's for the physics of the reading, the
  // controller's model's for its compensation (the same without `plant:`), carried rigidly
  // with the sensor to the readings' pose.
  const Vec3 g_W(m->opt.gravity);
  const Vec3 c_S =
      R_WS_now.transpose() * (Vec3(model_d->subtree_com + 3 * arm_.ft_body()) - p_WS_now);
  const Vec3 c_W = at.p_WS + at.R_WS * c_S;
  const double mass = arm_.tool_mass();
  const double mass_plant = arm_.ft_body() >= 0 ? m->body_subtreemass[arm_.ft_body()] : 0.0;
  fb->truth = truth;
  // Sensor path: MuJoCo's site sensors, or with a weld fixture the reading the physics implies.
  Wrench raw{state.f_S, state.tau_S};
  if (weld_fixture_) {
    const Wrench truth_W{R_WB * fb->truth.f, R_WB * fb->truth.t};
    SensorFromToolWrench(truth_W, at.R_WS, at.p_WS, at.p_WT, at.c_W, mass_plant, g_W, &raw.f,
                         &raw.t);
  }
  fb->raw = raw;
  const Wrench meas = sensor_model_.Measure(raw, t, dt);
  Wrench sensor_W = ToolWrenchFromSensor(meas.f, meas.t, at.R_WS, at.p_WS, at.p_WT, c_W, mass, g_W);
  // The tool's inertia: what the sensor carries beyond the weight while the tool accelerates.
  const Wrench inertia_W =
      ToolInertia(model_d, R_WB * fb->twist.head<3>(), R_WB * fb->twist.tail<3>(), p_WT, dt);
  fb->inertia = {R_WB.transpose() * inertia_W.f, R_WB.transpose() * inertia_W.t};
  if (inertia_compensation_) {
    sensor_W.f -= inertia_W.f;
    sensor_W.t -= inertia_W.t;
  }
  fb->sensor = {R_WB.transpose() * sensor_W.f, R_WB.transpose() * sensor_W.t};
  // Computed path (eq. 12): the joint torques the drives deliver, less the model's gravity and
  // Coriolis torques and plus its passive (damping) torques, balance J^T W.
  Vec6 Q_r;
  for (int i = 0; i < kArmDof; ++i) {
    Q_r[i] = tau_act[i] + model_d->qfrc_passive[arm_.dof_adr(i)] - state.bias[i];
  }
  fb->computed = WrenchMap(fb->J).Damped(Q_r);
}

}  // namespace ftlab
