// A Cartesian path program in a contact surface (pure math; no MuJoCo): straight lines and
// circular arcs joined end to end from a start point, followed along its arclength sigma(t) on one
// rest-to-rest trapezoidal speed profile (cruise speed and acceleration limits), with the
// orientation held or turned with the path's tangent about the surface normal.
#pragma once

#include <vector>

#include "common/types.h"
#include "plan/profile.h"

namespace ftlab {

/// One piece of a path, relative to where the previous one ends.
struct PathSegment {
  enum class Kind { kLine, kArc };
  Kind kind = Kind::kLine;
  Vec3 offset = Vec3::Zero();  ///< line: end - start (m)
  Vec3 center = Vec3::Zero();  ///< arc: centre - start (m), in the plane normal to the axis
  double angle = 0.0;          ///< arc: rad, right-handed about the path's axis
};

/// The planned state at one time.
struct PathSample {
  double sigma = 0.0;            ///< m, arclength from the start
  double speed = 0.0;            ///< m/s, d sigma / dt
  Vec3 p = Vec3::Zero();         ///< m
  Vec3 v = Vec3::Zero();         ///< m/s
  Vec3 a = Vec3::Zero();         ///< m/s^2 (tangential and centripetal)
  Vec3 tangent = Vec3::UnitX();  ///< unit (the start's direction before it moves)
  double turn = 0.0;             ///< rad: the tangent's rotation about the axis since the start
};

class PathProgram {
 public:
  /// From p0, with arcs turning about the unit `axis` (the surface's outward normal), within
  /// cruise `speed` (m/s) and `acceleration` (m/s^2), both > 0. Throws InputError for a segment
  /// of zero length, an arc whose centre is off its plane or at its start, or bad limits.
  PathProgram(const Vec3& p0, const Vec3& axis, const std::vector<PathSegment>& segments,
              double speed, double acceleration);

  PathSample At(double t) const;  ///< t from the motion's start, clamped to [0, duration]
  double length() const { return length_; }
  double duration() const { return profile_.duration(); }
  /// The cruise window [t0, t1] (s): the profile at its peak speed (empty if it never cruises).
  double cruise_start() const { return cruise_start_; }
  double cruise_end() const { return cruise_end_; }
  const Vec3& end() const { return end_; }

 private:
  struct Piece {
    PathSegment::Kind kind;
    Vec3 start, dir;      // line: start and unit direction
    Vec3 center, radial;  // arc: centre and start - centre
    double radius = 0, angle = 0, length = 0, sigma0 = 0, turn0 = 0;
  };
  // Position, unit tangent and curvature vector at arclength sigma.
  void Geometry(double sigma, Vec3* p, Vec3* tangent, Vec3* curvature, double* turn) const;

  std::vector<Piece> pieces_;
  Vec3 axis_, end_;
  double length_ = 0, cruise_start_ = 0, cruise_end_ = 0;
  Profile profile_;
};

}  // namespace ftlab
