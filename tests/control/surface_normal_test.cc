// The surface normal estimator against hand-derived contacts: a sliding contact's force is
// F = -N n + f v/|v| with v tangent (n . v = 0), so removing the part along v leaves -N n.
#include "control/surface_normal.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ftlab {
namespace {

double Angle(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

TEST(SurfaceNormal, SlidingForceWithoutFrictionIsTheNormal) {
  const Vec3 n = Vec3(-1, 0.3, 0.2).normalized();
  const Vec3 v = n.cross(Vec3(0.1, 0.2, 1)).normalized() * 0.03;  // tangent: v . n = 0
  for (double f : {0.0, 6.5, -3.0, 40.0}) {  // any friction along the slip, Coulomb or viscous
    const Vec3 F = -20.0 * n + f * v.normalized();
    const Vec3 m = NormalFromSlidingForce(F, v);
    EXPECT_NEAR((m - n).norm(), 0, 1e-12) << "f = " << f;
  }
}

TEST(SurfaceNormal, HoldsWhileSlowOrUnloaded) {
  SurfaceNormalOptions o;
  o.time_constant = 0.0;  // (0, 10] in scenarios; here: no filtering
  const Vec3 n0 = -Vec3::UnitX(), tilted = Vec3(-1, 0.2, 0).normalized();
  SurfaceNormalEstimator slow(n0, o);
  for (int k = 0; k < 100; ++k) slow.Update(-20.0 * tilted, Vec3(0, 0.001, 0), 1e-3);  // < 2 mm/s
  EXPECT_EQ(slow.normal(), n0);
  EXPECT_FALSE(slow.updated());
  SurfaceNormalEstimator unloaded(n0, o);
  for (int k = 0; k < 100; ++k) unloaded.Update(-0.5 * tilted, Vec3(0, 0.02, 0), 1e-3);  // < 1 N
  EXPECT_EQ(unloaded.normal(), n0);
  // Fast and loaded, but its program stands still: a tool that sticks and sways has a velocity
  // its friction does not follow, so the estimate holds; once it is moving, the same sample
  // turns it towards the tilt (tau 0: no filter; n0 + (m - (m.n0) n0), normalised).
  const Vec3 across = Vec3(-1, 0, 0.2).normalized();  // tilted across the velocity (y)
  SurfaceNormalEstimator standing(n0, o);
  for (int k = 0; k < 100; ++k) standing.Update(-20.0 * across, Vec3(0, 0.02, 0), 1e-3, false);
  EXPECT_EQ(standing.normal(), n0);
  EXPECT_FALSE(standing.updated());
  standing.Update(-20.0 * across, Vec3(0, 0.02, 0), 1e-3, true);
  EXPECT_TRUE(standing.updated());
  const Vec3 expect = (n0 + across - across.dot(n0) * n0).normalized();
  EXPECT_NEAR((standing.normal() - expect).norm(), 0, 1e-12);
}

// A tool sliding at constant speed round a circle of radius R (the dome's great circle): the
// normal turns at V / R. The second-order tracker follows it with no lag and learns the
// curvature 1/R; the friction (a third of the normal force) never shows.
TEST(SurfaceNormal, FollowsConstantCurvatureWithoutLag) {
  const double R = 0.15, V = 0.02, N = 20, f = 6.5, dt = 1e-3;
  auto normal = [&](double t) {  // outward, turning about z
    const double th = V * t / R;
    return Vec3(-std::cos(th), std::sin(th), 0);
  };
  SurfaceNormalOptions o;  // tau = 0.1 s
  SurfaceNormalEstimator est(normal(0), o);
  double worst_late = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * dt;
    const Vec3 n = normal(t), tangent = Vec3::UnitZ().cross(n);  // d n / d theta direction
    const Vec3 v = V * tangent;
    ASSERT_NEAR(n.dot(v), 0, 1e-15);
    est.Update(-N * n + f * tangent, v, dt);
    if (t >= 2.0) worst_late = std::max(worst_late, Angle(est.normal(), n));
  }
  EXPECT_LT(worst_late, 1e-6);  // rad (measured 2.1e-8); a first-order filter of tau lags V tau / R = 0.013
  EXPECT_NEAR(est.curvature().norm(), 1 / R, 0.01 / R);
  std::printf("constant curvature: worst angle after 2 s %.3g rad, curvature %.5f 1/m\n",
              worst_late, est.curvature().norm());
}

TEST(SurfaceNormal, KeptInTheSectionPlane) {
  SurfaceNormalOptions o;
  o.plane = Vec3::UnitZ();
  const Vec3 n0 = -Vec3::UnitX();
  SurfaceNormalEstimator est(n0, o);
  const Vec3 n = Vec3(-1, 0.1, 0.05).normalized();  // tilted across the plane too
  const Vec3 v = n.cross(Vec3::UnitZ()).normalized() * 0.02;
  for (int k = 0; k < 3000; ++k) est.Update(-20.0 * n + 5.0 * v.normalized(), v, 1e-3);
  EXPECT_NEAR(est.normal().z(), 0, 1e-12);
  const Vec3 in_plane = Vec3(n.x(), n.y(), 0).normalized();
  EXPECT_LT(Angle(est.normal(), in_plane), 1e-6);
}

}  // namespace
}  // namespace ftlab
