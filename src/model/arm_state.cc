#include "model/arm_state.h"

namespace ftlab {

Mat3 BodyRotation(const mjData* d, int body) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
}

Mat3 SiteRotation(const mjData* d, int site) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
}

void SenseArm(const ArmModel& arm, const mjData* d, ArmState* s) { SenseArm(arm, d, d, s); }

void SenseArm(const ArmModel& arm, const mjData* d, const mjData* model_data, ArmState* s) {
  s->t = d->time;
  for (int i = 0; i < kArmDof; ++i) {
    s->q[i] = d->qpos[arm.qpos_adr(i)];
    s->qd[i] = d->qvel[arm.dof_adr(i)];
    s->bias[i] = model_data->qfrc_bias[arm.dof_adr(i)];
  }
  const Mat3 R_WB = BodyRotation(d, arm.base_body());
  const Vec3 p_WB = Eigen::Map<const Vec3>(d->xpos + 3 * arm.base_body());
  const Vec3 p_WT = Eigen::Map<const Vec3>(d->site_xpos + 3 * arm.tcp_site());
  s->p_BT = R_WB.transpose() * (p_WT - p_WB);
  s->R_BT = R_WB.transpose() * SiteRotation(d, arm.tcp_site());
  if (arm.has_ft_sensor()) {
    s->f_S = Eigen::Map<const Vec3>(d->sensordata + arm.force_adr());
    s->tau_S = Eigen::Map<const Vec3>(d->sensordata + arm.torque_adr());
  }
  if (arm.has_ft_sensor()) {
    const Mat3 R_BS = R_WB.transpose() * SiteRotation(d, arm.ft_site());
    s->f_B = R_BS * s->f_S;
    s->tau_B = R_BS * s->tau_S;
  }
  const mjModel* m = arm.model();
  s->full_m.resize(static_cast<size_t>(m->nv) * m->nv);
  mj_fullM(m, s->full_m.data(), model_data->qM);
  for (int r = 0; r < kArmDof; ++r) {
    for (int c = 0; c < kArmDof; ++c) {
      s->M(r, c) = s->full_m[static_cast<size_t>(arm.dof_adr(r)) * m->nv + arm.dof_adr(c)];
    }
  }
}

}  // namespace ftlab
