#include "ik/ik_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "orientation/rotation.h"
#include "test_util.h"

namespace ftlab {
namespace {

constexpr double kPoseTol = 1e-6;  // m and rad, as the issue asks
const IkResidualForm kForms[] = {IkResidualForm::kOa, IkResidualForm::kAxisAngle,
                                 IkResidualForm::kRpy, IkResidualForm::kRotationVector};
const IkDerivatives kModes[] = {IkDerivatives::kJacobianFree, IkDerivatives::kAnalytic};

ArmModel Arm() { return ArmModel::Load(test::ShippedArm(false)); }

Vec6 RandomQ(const ArmModel& arm, std::mt19937_64& rng) {
  Vec6 q;
  for (int i = 0; i < kArmDof; ++i) {
    q[i] = std::uniform_real_distribution<double>(arm.q_min()[i], arm.q_max()[i])(rng);
  }
  return q;
}

// Standard-DH forward kinematics of the UR5e from UR's published parameters: the flange origin.
Vec3 Ur5eDhFlange(const Vec6& q) {
  const double a[6] = {0, -0.425, -0.3922, 0, 0, 0};
  const double d[6] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 6; ++i) {
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    Eigen::Matrix4d A;
    A << ct, -st * ca, st * sa, a[i] * ct, st, ct * ca, -ct * sa, a[i] * st, 0, sa, ca, d[i], 0, 0,
        0, 1;
    T = T * A;
  }
  return T.block<3, 1>(0, 3);
}

TEST(Kinematics, ModelMatchesUr5eDhParameters) {
  // The MJCF base frame may differ from UR's DH base by a rotation about z, so compare what is
  // invariant to it: the flange's distance from the base axis and its height.
  const ArmModel arm = Arm();
  MjDataPtr d = arm.MakeData();
  const int flange = mj_name2id(arm.model(), mjOBJ_BODY, "ft_sensor");
  std::mt19937_64 rng(1);
  for (int k = 0; k < 100; ++k) {
    const Vec6 q = RandomQ(arm, rng);
    for (int i = 0; i < kArmDof; ++i) d->qpos[arm.qpos_adr(i)] = q[i];
    mj_kinematics(arm.model(), d.get());
    const Vec3 p(d->xpos + 3 * flange);
    const Vec3 dh = Ur5eDhFlange(q);
    // Menagerie's body offsets round UR's DH values to the millimetre.
    EXPECT_NEAR(p.head<2>().norm(), dh.head<2>().norm(), 2e-3) << q.transpose();
    EXPECT_NEAR(p.z(), dh.z(), 2e-3) << q.transpose();
  }
}

TEST(Ik, AnalyticJacobianEqualsFiniteDifferences) {
  const ArmModel arm = Arm();
  IkSolver ik(arm);
  std::mt19937_64 rng(2);
  for (IkResidualForm form : kForms) {
    for (int k = 0; k < 30; ++k) {
      IkTarget target;
      Vec6 q_target = RandomQ(arm, rng);
      ik.Fk(q_target, &target.p_BT, &target.R_BT);
      // Evaluate near (not at) the target, where every form is smooth.
      Vec6 q = q_target + 0.2 * Vec6::Random();
      Eigen::VectorXd F;
      Eigen::MatrixXd J;
      ik.Residual(target, form, 0.2, q, &F, &J);
      Eigen::MatrixXd J_fd(F.size(), kArmDof);
      const double h = 1e-6;
      for (int i = 0; i < kArmDof; ++i) {
        Vec6 qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        Eigen::VectorXd Fp, Fm;
        ik.Residual(target, form, 0.2, qp, &Fp, nullptr);
        ik.Residual(target, form, 0.2, qm, &Fm, nullptr);
        J_fd.col(i) = (Fp - Fm) / (2 * h);
      }
      EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-6 * (1 + J.cwiseAbs().maxCoeff()))
          << IkResidualFormName(form) << "\n" << J << "\n\n" << J_fd;
    }
  }
}

TEST(Ik, ResidualSizesFollowTheSeed) {
  EXPECT_EQ(IkResidualSize(IkResidualForm::kOa), 9);
  EXPECT_EQ(IkResidualSize(IkResidualForm::kAxisAngle), 7);
  EXPECT_EQ(IkResidualSize(IkResidualForm::kRpy), 6);
  EXPECT_EQ(IkResidualSize(IkResidualForm::kRotationVector), 6);
}

void ExpectSolvesRandomTargets(bool unbounded_first, int count) {
  const ArmModel arm = Arm();
  IkSolver ik(arm);
  for (IkResidualForm form : kForms) {
    for (IkDerivatives mode : kModes) {
      std::mt19937_64 rng(3);
      IkOptions o;
      o.form = form;
      o.derivatives = mode;
      o.unbounded_first = unbounded_first;
      o.time_budget_s = 1.0;
      int failures = 0;
      for (int k = 0; k < count; ++k) {
        const Vec6 q_star = RandomQ(arm, rng);
        IkTarget target;
        ik.Fk(q_star, &target.p_BT, &target.R_BT);
        const IkResult r = ik.Solve(target, nullptr, o);
        // Independent check: forward kinematics of the answer against the target.
        Vec3 p;
        Mat3 R;
        ik.Fk(r.q, &p, &R);
        const bool ok = r.converged && (p - target.p_BT).norm() <= kPoseTol &&
                        RotationDistance(R, target.R_BT) <= kPoseTol &&
                        (r.q.array() >= arm.q_min().array()).all() &&
                        (r.q.array() <= arm.q_max().array()).all();
        if (!ok) ++failures;
        EXPECT_TRUE(ok) << IkResidualFormName(form) << "/" << IkDerivativesName(mode)
                        << " q* = " << q_star.transpose() << ": " << r.message;
      }
      EXPECT_EQ(failures, 0) << IkResidualFormName(form) << "/" << IkDerivativesName(mode);
    }
  }
}

TEST(Ik, SolvesRandomFkTargetsEveryFormAndMode) { ExpectSolvesRandomTargets(true, 60); }

TEST(Ik, SolvesRandomFkTargetsWithBoundedCeresOnly) { ExpectSolvesRandomTargets(false, 15); }

TEST(Ik, AxisAngleAtZeroAndPiAndRpyNearLock) {
  const ArmModel arm = Arm();
  IkSolver ik(arm);
  struct Case {
    const char* what;
    Vec3 p;
    Mat3 R;
  };
  const Case cases[] = {
      {"theta = pi (tool down: Rx(pi))", {0.4, 0.1, 0.35}, AxisRotation(0, M_PI)},
      {"theta = 0 (tool up)", {0.4, 0.1, 0.5}, Mat3::Identity()},
      {"seed contact pose RPY(0, 85, 0)", {0.5, 0.1, 0.35}, RpyToMatrix({0, 85 * M_PI / 180, 0})},
      {"RPY(0, 89.9, 0)", {0.5, 0.1, 0.35}, RpyToMatrix({0, 89.9 * M_PI / 180, 0})},
      {"RPY(30, 90, 10): at the lock", {0.5, 0.1, 0.35},
       RpyToMatrix({30 * M_PI / 180, M_PI / 2, 10 * M_PI / 180})},
  };
  for (const Case& c : cases) {
    for (IkResidualForm form : kForms) {
      for (IkDerivatives mode : kModes) {
        IkOptions o;
        o.form = form;
        o.derivatives = mode;
        o.time_budget_s = 1.0;
        const IkResult r = ik.Solve({c.p, c.R}, nullptr, o);
        EXPECT_TRUE(r.converged) << c.what << " " << IkResidualFormName(form) << "/"
                                 << IkDerivativesName(mode) << ": " << r.message;
      }
    }
  }
}

TEST(Ik, UnreachableTargetReportsBestPoseAndStops) {
  const ArmModel arm = Arm();
  IkSolver ik(arm);
  IkOptions o;
  o.time_budget_s = 0.05;
  o.max_restarts = 1000;
  IkTarget far;
  far.p_BT = Vec3(2.0, 0.0, 0.5);  // beyond the 0.85 m reach
  const IkResult r = ik.Solve(far, nullptr, o);
  EXPECT_FALSE(r.converged);
  EXPECT_LT(r.time_s, 0.5);  // budget respected, never a hang
  EXPECT_GT(r.restarts, 0);
  // Best pose: arm stretched toward the target, so the error is about 2 m minus the reach.
  EXPECT_GT(r.position_error_m, 0.9);
  EXPECT_LT(r.position_error_m, 1.3);
  EXPECT_NE(r.message.find("target not reached within the joint limits"), std::string::npos);
}

TEST(Ik, JointLimitsForbidAnExactSolution) {
  // A cell whose joints may move only +-0.3 rad around the home pose: a target made from a pose
  // far outside that box is out of bounds for every IK branch.
  std::string xml = test::ReadFile(test::SourcePath("mjcf/arm6.xml"));
  const Vec6 home = (Vec6() << 0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0).finished();
  const char* names[] = {"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"};
  for (int i = 0; i < kArmDof; ++i) {
    const std::string tag = "<joint name=\"" + std::string(names[i]) + "\"";
    const size_t at = xml.find(tag);
    ASSERT_NE(at, std::string::npos);
    xml.insert(at + tag.size(), " range=\"" + std::to_string(home[i] - 0.3) + " " +
                                    std::to_string(home[i] + 0.3) + "\"");
    // The later `range` of the elbow's own tag would be a duplicate attribute: drop it.
    if (i == 2) xml.replace(xml.find(" range=\"-3.14159 3.14159\""), 25, "");
  }
  ArmNames n;
  n.mjcf = test::WriteFile(test::TempDir("ik_limits") + "/limited.xml", xml);
  n.tcp_site = "tcp";
  const ArmModel arm = ArmModel::Load(n);
  IkSolver ik(arm);
  Vec6 q_star = home;
  q_star[0] = 1.0;  // shoulder 1 rad away: 0.7 rad beyond its limit
  IkTarget target;
  ik.Fk(q_star, &target.p_BT, &target.R_BT);
  IkOptions o;
  o.time_budget_s = 0.1;
  const IkResult r = ik.Solve(target, nullptr, o);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.at_upper[0]) << r.q.transpose();
  EXPECT_NEAR(r.q[0], 0.3, 1e-9);
  EXPECT_GT(r.position_error_m, 0.05);
  EXPECT_NE(r.message.find("shoulder_pan at upper limit"), std::string::npos) << r.message;
}

TEST(Ik, InvalidOptionsThrow) {
  const ArmModel arm = Arm();
  IkSolver ik(arm);
  IkOptions o;
  o.position_tolerance_m = 0;
  EXPECT_THROW(ik.Solve(IkTarget{}, nullptr, o), InputError);
  EXPECT_THROW(ParseIkResidualForm("euler"), InputError);
}

}  // namespace
}  // namespace ftlab
