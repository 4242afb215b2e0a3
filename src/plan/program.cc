#include "plan/program.h"

#include <cmath>
#include <sstream>

#include "orientation/rotation.h"

namespace ftlab {
namespace {

// Fills qd, qdd by central differences of q (ends at rest).
void Differentiate(JointProgram* p) {
  const size_t n = p->q.size();
  p->qd.assign(n, Vec6::Zero());
  p->qdd.assign(n, Vec6::Zero());
  for (size_t k = 1; k + 1 < n; ++k) {
    p->qd[k] = (p->q[k + 1] - p->q[k - 1]) / (2 * p->ts);
    p->qdd[k] = (p->q[k + 1] - 2 * p->q[k] + p->q[k - 1]) / (p->ts * p->ts);
  }
}

size_t SampleCount(double duration, double ts) {
  return static_cast<size_t>(std::ceil(duration / ts - 1e-9)) + 1;
}

}  // namespace

size_t JointProgram::Index(double t) const {
  if (q.empty() || t <= 0) return 0;
  const size_t k = static_cast<size_t>(std::llround(t / ts));
  return std::min(k, q.size() - 1);
}

void JointProgram::Append(const JointProgram& next) {
  if (q.empty()) {
    *this = next;
    return;
  }
  q.insert(q.end(), next.q.begin() + 1, next.q.end());
  qd.insert(qd.end(), next.qd.begin() + 1, next.qd.end());
  qdd.insert(qdd.end(), next.qdd.begin() + 1, next.qdd.end());
  p_BT.insert(p_BT.end(), next.p_BT.begin() + 1, next.p_BT.end());
  R_end = next.R_end;
}

JointProgram PlanJointMove(IkSolver& kin, const Vec6& q0, const Vec6& q1, Profile::Kind kind,
                           const MoveLimits& limits, double ts) {
  const Vec6 dq = q1 - q0;
  std::vector<double> D, v, a;
  for (int i = 0; i < kArmDof; ++i) {
    D.push_back(std::abs(dq[i]));
    v.push_back(limits.joint_velocity[i]);
    a.push_back(limits.joint_acceleration[i]);
  }
  const Profile profile = Profile::ForLimits(kind, D, v, a);
  JointProgram p;
  p.ts = ts;
  const size_t n = SampleCount(profile.duration(), ts);
  Mat3 R;
  for (size_t k = 0; k < n; ++k) {
    const ProfileSample s = profile.At(k * ts);
    p.q.push_back(q0 + s.s * dq);
    p.qd.push_back(s.ds * dq);
    p.qdd.push_back(s.dds * dq);
    Vec3 x;
    kin.Fk(p.q.back(), &x, &R);
    p.p_BT.push_back(x);
  }
  p.R_end = R;
  return p;
}

bool PlanCartesianMove(IkSolver& ik, const Vec6& q0, const Vec3& p1, const Mat3& R1,
                       Profile::Kind kind, const MoveLimits& limits, double ts, JointProgram* out,
                       std::string* error) {
  Vec3 p0;
  Mat3 R0;
  ik.Fk(q0, &p0, &R0);
  const Vec3 dp = p1 - p0;
  const Vec3 dphi = MatrixToRotationVector(R0.transpose() * R1);  // in the start frame
  const Profile base = Profile::ForLimits(kind, {dp.norm(), dphi.norm()},
                                          {limits.linear_velocity, limits.angular_velocity},
                                          {limits.linear_acceleration, limits.angular_acceleration});
  IkOptions o;
  o.form = IkResidualForm::kRotationVector;
  o.position_tolerance_m = 1e-10;
  o.orientation_tolerance_rad = 1e-10;
  o.max_restarts = 0;
  o.time_budget_s = 1.0;
  double stretch = 1.0;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const Profile profile = kind == Profile::Kind::kQuintic
                                ? Profile::Quintic(base.duration() * stretch)
                                : Profile::Trapezoidal(base.duration() * stretch, 0.5);
    JointProgram p;
    p.ts = ts;
    const size_t n = SampleCount(profile.duration(), ts);
    Vec6 q = q0;
    for (size_t k = 0; k < n; ++k) {
      const double s = profile.At(k * ts).s;
      IkTarget target{p0 + s * dp, R0 * RotationVectorToMatrix(s * dphi)};
      const IkResult r = ik.Solve(target, &q, o);
      if (!r.converged || (k > 0 && (r.q - q).cwiseAbs().maxCoeff() > 0.2)) {
        std::ostringstream msg;
        msg << "the straight line leaves the reachable workspace (or crosses a singularity) at "
            << 100.0 * s << "% of the way, TCP (" << target.p_BT.transpose() << ") m";
        if (error) *error = msg.str();
        return false;
      }
      q = r.q;
      p.q.push_back(q);
      p.p_BT.push_back(target.p_BT);
    }
    p.R_end = R1;
    Differentiate(&p);
    // Joint limits of velocity/acceleration: stretch time (velocity ~ 1/T, acceleration ~ 1/T^2).
    double ratio = 1.0;
    for (size_t k = 0; k < n; ++k) {
      for (int i = 0; i < kArmDof; ++i) {
        ratio = std::max({ratio, std::abs(p.qd[k][i]) / limits.joint_velocity[i],
                          std::sqrt(std::abs(p.qdd[k][i]) / limits.joint_acceleration[i])});
      }
    }
    if (ratio <= 1.0 + 1e-9) {
      *out = std::move(p);
      return true;
    }
    stretch *= ratio * 1.02;
  }
  if (error) *error = "could not meet the joint velocity/acceleration limits";
  return false;
}

}  // namespace ftlab
