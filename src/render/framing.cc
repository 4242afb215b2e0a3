#include "render/framing.h"

#include <algorithm>
#include <cmath>

namespace ftlab {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A unit vector perpendicular to both, or zero if they are (nearly) parallel or zero.
Vec3 Across(const Vec3& a, const Vec3& b) {
  const Vec3 c = a.cross(b);
  return c.norm() > 0.3 * a.norm() * b.norm() && c.norm() > 1e-9 ? Vec3(c.normalized()) : Vec3::Zero();
}

}  // namespace

void FreeCameraAxes(const FreeCamera& c, Vec3* forward, Vec3* up, Vec3* right) {
  const double ca = std::cos(c.azimuth * kDeg), sa = std::sin(c.azimuth * kDeg);
  const double ce = std::cos(c.elevation * kDeg), se = std::sin(c.elevation * kDeg);
  *forward = Vec3(ce * ca, ce * sa, se);
  *up = Vec3(-se * ca, -se * sa, ce);
  *right = forward->cross(*up);
}

bool ProjectToImage(const FreeCamera& c, double fovy_deg, int width, int height, const Vec3& p_W,
                    double* x, double* y) {
  Vec3 f, u, r;
  FreeCameraAxes(c, &f, &u, &r);
  const Vec3 eye = c.lookat - c.distance * f;
  const Vec3 q = p_W - eye;
  const double depth = q.dot(f);
  if (depth <= 1e-9) return false;
  const double t = std::tan(0.5 * fovy_deg * kDeg);
  const double aspect = static_cast<double>(width) / height;
  const double nx = q.dot(r) / (depth * t * aspect), ny = q.dot(u) / (depth * t);  // [-1, 1]
  *x = 0.5 * (nx + 1.0) * width;
  *y = 0.5 * (1.0 - ny) * height;
  return true;
}

FreeCamera FrameSide(const FramingInput& in) {
  FreeCamera cam;
  cam.elevation = in.elevation_deg;
  if (in.points.empty()) return cam;
  Vec3 lo = in.points.front(), hi = lo;
  for (const Vec3& p : in.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 centre = 0.5 * (lo + hi);
  // The horizontal direction the camera looks along: across the force and the load, or the
  // torque; across the force and the vertical (a vertical force seen from the side); else y.
  const Vec3 z = Vec3::UnitZ();
  Vec3 look = Across(in.force_dir, in.load_dir);
  if (look.isZero() || std::abs(look.z()) > 0.7) look = Across(in.force_dir, in.torque_dir);
  if (look.isZero() || std::abs(look.z()) > 0.7) look = Across(in.force_dir, z);
  if (look.isZero() && !in.load_dir.isZero()) look = Across(in.load_dir, z);
  if (look.isZero()) look = Vec3::UnitY();
  look.z() = 0;
  if (look.norm() < 1e-9) look = Vec3::UnitY();
  look.normalize();
  // Stand on the far side of the points from the robot's base (the arm behind the tool, not in
  // front of it); a tie looks along +y.
  const Vec3 out(centre.x() - in.away_from.x(), centre.y() - in.away_from.y(), 0.0);
  const double s = look.dot(out);
  if (s > 1e-6 * out.norm() || (std::abs(s) <= 1e-6 * out.norm() && look.y() < 0)) look = -look;
  cam.azimuth = std::atan2(look.y(), look.x()) / kDeg + in.around_deg;
  // Along a path the path must show at its length. A force that is mostly vertical (a top face):
  // forward = cos(50) n + sin(50) m, n the force, m across the path away from the arm's elbow
  // (the camera stands on the other side). Mostly horizontal (a face): the side view turned by 50
  // deg about the vertical towards the force, so the camera stands on the surface's open side.
  const Vec3 n = in.force_dir.normalized(), m_raw = n.cross(in.path_dir);
  if (in.force_dir.norm() > 1e-9 && in.path_dir.norm() > 1e-6 && m_raw.norm() > 1e-6 * in.path_dir.norm()) {
    if (std::abs(n.z()) > 0.7) {
      Vec3 m = m_raw.normalized();
      const double arm = m.dot(in.arm_dir);
      if (std::abs(arm) > 0.02 * in.arm_dir.norm() ? arm < 0 : m.z() > 0) m = -m;
      const Vec3 fwd = std::cos(50 * kDeg) * n + std::sin(50 * kDeg) * m;
      cam.azimuth = std::atan2(fwd.y(), fwd.x()) / kDeg + in.around_deg;
      // The preset's own elevation beyond the side view's (oblique: 15 deg more) still applies.
      const double extra = in.elevation_deg - FramingInput().elevation_deg;
      cam.elevation = std::asin(std::clamp(fwd.z(), -1.0, 1.0)) / kDeg + extra;
    } else {
      const double turn = look.x() * n.y() - look.y() * n.x() > 0 ? 50 : -50;  // towards n
      cam.azimuth += turn;
    }
  }
  // Distance: every point inside the fill fraction of the image, on both axes.
  Vec3 f, u, r;
  cam.lookat = centre;
  FreeCameraAxes(cam, &f, &u, &r);
  // Centre the points' extent in the image plane.
  double rmin = 1e9, rmax = -1e9, umin = 1e9, umax = -1e9;
  for (const Vec3& p : in.points) {
    const Vec3 q = p - centre;
    rmin = std::min(rmin, q.dot(r));
    rmax = std::max(rmax, q.dot(r));
    umin = std::min(umin, q.dot(u));
    umax = std::max(umax, q.dot(u));
  }
  cam.lookat = centre + 0.5 * (rmin + rmax) * r + 0.5 * (umin + umax) * u;
  const double ty = std::tan(0.5 * in.fovy_deg * kDeg) * in.fill, tx = ty * in.aspect;
  double dist = in.min_distance;
  for (const Vec3& p : in.points) {
    const Vec3 q = p - cam.lookat;
    // A point at depth (dist + q.f) in front of the eye, off-axis by |q.u| and |q.r|.
    dist = std::max(dist, std::abs(q.dot(u)) / ty - q.dot(f));
    dist = std::max(dist, std::abs(q.dot(r)) / tx - q.dot(f));
  }
  cam.distance = dist;
  return cam;
}

}  // namespace ftlab
