#include "orientation/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ftlab {
namespace {

constexpr double kTol = 1e-12;
constexpr double kRoundTripTol = 1e-10;
const double kDeg = M_PI / 180.0;
const char* kProper[] = {"xyx", "xzx", "yxy", "yzy", "zxz", "zyz"};
const char* kCardan[] = {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"};

Mat3 RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

TEST(Rpy, NinetyDegreesAboutEachAxisByHand) {
  Mat3 rx, ry, rz;
  rx << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // y -> z
  ry << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // z -> x
  rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // x -> y
  EXPECT_TRUE(RpyToMatrix({90 * kDeg, 0, 0}).isApprox(rx, kTol));
  EXPECT_TRUE(RpyToMatrix({0, 90 * kDeg, 0}).isApprox(ry, kTol));
  EXPECT_TRUE(RpyToMatrix({0, 0, 90 * kDeg}).isApprox(rz, kTol));
}

TEST(Rpy, SeedStartPoseByHand) {
  // RPY(45, 45, 45): R = [[cy cp, cy sp sr - sy cr, cy sp cr + sy sr], [sy cp, sy sp sr + cy cr,
  // sy sp cr - cy sr], [-sp, cp sr, cp cr]] with every sine and cosine = k = sqrt(2)/2.
  const double k = std::sqrt(0.5), k2 = 0.5, k3 = k * 0.5;
  Mat3 expected;
  expected << k2, k3 - k2, k3 + k2, k2, k3 + k2, k3 - k2, -k, k2, k2;
  const Mat3 R = RpyToMatrix(Vec3::Constant(45 * kDeg));
  EXPECT_TRUE(R.isApprox(expected, kTol)) << R;
  EXPECT_TRUE(MatrixToRpy(expected).isApprox(Vec3::Constant(45 * kDeg), kTol));
}

TEST(Rpy, SeedContactPoseByHand) {
  // RPY(0, 85, 0) = Ry(85): the approach axis a = (sin 85, 0, cos 85), close to the RPY lock.
  const Mat3 R = RpyToMatrix({0, 85 * kDeg, 0});
  EXPECT_NEAR(R(0, 2), std::sin(85 * kDeg), kTol);
  EXPECT_NEAR(R(2, 2), std::cos(85 * kDeg), kTol);
  EXPECT_NEAR(R(2, 0), -std::sin(85 * kDeg), kTol);
  bool lock = true;
  EXPECT_TRUE(MatrixToRpy(R, &lock).isApprox(Vec3(0, 85 * kDeg, 0), kTol));
  EXPECT_FALSE(lock);
}

TEST(Rpy, NearGimbalLockStaysAccurate) {
  for (double pitch_deg : {85.0, 89.0, 89.9, 89.999, 89.99999, -89.9}) {
    const Vec3 rpy(0.4, pitch_deg * kDeg, -1.1);
    const Mat3 R = RpyToMatrix(rpy);
    bool lock = true;
    const Vec3 back = MatrixToRpy(R, &lock);
    EXPECT_FALSE(lock) << pitch_deg;
    EXPECT_LT(RotationDistance(RpyToMatrix(back), R), 1e-14) << pitch_deg;
    // The angles themselves: accurate to ~eps / cos(pitch).
    const double tol = 1e-15 / std::cos(pitch_deg * kDeg) * 10;
    EXPECT_NEAR(back.x(), rpy.x(), tol) << pitch_deg;
    EXPECT_NEAR(back.z(), rpy.z(), tol) << pitch_deg;
  }
}

TEST(Rpy, GimbalLockGivesCanonicalSolution) {
  // At pitch = 90 deg only roll - yaw is defined (R = Rz(y) Ry(90) Rx(r) depends on r - y).
  const Mat3 R = RpyToMatrix({0.5, M_PI / 2, 0.2});
  bool lock = false;
  const Vec3 rpy = MatrixToRpy(R, &lock);
  EXPECT_TRUE(lock);
  EXPECT_DOUBLE_EQ(rpy.z(), 0.0);             // canonical: third angle (yaw) = 0
  EXPECT_NEAR(rpy.x(), 0.3, 1e-9);            // roll carries roll - yaw
  EXPECT_NEAR(rpy.y(), M_PI / 2, 1e-9);
  EXPECT_LT(RotationDistance(RpyToMatrix(rpy), R), 1e-9);
}

TEST(Euler, IntrinsicConventionMatchesEigen) {
  // Eigen documents R = AngleAxis(e0, a) * AngleAxis(e1, b) * AngleAxis(e2, c): intrinsic.
  std::mt19937_64 rng(7);
  for (const char* const* list : {kProper, kCardan}) {
    for (int s = 0; s < 6; ++s) {
      const EulerSequence seq = EulerSequence::Parse(list[s], false);
      for (int n = 0; n < 50; ++n) {
        const Mat3 R = RandomRotation(rng);
        const Vec3 e = R.eulerAngles(seq.axis[0], seq.axis[1], seq.axis[2]);
        EXPECT_LT(RotationDistance(EulerToMatrix(e, seq), R), 1e-12) << list[s];
      }
    }
  }
}

TEST(Euler, ExtrinsicIsReversedIntrinsic) {
  const Vec3 t(0.3, -0.7, 1.9);
  const Mat3 ext = EulerToMatrix(t, EulerSequence::Parse("zyx", true));
  EXPECT_TRUE(ext.isApprox(AxisRotation(0, t[2]) * AxisRotation(1, t[1]) * AxisRotation(2, t[0]),
                           kTol));
  const Mat3 zyz = EulerToMatrix({0.1, 0.2, 0.3}, EulerSequence::Parse("zyz", false));
  EXPECT_TRUE(zyz.isApprox(AxisRotation(2, 0.1) * AxisRotation(1, 0.2) * AxisRotation(2, 0.3), kTol));
}

TEST(Euler, RoundTripsAllTwelveSequencesBothConventions) {
  std::mt19937_64 rng(42);
  for (bool extrinsic : {false, true}) {
    for (const char* const* list : {kProper, kCardan}) {
      for (int s = 0; s < 6; ++s) {
        const EulerSequence seq = EulerSequence::Parse(list[s], extrinsic);
        for (int n = 0; n < 2000; ++n) {
          const Mat3 R = RandomRotation(rng);
          const Vec3 a = MatrixToEuler(R, seq);
          ASSERT_LT(RotationDistance(EulerToMatrix(a, seq), R), kRoundTripTol)
              << seq.name() << (extrinsic ? " ext" : " int");
          // Documented ranges.
          ASSERT_LE(std::abs(a[0]), M_PI);
          ASSERT_LE(std::abs(a[2]), M_PI);
          if (seq.proper()) {
            ASSERT_GE(a[1], 0.0);
            ASSERT_LE(a[1], M_PI);
          } else {
            ASSERT_LE(std::abs(a[1]), M_PI / 2);
          }
        }
      }
    }
  }
}

TEST(Euler, AnglesInRangeComeBackExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> outer(-3.1, 3.1), mid_p(0.05, 3.09), mid_c(-1.52, 1.52);
  for (bool extrinsic : {false, true}) {
    for (const char* const* list : {kProper, kCardan}) {
      for (int s = 0; s < 6; ++s) {
        const EulerSequence seq = EulerSequence::Parse(list[s], extrinsic);
        for (int n = 0; n < 500; ++n) {
          const Vec3 a(outer(rng), seq.proper() ? mid_p(rng) : mid_c(rng), outer(rng));
          ASSERT_TRUE(MatrixToEuler(EulerToMatrix(a, seq), seq).isApprox(a, 1e-9)) << seq.name();
        }
      }
    }
  }
}

TEST(Euler, GimbalLockEverySequence) {
  for (bool extrinsic : {false, true}) {
    for (const char* const* list : {kProper, kCardan}) {
      for (int s = 0; s < 6; ++s) {
        const EulerSequence seq = EulerSequence::Parse(list[s], extrinsic);
        const double locks_proper[] = {0.0, M_PI};
        const double locks_cardan[] = {M_PI / 2, -M_PI / 2};
        for (double mid : seq.proper() ? locks_proper : locks_cardan) {
          const Mat3 R = EulerToMatrix({0.7, mid, -0.4}, seq);
          bool lock = false;
          const Vec3 a = MatrixToEuler(R, seq, &lock);
          EXPECT_TRUE(lock) << seq.name() << " " << mid;
          EXPECT_EQ(a[2], 0.0) << seq.name();
          EXPECT_LT(RotationDistance(EulerToMatrix(a, seq), R), 1e-9) << seq.name() << " " << mid;
        }
      }
    }
  }
}

TEST(Forms, EveryFormRoundTripsThroughEveryOther) {
  std::mt19937_64 rng(11);
  std::vector<OrientationForm> forms;
  for (const auto& name : OrientationForm::AllNames()) {
    forms.push_back(OrientationForm::Parse(name, false));
    if (name.find('-') != std::string::npos && name != "axis-angle") {
      forms.push_back(OrientationForm::Parse(name, true));
    }
  }
  ASSERT_EQ(forms.size(), 5u + 12u * 2u);
  for (int n = 0; n < 300; ++n) {
    const Mat3 R = RandomRotation(rng);
    for (const auto& from : forms) {
      for (bool deg : {false, true}) {
        const Mat3 R1 = FormToMatrix(from, MatrixToForm(from, R, deg), deg);
        ASSERT_LT(RotationDistance(R1, R), kRoundTripTol) << from.name();
        for (const auto& to : forms) {  // from -> matrix -> to -> matrix
          ASSERT_LT(RotationDistance(FormToMatrix(to, MatrixToForm(to, R1, deg), deg), R),
                    kRoundTripTol)
              << from.name() << " -> " << to.name();
        }
      }
    }
  }
}

TEST(Forms, OaAndAxisAngleByHand) {
  // Tool pointing down (a = -z) with o = +y: n = o x a = (1,0,0) x ... = y x -z = -x.
  const Mat3 R = OaToMatrix({0, 1, 0}, {0, 0, -1});
  EXPECT_TRUE(R.col(0).isApprox(Vec3(-1, 0, 0), kTol));
  // That is 180 deg about y: theta = pi, Vc = (0, 1, 0).
  double theta;
  Vec3 axis;
  MatrixToAxisAngle(R, &theta, &axis);
  EXPECT_NEAR(theta, M_PI, 1e-12);
  EXPECT_TRUE(axis.isApprox(Vec3(0, 1, 0), 1e-12));
  // 120 deg about (1,1,1)/sqrt(3) permutes the axes: x -> y -> z.
  Mat3 perm;
  perm << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  EXPECT_TRUE(AxisAngleToMatrix(120 * kDeg, Vec3(1, 1, 1).normalized()).isApprox(perm, kTol));
  MatrixToAxisAngle(Mat3::Identity(), &theta, &axis);
  EXPECT_EQ(theta, 0.0);
  EXPECT_EQ(axis, Vec3::UnitZ());  // documented convention
  // Quaternion of 90 deg about z: (cos 45, 0, 0, sin 45).
  const Eigen::Vector4d q = MatrixToQuat(RpyToMatrix({0, 0, 90 * kDeg}));
  EXPECT_TRUE(q.isApprox(Eigen::Vector4d(std::sqrt(0.5), 0, 0, std::sqrt(0.5)), kTol));
}

TEST(Forms, AxisAngleAtPiHasCanonicalSign) {
  for (const Vec3& axis : {Vec3(0, -1, 0), Vec3(-1, 2, 2).normalized(), Vec3(0, 0.6, -0.8)}) {
    double theta;
    Vec3 back;
    MatrixToAxisAngle(AxisAngleToMatrix(M_PI, axis), &theta, &back);
    EXPECT_NEAR(theta, M_PI, 1e-9);
    EXPECT_TRUE(back.isApprox(axis, 1e-9) || back.isApprox(-axis, 1e-9));
    const int first = std::abs(back.x()) > 1e-12 ? 0 : (std::abs(back.y()) > 1e-12 ? 1 : 2);
    EXPECT_GT(back[first], 0.0);
  }
}

TEST(Forms, InvalidInputsRejected) {
  EXPECT_THROW(OaToMatrix({0, 1.1, 0}, {0, 0, 1}), OrientationError);   // non-unit o
  EXPECT_THROW(OaToMatrix({0, 1, 0}, {0, 0.6, 0.8}), OrientationError);  // not orthogonal
  EXPECT_THROW(AxisAngleToMatrix(1.0, {1, 1, 0}), OrientationError);    // non-unit axis
  EXPECT_THROW(QuatToMatrix({1, 1, 0, 0}), OrientationError);
  EXPECT_THROW(FormToMatrix(OrientationForm::Parse("matrix"), {1, 0, 0, 0, 1, 0, 0, 0, -1}, false),
               OrientationError);  // det -1
  EXPECT_THROW(FormToMatrix(OrientationForm::Parse("rpy"), {1, 2}, false), OrientationError);
  EXPECT_THROW(FormToMatrix(OrientationForm::Parse("rpy"), {1, NAN, 0}, false), OrientationError);
  EXPECT_THROW(OrientationForm::Parse("euler-xyz"), OrientationError);  // not proper
  EXPECT_THROW(OrientationForm::Parse("cardan-zyz"), OrientationError);
  EXPECT_THROW(OrientationForm::Parse("euler-xxy"), OrientationError);
  EXPECT_THROW(OrientationForm::Parse("ypr"), OrientationError);
  try {
    OaToMatrix({0, 1, 0}, {0, 0.6, 0.8});
  } catch (const OrientationError& e) {
    EXPECT_NE(std::string(e.what()).find("not orthogonal"), std::string::npos);
  }
  // Slightly off inputs (within tolerance) are accepted and re-orthonormalised.
  const Mat3 R = OaToMatrix({0, 1, 1e-8}, {0, 0, 1});
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-15);
}

TEST(So3, LeftJacobianInverseMatchesFiniteDifferences) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n;
  for (int k = 0; k < 50; ++k) {
    Vec3 phi(n(rng), n(rng), n(rng));
    phi *= (0.05 + 3.0 * k / 50.0) / phi.norm();  // |phi| from 0.05 to ~3.05 (near pi)
    const Mat3 R = RotationVectorToMatrix(phi);
    const Vec3 omega(n(rng), n(rng), n(rng));
    const double h = 1e-6;
    const Vec3 dphi = (MatrixToRotationVector(RotationVectorToMatrix(h * omega) * R) -
                       MatrixToRotationVector(RotationVectorToMatrix(-h * omega) * R)) /
                      (2 * h);
    EXPECT_LT((SO3LeftJacobianInverse(phi) * omega - dphi).norm(), 1e-6 * (1 + dphi.norm()));
  }
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// The cone direction by hand: on the normal at 0, towards the reference at 90 deg, towards
// n x r at azimuth 90 deg; Fig. 4's force, a of RPY(0, 85, 0), is 5 deg off the face's normal x
// towards z; the reference only counts across the normal; bad cones are refused.
TEST(ConeDirection, ByHandAndAgainstFig4sRpy) {
  const Vec3 n(2, 0, 0), r(0, 0, 1);
  EXPECT_NEAR((ConeDirection(n, r, 0, 1.0) - Vec3(1, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((ConeDirection(n, r, M_PI / 2, 0) - Vec3(0, 0, 1)).norm(), 0, 1e-15);
  EXPECT_NEAR((ConeDirection(n, r, M_PI / 2, M_PI / 2) - Vec3(0, -1, 0)).norm(), 0, 1e-15);  // x cross z = -y
  const double d = M_PI / 180;
  const Vec3 a = RpyToMatrix(Vec3(0, 85 * d, 0)).col(2);
  EXPECT_NEAR((ConeDirection(n, r, 5 * d, 0) - a).norm(), 0, 1e-15);
  EXPECT_NEAR((ConeDirection(n, Vec3(3, 0, 1), 5 * d, 0) - a).norm(), 0, 1e-15);
  for (double az : {0.3, 1.7, -2.2}) {
    const Vec3 v = ConeDirection(n, r, 20 * d, az);
    EXPECT_NEAR(v.norm(), 1.0, 1e-15);
    EXPECT_NEAR(std::acos(v.x()), 20 * d, 1e-12);  // the inclination from the normal
  }
  EXPECT_THROW(ConeDirection(Vec3::Zero(), r, 0.1, 0), OrientationError);
  EXPECT_THROW(ConeDirection(n, Vec3(-4, 0, 0), 0.1, 0), OrientationError);
  EXPECT_THROW(ConeDirection(n, r, NAN, 0), OrientationError);
}

}  // namespace
}  // namespace ftlab
