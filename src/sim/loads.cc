#include "sim/loads.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/arm_state.h"

namespace ftlab {
namespace {

constexpr long kNever = std::numeric_limits<long>::max();

long Steps(double t, double dt) { return std::isfinite(t) ? std::lround(t / dt) : kNever; }

}  // namespace

LoadStage::LoadStage(const std::vector<LoadEvent>& loads, const ArmModel& arm, const mjModel* m,
                     double dt)
    : loads_(loads), arm_(arm), dt_(dt) {
  for (const LoadEvent& l : loads_) {
    const int site = mj_name2id(m, mjOBJ_SITE, l.site.c_str());
    site_.push_back(site);
    body_.push_back(m->site_bodyid[site]);
    start_.push_back(l.after_touch ? kNever : Steps(l.start, dt));
    length_.push_back(Steps(l.duration, dt));
  }
  jac_.resize(6 * static_cast<size_t>(m->nv));
}

void LoadStage::Touch(long n) {
  if (touched_) return;
  touched_ = true;
  for (size_t k = 0; k < loads_.size(); ++k) {
    if (loads_[k].after_touch) start_[k] = n + Steps(loads_[k].start, dt_);
  }
}

double LoadStage::Shape(size_t k, long n) const {
  const long since = n - start_[k];
  if (start_[k] == kNever || since < 0 || since >= length_[k]) return 0.0;
  const double rise = loads_[k].rise_time;
  if (rise <= 0.0) return 1.0;
  const double up = since * dt_ / rise;
  const double down = length_[k] == kNever ? INFINITY : (length_[k] - since) * dt_ / rise;
  return std::clamp(std::min(up, down), 0.0, 1.0);
}

bool LoadStage::Wrench(size_t k, const mjData* d, long n, Vec3* f, Vec3* tq) const {
  const double shape = Shape(k, n);
  if (shape == 0.0) return false;
  *f = shape * loads_[k].force;
  *tq = shape * loads_[k].torque;
  if (loads_[k].frame != LoadEvent::Frame::kWorld) {
    const Mat3 R = loads_[k].frame == LoadEvent::Frame::kTool ? SiteRotation(d, site_[k])
                                                              : arm_.R_WB();
    *f = R * *f;
    *tq = R * *tq;
  }
  return true;
}

bool LoadStage::Active(size_t k, const mjData* d, long n, Vec3* point_W, Vec3* f_W, Vec3* t_W,
                       double* shape) const {
  if (!Wrench(k, d, n, f_W, t_W)) return false;
  *point_W = Eigen::Map<const Vec3>(d->site_xpos + 3 * site_[k]);
  *shape = Shape(k, n);
  return true;
}

void LoadStage::Apply(const mjModel* m, mjData* d, long n, Vec3* f_total, Vec3* t_total) const {
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  f_total->setZero();
  t_total->setZero();
  for (size_t k = 0; k < loads_.size(); ++k) {
    Vec3 f, tq;
    if (!Wrench(k, d, n, &f, &tq)) continue;
    const int body = body_[k];
    const Vec3 p_site = Eigen::Map<const Vec3>(d->site_xpos + 3 * site_[k]);
    const Vec3 p_com = Eigen::Map<const Vec3>(d->xipos + 3 * body);
    Eigen::Map<Vec3>(d->xfrc_applied + 6 * body) += f;
    Eigen::Map<Vec3>(d->xfrc_applied + 6 * body + 3) += tq + (p_site - p_com).cross(f);
    *f_total += f;
    *t_total += tq;
  }
}

Vec6 LoadStage::JointTorques(const mjModel* m, const mjData* d, long n) {
  Vec6 tau = Vec6::Zero();
  for (size_t k = 0; k < loads_.size(); ++k) {
    Vec3 f, tq;
    if (!Wrench(k, d, n, &f, &tq)) continue;
    mjtNum* jp = jac_.data();
    mjtNum* jr = jp + 3 * m->nv;
    mj_jacSite(m, d, jp, jr, site_[k]);
    for (int i = 0; i < kArmDof; ++i) {
      const int c = arm_.dof_adr(i);
      tau[i] += jp[c] * f[0] + jp[m->nv + c] * f[1] + jp[2 * m->nv + c] * f[2] +
                jr[c] * tq[0] + jr[m->nv + c] * tq[1] + jr[2 * m->nv + c] * tq[2];
    }
  }
  return tau;
}

bool LoadStage::Settled(long n) const {
  const long settle = Steps(0.1, dt_);
  for (size_t k = 0; k < loads_.size(); ++k) {
    if (start_[k] != kNever && n - start_[k] >= settle && Shape(k, n) == 1.0) return true;
  }
  return false;
}

}  // namespace ftlab
