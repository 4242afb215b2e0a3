#include "sim/feedback.h"

namespace ftlab {

FeedbackStage::FeedbackStage(const ArmModel& arm, const FtSensorSpec& sensor, bool weld_fixture)
    : arm_(arm), weld_fixture_(weld_fixture), sensor_model_(sensor) {}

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
  const Mat3 R_WS = SiteRotation(d, arm_.ft_site());
  const Vec3 p_WS(d->site_xpos + 3 * arm_.ft_site()), p_WT(d->site_xpos + 3 * arm_.tcp_site());
  // The tool's mass and centre of mass: the plant's for the physics of the reading, the
  // controller's model's for its compensation (the same without `plant:`).
  const Vec3 g_W(m->opt.gravity);
  const Vec3 c_W(model_d->subtree_com + 3 * arm_.ft_body());
  const double mass = arm_.tool_mass();
  const Vec3 c_W_plant(d->subtree_com + 3 * arm_.ft_body());
  const double mass_plant = arm_.ft_body() >= 0 ? m->body_subtreemass[arm_.ft_body()] : 0.0;
  fb->truth = truth;
  // Sensor path: MuJoCo's site sensors, or with a weld fixture the reading the physics implies.
  Wrench raw{state.f_S, state.tau_S};
  if (weld_fixture_) {
    const Wrench truth_W{R_WB * fb->truth.f, R_WB * fb->truth.t};
    SensorFromToolWrench(truth_W, R_WS, p_WS, p_WT, c_W_plant, mass_plant, g_W, &raw.f, &raw.t);
  }
  fb->raw = raw;
  const Wrench meas = sensor_model_.Measure(raw, t, dt);
  const Wrench sensor_W = ToolWrenchFromSensor(meas.f, meas.t, R_WS, p_WS, p_WT, c_W, mass, g_W);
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
