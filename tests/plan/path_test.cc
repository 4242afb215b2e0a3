// The path program against its definition: endpoints and lengths derived by hand, velocity and
// acceleration against finite differences of the position, the limits, and bad input.
#include "plan/path.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"

namespace ftlab {
namespace {

PathSegment Line(const Vec3& d) { return {PathSegment::Kind::kLine, d, Vec3::Zero(), 0.0}; }
PathSegment Arc(const Vec3& c, double deg) {
  return {PathSegment::Kind::kArc, Vec3::Zero(), c, deg * M_PI / 180};
}

// On the top face (normal +z): 10 cm along +x, then a quarter circle of radius 5 cm turning left
// (centre 5 cm to the left, +y), then 3 cm along the new heading (+y).
PathProgram LineArcLine() {
  return PathProgram(Vec3(0.6, -0.1, 0.45), Vec3::UnitZ(),
                     {Line(Vec3(0.1, 0, 0)), Arc(Vec3(0, 0.05, 0), 90), Line(Vec3(0, 0.03, 0))},
                     0.02, 0.2);
}

TEST(PathProgram, EndpointsLengthsAndCruiseAreTheHandDerivedOnes) {
  const PathProgram p = LineArcLine();
  const double L = 0.1 + 0.05 * M_PI / 2 + 0.03;
  EXPECT_NEAR(p.length(), L, 1e-12);
  // Trapezoid: 0.1 s to reach 2 cm/s at 0.2 m/s^2 (1 mm), cruise, 0.1 s to stop.
  EXPECT_NEAR(p.duration(), L / 0.02 + 0.1, 1e-9);
  EXPECT_NEAR(p.cruise_start(), 0.1, 1e-12);
  EXPECT_NEAR(p.cruise_end(), p.duration() - 0.1, 1e-9);
  EXPECT_NEAR((p.At(0).p - Vec3(0.6, -0.1, 0.45)).norm(), 0, 1e-15);
  const Vec3 end(0.6 + 0.1 + 0.05, -0.1 + 0.05 + 0.03, 0.45);
  EXPECT_NEAR((p.end() - end).norm(), 0, 1e-12);
  EXPECT_NEAR((p.At(p.duration()).p - end).norm(), 0, 1e-12);
  EXPECT_NEAR((p.At(1e9).p - end).norm(), 0, 1e-12);  // clamped
  // The arc's midpoint: 45 deg around the centre (0.7, -0.05).
  const double sigma_mid = 0.1 + 0.05 * M_PI / 4;
  // Time of sigma_mid in cruise: 0.1 s accelerating covers 1 mm.
  const double t_mid = 0.1 + (sigma_mid - 0.001) / 0.02;
  const PathSample mid = p.At(t_mid);
  EXPECT_NEAR(mid.sigma, sigma_mid, 1e-12);
  const Vec3 centre(0.7, -0.05, 0.45);
  EXPECT_NEAR((mid.p - (centre + 0.05 * Vec3(std::sin(M_PI / 4), -std::cos(M_PI / 4), 0))).norm(), 0, 1e-12);
  EXPECT_NEAR(mid.turn, M_PI / 4, 1e-12);
  EXPECT_NEAR((mid.tangent - Vec3(std::cos(M_PI / 4), std::sin(M_PI / 4), 0)).norm(), 0, 1e-12);
  // Centripetal acceleration v^2 / R towards the centre.
  EXPECT_NEAR((mid.a - 0.02 * 0.02 / 0.05 * (centre - mid.p).normalized()).norm(), 0, 1e-12);
  // The turn at the end is the arc's 90 deg, in the plane: z never changes.
  EXPECT_NEAR(p.At(p.duration()).turn, M_PI / 2, 1e-12);
  for (double t = 0; t < p.duration(); t += 0.01) EXPECT_NEAR(p.At(t).p.z(), 0.45, 1e-15);
}

TEST(PathProgram, VelocityAndAccelerationAreTheDerivativesOfThePosition) {
  const PathProgram p = LineArcLine();
  const double h = 1e-5;
  double vmax = 0, amax_t = 0;
  for (double t = 0.013; t < p.duration(); t += 0.0371) {
    const PathSample s = p.At(t);
    const Vec3 fd_v = (p.At(t + h).p - p.At(t - h).p) / (2 * h);
    EXPECT_NEAR((fd_v - s.v).norm(), 0, 1e-7) << "t " << t;
    // Away from the profile's and the pieces' kinks (acceleration jumps there).
    const bool kink = std::abs(t - 0.1) < 2 * h || std::abs(t - p.cruise_end()) < 2 * h;
    if (!kink) {
      const Vec3 fd_a = (p.At(t + h).v - p.At(t - h).v) / (2 * h);
      EXPECT_NEAR((fd_a - s.a).norm(), 0, 1e-4) << "t " << t;
    }
    EXPECT_NEAR(s.v.norm(), s.speed, 1e-15);
    vmax = std::max(vmax, s.speed);
    amax_t = std::max(amax_t, std::abs(s.a.dot(s.tangent)));
  }
  EXPECT_LE(vmax, 0.02 * (1 + 1e-12));
  EXPECT_GT(vmax, 0.02 * (1 - 1e-12));
  EXPECT_LE(amax_t, 0.2 * (1 + 1e-9));
  // At rest at both ends.
  EXPECT_EQ(p.At(0).speed, 0.0);
  EXPECT_EQ(p.At(p.duration()).speed, 0.0);
}

TEST(PathProgram, ClockwiseArcsAndShortPathsThatNeverCruise) {
  // A half circle turning right (negative angle about +z): ends 2R to the right, tangent reversed.
  const PathProgram p(Vec3::Zero(), Vec3::UnitZ(), {Arc(Vec3(0, -0.02, 0), -180)}, 0.05, 0.5);
  EXPECT_NEAR((p.end() - Vec3(0, -0.04, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((p.At(p.duration()).tangent - Vec3(-1, 0, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR(p.At(p.duration()).turn, -M_PI, 1e-12);
  // 1 mm at 2 cm/s and 0.2 m/s^2 is triangular: no cruise window.
  const PathProgram s(Vec3::Zero(), Vec3::UnitZ(), {Line(Vec3(0.001, 0, 0))}, 0.02, 0.2);
  EXPECT_EQ(s.cruise_start(), s.cruise_end());
  EXPECT_NEAR(s.duration(), 2 * std::sqrt(0.001 / 0.2), 1e-12);
}

TEST(PathProgram, BadSegmentsAreInputErrors) {
  const Vec3 z = Vec3::UnitZ();
  EXPECT_THROW(PathProgram(Vec3::Zero(), z, {}, 0.02, 0.2), InputError);
  EXPECT_THROW(PathProgram(Vec3::Zero(), z, {Line(Vec3::Zero())}, 0.02, 0.2), InputError);
  EXPECT_THROW(PathProgram(Vec3::Zero(), z, {Arc(Vec3(0, 0, 0.05), 90)}, 0.02, 0.2), InputError);
  EXPECT_THROW(PathProgram(Vec3::Zero(), z, {Arc(Vec3::Zero(), 90)}, 0.02, 0.2), InputError);
  EXPECT_THROW(PathProgram(Vec3::Zero(), z, {Arc(Vec3(0.05, 0, 0), 0)}, 0.02, 0.2), InputError);
  EXPECT_THROW(PathProgram(Vec3::Zero(), z, {Line(Vec3(0.1, 0, 0))}, 0.0, 0.2), InputError);
}

}  // namespace
}  // namespace ftlab
