// The command layer: the options' checks that the CLI and the Python module share, and results
// against independent references (a known rotation; the arm's own forward kinematics).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>

#include "commands/ik_command.h"
#include "commands/orient_command.h"
#include "common/errors.h"
#include "ik/ik_solver.h"
#include "model/arm_model.h"
#include "test_util.h"

namespace ftlab {
namespace {

IkCommandOptions ValidIk() {
  IkCommandOptions o;
  o.model = test::SourcePath("mjcf/arm6.xml");
  o.site = "tcp";
  o.position = {0.5, 0.1, 0.3};
  o.form = "rpy";
  o.values = {0, 85, 0};
  o.degrees = true;
  return o;
}

TEST(IkCommand, IsValidNamesTheOptionAndTheValue) {
  std::string why;
  EXPECT_TRUE(ValidIk().IsValid(&why)) << why;
  struct Case {
    std::function<void(IkCommandOptions*)> bad;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {[](IkCommandOptions* o) {
         o->position = {0.5, 0.1};
       },
       "ik: pos needs 3 values (x, y, z in m), got 2"},
      {[](IkCommandOptions* o) { o->position[1] = NAN; }, "ik: pos has a non-finite value"},
      {[](IkCommandOptions* o) {
         o->seed = {0, 0, 0, 0, 0};
       },
       "ik: seed needs 6 joint values, got 5"},
      {[](IkCommandOptions* o) { o->seed = {0, 0, 0, 0, 0, INFINITY}; },
       "ik: seed has a non-finite value"},
      {[](IkCommandOptions* o) { o->values[0] = NAN; }, "ik: orient has a non-finite value"},
      {[](IkCommandOptions* o) { o->budget_ms = 0; },
       "ik: budget_ms 0.000000: expected a number > 0"},
  };
  for (const Case& c : cases) {
    IkCommandOptions o = ValidIk();
    c.bad(&o);
    EXPECT_FALSE(o.IsValid(&why));
    EXPECT_NE(why.find(c.expect), std::string::npos) << why;
    try {
      RunIkCommand(o);
      ADD_FAILURE() << c.expect;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), why);  // the run refuses with IsValid's line
    }
  }
}

TEST(IkCommand, ThePoseOfKnownJointsIsReachedAgain) {
  // The target is the arm's own forward kinematics (MuJoCo's) at known joints.
  ArmNames names;
  names.mjcf = test::SourcePath("mjcf/arm6.xml");
  names.tcp_site = "tcp";
  const ArmModel arm = ArmModel::Load(names);
  IkSolver fk(arm);
  Vec6 q;
  q << 0.2, -1.3, 1.6, -1.9, -1.4, 0.3;
  Vec3 p;
  Mat3 R;
  fk.Fk(q, &p, &R);
  const Eigen::Quaterniond quat(R);
  IkCommandOptions o = ValidIk();
  o.position = {p.x(), p.y(), p.z()};
  o.form = "quat";
  o.values = {quat.w(), quat.x(), quat.y(), quat.z()};
  o.degrees = false;
  const IkCommandResult r = RunIkCommand(o);
  ASSERT_TRUE(r.result.converged) << r.result.message;
  Vec3 p_back;
  Mat3 R_back;
  fk.Fk(r.result.q, &p_back, &R_back);
  EXPECT_LT((p_back - p).norm(), 1e-6);
  EXPECT_LT((R_back - R).norm(), 1e-5);
  EXPECT_EQ(r.json["converged"], true);
  EXPECT_NE(r.BriefReport().find("converged"), std::string::npos);
}

TEST(OrientCommand, AQuarterTurnAboutZIsTheKnownQuaternion) {
  OrientCommandOptions o;
  o.from = "rpy";
  o.values = {0, 0, 90};
  o.degrees = true;
  const nlohmann::json j = RunOrientCommand(o);
  const auto quat = j.at("quat");
  ASSERT_EQ(quat.size(), 4u);
  EXPECT_NEAR(quat[0].get<double>(), std::sqrt(0.5), 1e-12);  // w
  EXPECT_NEAR(quat[3].get<double>(), std::sqrt(0.5), 1e-12);  // z
  o.values[2] = NAN;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(RunOrientCommand(o), InputError);
  o.values[2] = 90;
  o.from = "rpyy";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(RunOrientCommand(o), InputError);
}

}  // namespace
}  // namespace ftlab
