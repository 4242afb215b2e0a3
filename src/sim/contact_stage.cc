#include "sim/contact_stage.h"

#include <limits>

#include "control/ft_feedback.h"
#include "model/arm_state.h"

namespace ftlab {

ContactStage::ContactStage(const ArmModel& arm, const mjModel* m)
    : arm_(arm), tool_geom_(m->ngeom, 0), fixture_eq_(m->neq, 0) {
  const int root = arm.ft_body();
  for (int g = 0; g < m->ngeom; ++g) tool_geom_[g] = InSubtree(m, root, m->geom_bodyid[g]);
  for (int e = 0; e < m->neq; ++e) {
    if (m->eq_type[e] != mjEQ_WELD && m->eq_type[e] != mjEQ_CONNECT) continue;
    fixture_eq_[e] = InSubtree(m, root, m->eq_obj1id[e]) != InSubtree(m, root, m->eq_obj2id[e]);
  }
  scratch_.resize(8 * static_cast<size_t>(m->nv) + static_cast<size_t>(m->njmax));
}

void ContactStage::Measure(const mjModel* m, mjData* d, ContactReading* out, Wrench* truth) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  *out = ContactReading();
  const Vec3 p_WT(d->site_xpos + 3 * arm_.tcp_site());
  Vec3 p_W = Vec3::Zero(), n_W = Vec3::Zero(), f_W = Vec3::Zero(), t_W = Vec3::Zero();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool tool1 = tool_geom_[c.geom1] != 0, tool2 = tool_geom_[c.geom2] != 0;
    if (tool1 == tool2 || c.exclude != 0 || c.efc_address < 0) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);  // in the contact frame: normal, tangents, then the torques
    // The frame's normal points from geom1 to geom2 and f is the force on geom2: the force on
    // the environment is +f when the tool is geom1, -f when it is geom2.
    const double sign = tool1 ? 1.0 : -1.0;
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> frame(c.frame);
    const Vec3 force = sign * (frame.transpose() * Vec3(f[0], f[1], f[2]));
    const Vec3 torque = sign * (frame.transpose() * Vec3(f[3], f[4], f[5]));  // 0 for condim 3
    const Vec3 outward = -sign * Vec3(frame.row(0).transpose());              // environment -> tool
    const Vec3 at(c.pos[0], c.pos[1], c.pos[2]);
    const double fn = f[0] > 0 ? f[0] : 0.0;
    ++out->count;
    f_W += force;
    t_W += torque + (at - p_WT).cross(force);
    n_W += fn * outward;
    p_W += fn * at;
    out->normal_force += fn;
  }
  const Mat3 R_WB = BodyRotation(d, arm_.base_body());
  const Vec3 p_WB(d->xpos + 3 * arm_.base_body());
  out->force_B = R_WB.transpose() * f_W;
  if (out->normal_force > 0) {
    out->point_B = R_WB.transpose() * (p_W / out->normal_force - p_WB);
    out->normal_B = (R_WB.transpose() * n_W).normalized();
    out->tangential_force = (out->force_B - out->force_B.dot(out->normal_B) * out->normal_B).norm();
  } else {
    out->point_B.setConstant(kNaN);
    out->normal_B.setConstant(kNaN);
  }
  Vec3 fix_f = Vec3::Zero(), fix_t = Vec3::Zero();
  FixtureWrench(m, d, &fix_f, &fix_t);
  truth->f = R_WB.transpose() * (f_W + fix_f);
  truth->t = R_WB.transpose() * (t_W + fix_t);
}

void ContactStage::FixtureWrench(const mjModel* m, mjData* d, Vec3* f_W, Vec3* t_W) {
  auto fixture_row = [&](int r) {
    return d->efc_type[r] == mjCNSTR_EQUALITY && fixture_eq_[d->efc_id[r]] != 0;
  };
  bool engaged = false;
  for (int r = 0; r < d->nefc && !engaged; ++r) engaged = fixture_row(r);
  if (!engaged) return;
  const int nv = m->nv;
  mjtNum* jp = scratch_.data();
  mjtNum* jr = jp + 3 * nv;
  mjtNum* Q = jr + 3 * nv;  // the fixture's generalized force on the system
  mjtNum* Q_rest = Q + nv;  // every other row's J^T f
  mjtNum* f_rest = Q_rest + nv;
  for (int r = 0; r < d->nefc; ++r) f_rest[r] = fixture_row(r) ? 0.0 : d->efc_force[r];
  mj_mulJacTVec(m, d, Q_rest, f_rest);
  mj_mulM(m, d, Q, d->qacc);
  for (int i = 0; i < nv; ++i) Q[i] -= d->qfrc_smooth[i] + Q_rest[i];
  // On the arm's joints Q = J^T W (W the fixture's wrench on the tool, about the TCP, in W).
  mj_jacSite(m, d, jp, jr, arm_.tcp_site());
  Mat6 J;
  Vec6 Q_arm;
  for (int i = 0; i < kArmDof; ++i) {
    const int c = arm_.dof_adr(i);
    J.block<3, 1>(0, i) = Vec3(jp[c], jp[nv + c], jp[2 * nv + c]);
    J.block<3, 1>(3, i) = Vec3(jr[c], jr[nv + c], jr[2 * nv + c]);
    Q_arm[i] = Q[c];
  }
  const Wrench on_tool = WrenchMap(J).Exact(Q_arm);
  *f_W = -on_tool.f;  // the tool's on the environment
  *t_W = -on_tool.t;
}

}  // namespace ftlab
