#include "sim/contact_stage.h"

#include <limits>

#include "model/arm_state.h"

namespace ftlab {

ContactStage::ContactStage(const ArmModel& arm, const mjModel* m)
    : arm_(arm), tool_geom_(m->ngeom, 0) {
  const int root = arm.ft_body();
  for (int g = 0; g < m->ngeom && root >= 0; ++g) {
    for (int b = m->geom_bodyid[g]; b > 0; b = m->body_parentid[b]) {
      if (b == root) {
        tool_geom_[g] = 1;
        break;
      }
    }
  }
}

void ContactStage::Measure(const mjModel* m, const mjData* d, ContactReading* out) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  *out = ContactReading();
  Vec3 p_W = Vec3::Zero(), n_W = Vec3::Zero(), f_W = Vec3::Zero();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool tool1 = tool_geom_[c.geom1] != 0, tool2 = tool_geom_[c.geom2] != 0;
    if (tool1 == tool2 || c.exclude != 0 || c.efc_address < 0) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);  // in the contact frame: normal first, then the tangents
    // The frame's normal points from geom1 to geom2 and f is the force on geom2: the force on
    // the environment is +f when the tool is geom1, -f when it is geom2.
    const double sign = tool1 ? 1.0 : -1.0;
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> frame(c.frame);
    const Vec3 force = sign * (frame.transpose() * Vec3(f[0], f[1], f[2]));
    const Vec3 outward = -sign * Vec3(frame.row(0).transpose());  // environment -> tool
    const double fn = f[0] > 0 ? f[0] : 0.0;
    ++out->count;
    f_W += force;
    n_W += fn * outward;
    p_W += fn * Vec3(c.pos[0], c.pos[1], c.pos[2]);
    out->normal_force += fn;
  }
  const Mat3 R_WB = BodyRotation(d, arm_.base_body());
  const Vec3 p_WB(d->xpos + 3 * arm_.base_body());
  out->force_B = R_WB.transpose() * f_W;
  if (out->normal_force > 0) {
    out->point_B = R_WB.transpose() * (p_W / out->normal_force - p_WB);
    out->normal_B = (R_WB.transpose() * n_W).normalized();
    out->tangential_force =
        (out->force_B - out->force_B.dot(out->normal_B) * out->normal_B).norm();
  } else {
    out->point_B.setConstant(kNaN);
    out->normal_B.setConstant(kNaN);
  }
}

}  // namespace ftlab
