#include "plan/path.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace ftlab {
namespace {

// v rotated by angle about the unit axis (Rodrigues).
Vec3 Rotate(const Vec3& v, const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis) * v;
}

}  // namespace

PathProgram::PathProgram(const Vec3& p0, const Vec3& axis, const std::vector<PathSegment>& segs,
                         double speed, double acceleration)
    : axis_(axis.normalized()), end_(p0) {
  if (!(axis.norm() > 0)) throw InputError("path: the axis must not be zero");
  if (segs.empty()) throw InputError("path: no segments");
  Vec3 at = p0;
  double turn = 0;
  for (size_t i = 0; i < segs.size(); ++i) {
    const PathSegment& s = segs[i];
    Piece pc;
    pc.kind = s.kind;
    pc.sigma0 = length_;
    pc.turn0 = turn;
    pc.start = at;
    const std::string which = "path segment " + std::to_string(i + 1);
    if (s.kind == PathSegment::Kind::kLine) {
      pc.length = s.offset.norm();
      if (!(pc.length > 1e-9)) throw InputError(which + ": a line of zero length");
      pc.dir = s.offset / pc.length;
      at += s.offset;
    } else {
      if (std::abs(s.center.dot(axis_)) > 1e-9 + 1e-6 * s.center.norm()) {
        throw InputError(which + ": the arc's centre is off the plane normal to the force axis");
      }
      pc.radius = s.center.norm();
      if (!(pc.radius > 1e-9)) throw InputError(which + ": an arc of zero radius");
      if (!(std::abs(s.angle) > 1e-12)) throw InputError(which + ": an arc of zero angle");
      pc.center = at + s.center;
      pc.radial = at - pc.center;
      pc.angle = s.angle;
      pc.length = pc.radius * std::abs(s.angle);
      at = pc.center + Rotate(pc.radial, axis_, s.angle);
      turn += s.angle;
    }
    length_ += pc.length;
    pieces_.push_back(pc);
  }
  end_ = at;
  profile_ = Profile::ForLimits(Profile::Kind::kTrapezoidal, {length_}, {speed}, {acceleration});
  // Cruise: the profile's constant-speed part (trapezoidal: from r T to (1 - r) T).
  const double T = profile_.duration();
  const double v_peak = profile_.peak_velocity() * length_;
  if (v_peak >= speed * (1 - 1e-9)) {
    const double ta = speed / acceleration;
    cruise_start_ = std::min(ta, 0.5 * T);
    cruise_end_ = std::max(T - ta, 0.5 * T);
  } else {
    cruise_start_ = cruise_end_ = 0.5 * T;  // triangular: never cruises
  }
}

void PathProgram::Geometry(double sigma, Vec3* p, Vec3* tangent, Vec3* curvature,
                           double* turn) const {
  size_t i = 0;
  while (i + 1 < pieces_.size() && sigma > pieces_[i].sigma0 + pieces_[i].length) ++i;
  const Piece& pc = pieces_[i];
  const double u = std::clamp(sigma - pc.sigma0, 0.0, pc.length);
  if (pc.kind == PathSegment::Kind::kLine) {
    *p = pc.start + u * pc.dir;
    *tangent = pc.dir;
    curvature->setZero();
    *turn = pc.turn0;
    return;
  }
  const double sign = pc.angle > 0 ? 1.0 : -1.0;
  const double phi = sign * u / pc.radius;
  const Vec3 r = Rotate(pc.radial, axis_, phi);
  *p = pc.center + r;
  *tangent = sign * axis_.cross(r).normalized();
  *curvature = -r / (pc.radius * pc.radius);  // towards the centre, |k| = 1/R
  *turn = pc.turn0 + phi;
}

PathSample PathProgram::At(double t) const {
  const ProfileSample ps = profile_.At(t);
  PathSample out;
  out.sigma = ps.s * length_;
  out.speed = ps.ds * length_;
  const double accel = ps.dds * length_;
  Vec3 kappa;
  Geometry(out.sigma, &out.p, &out.tangent, &kappa, &out.turn);
  out.v = out.speed * out.tangent;
  out.a = accel * out.tangent + out.speed * out.speed * kappa;
  return out;
}

}  // namespace ftlab
