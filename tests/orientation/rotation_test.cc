#include "orientation/rotation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ftlab {
namespace {

constexpr double kTol = 1e-12;
const double kDeg = M_PI / 180.0;

TEST(Rpy, NinetyDegreesAboutEachAxisByHand) {
  // Rx(90): y -> z, z -> -y.
  Eigen::Matrix3d rx;
  rx << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_TRUE(RpyToMatrix({90 * kDeg, 0, 0}).isApprox(rx, kTol));
  Eigen::Matrix3d ry;  // Ry(90): z -> x, x -> -z.
  ry << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  EXPECT_TRUE(RpyToMatrix({0, 90 * kDeg, 0}).isApprox(ry, kTol));
  Eigen::Matrix3d rz;  // Rz(90): x -> y.
  rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_TRUE(RpyToMatrix({0, 0, 90 * kDeg}).isApprox(rz, kTol));
}

TEST(Rpy, SeedContactPoseByHand) {
  // RPY(0, 85, 0) = Ry(85 deg): the approach axis a = (sin 85, 0, cos 85).
  const Eigen::Matrix3d R = RpyToMatrix({0, 85 * kDeg, 0});
  EXPECT_NEAR(R(0, 2), std::sin(85 * kDeg), kTol);
  EXPECT_NEAR(R(2, 2), std::cos(85 * kDeg), kTol);
  EXPECT_NEAR(R(2, 0), -std::sin(85 * kDeg), kTol);
  const Eigen::Vector3d back = MatrixToRpy(R);
  EXPECT_NEAR(back.y(), 85 * kDeg, kTol);
  EXPECT_NEAR(back.x(), 0.0, kTol);
  EXPECT_NEAR(back.z(), 0.0, kTol);
}

TEST(Rpy, GimbalLockGivesCanonicalZeroRoll) {
  const Eigen::Matrix3d R = RpyToMatrix({0.3, M_PI / 2, 0.5});  // only yaw - roll = 0.2 defined
  const Eigen::Vector3d rpy = MatrixToRpy(R);
  EXPECT_DOUBLE_EQ(rpy.x(), 0.0);
  EXPECT_NEAR(rpy.y(), M_PI / 2, 1e-7);
  EXPECT_TRUE(RpyToMatrix(rpy).isApprox(R, 1e-12));
}

}  // namespace
}  // namespace ftlab
