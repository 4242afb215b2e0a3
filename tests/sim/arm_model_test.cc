#include "model/arm_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "model/arm_state.h"
#include "test_util.h"

namespace ftlab {
namespace {

ArmNames ShippedNames() { return test::ShippedArm(); }

TEST(ArmModel, ShippedModelResolvesByName) {
  const ArmModel arm = ArmModel::Load(ShippedNames());
  const mjModel* m = arm.model();
  EXPECT_EQ(arm.joint_names(), (std::vector<std::string>{"shoulder_pan", "shoulder_lift", "elbow",
                                                          "wrist_1", "wrist_2", "wrist_3"}));
  for (int i = 0; i < kArmDof; ++i) EXPECT_EQ(m->jnt_type[arm.joint(i)], mjJNT_HINGE);
  EXPECT_EQ(arm.tcp_site(), mj_name2id(m, mjOBJ_SITE, "tcp"));
  EXPECT_EQ(std::string(mj_id2name(m, mjOBJ_BODY, arm.ft_body())), "ft_sensor");
  EXPECT_EQ(arm.torque_limit()[0], 150.0);
  EXPECT_EQ(arm.torque_limit()[5], 28.0);
  EXPECT_NEAR(arm.q_max()[2], M_PI, 1e-5);
  // Tool side of the sensor: sensor half 0.05 kg + tool 0.5 kg (the MJCF's numbers).
  EXPECT_NEAR(arm.tool_mass(), 0.55, 1e-12);
  // Reach about 0.85 m (UR5e): TCP distance from the shoulder with the arm stretched.
  MjDataPtr d = arm.MakeData();
  mj_kinematics(m, d.get());
  const Eigen::Vector3d tcp = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.tcp_site());
  EXPECT_GT(tcp.head<2>().norm(), 0.8);
  EXPECT_LT(tcp.head<2>().norm(), 1.3);
}

// Static FT reading at rest: the parent supports the tool-side subtree, so the sensor force is
// -m*g (up) in the site frame and the torque is (c - p_site) x (-m*g). The arm is held still by
// exactly its gravity torques (qacc = 0), so the reading is static.
void ExpectStaticReading(const Vec6& q) {
  const ArmModel arm = ArmModel::Load(ShippedNames());
  const mjModel* m = arm.model();
  MjDataPtr data = arm.MakeData();
  mjData* d = data.get();
  for (int i = 0; i < kArmDof; ++i) d->qpos[arm.qpos_adr(i)] = q[i];
  mj_forward(m, d);
  for (int i = 0; i < kArmDof; ++i) d->ctrl[arm.actuator(i)] = d->qfrc_bias[arm.dof_adr(i)];
  mj_forward(m, d);
  for (int i = 0; i < m->nv; ++i) ASSERT_NEAR(d->qacc[i], 0.0, 1e-8);

  // Hand-derived tool-side centre of mass in the ft_sensor body frame (from the MJCF inertials):
  // 0.05 kg at z = 0.008 and 0.5 kg at z = 0.016 + 0.05; the site is at z = 0.016.
  const double m_tool = 0.55;
  const double com_z = (0.05 * 0.008 + 0.5 * 0.066) / m_tool;
  const Mat3 R_WS = SiteRotation(d, arm.ft_site());  // site frame == ft_sensor body frame
  const Vec3 lever_W = R_WS * Vec3(0, 0, com_z - 0.016);
  const Vec3 support_W(0, 0, m_tool * 9.81);
  ArmState s;
  SenseArm(arm, d, &s);
  EXPECT_TRUE(s.f_S.isApprox(R_WS.transpose() * support_W, 1e-9)) << s.f_S.transpose();
  const Vec3 expected_tau = R_WS.transpose() * lever_W.cross(support_W);
  EXPECT_LT((s.tau_S - expected_tau).norm(), 1e-9) << s.tau_S.transpose();
  // In the base frame (the base is not rotated in arm6.xml): straight up.
  EXPECT_LT((s.f_B - support_W).norm(), 1e-9);
}

TEST(ArmModel, GravityOnlyReadingEqualsSubtreeWeightToolDown) {
  ExpectStaticReading((Vec6() << 0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0).finished());
}

TEST(ArmModel, GravityOnlyReadingEqualsSubtreeWeightToolTilted) {
  ExpectStaticReading((Vec6() << 0.3, -1.2, 1.4, -0.4, 0.7, 0.2).finished());
}

// Variants of the shipped MJCF, each with one thing wrong.
std::string ModelVariant(const std::string& from, const std::string& to) {
  std::string xml = test::ReadFile(test::SourcePath("mjcf/arm6.xml"));
  const size_t at = xml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  xml.replace(at, from.size(), to);
  return test::WriteFile(test::TempDir("model") + "/variant.xml", xml);
}

std::string LoadError(const ArmNames& n) {
  try {
    ArmModel::Load(n);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(ArmModel, RejectsBrokenModelsWithClearErrors) {
  ArmNames n = ShippedNames();
  n.mjcf = test::WriteFile(test::TempDir("model") + "/bad.xml", "<mujoco><worldbody><body>");
  EXPECT_NE(LoadError(n).find("bad.xml: cannot load MJCF"), std::string::npos);

  n.mjcf = ModelVariant("<torque name=\"ft_torque\" site=\"ft_site\"/>", "");
  EXPECT_NE(LoadError(n).find("torque sensor 'ft_torque' not found"), std::string::npos);

  // Sensor site on a jointed link: wrong readings, refused.
  n.mjcf = ModelVariant("<force name=\"ft_force\" site=\"ft_site\"/>\n    "
                        "<torque name=\"ft_torque\" site=\"ft_site\"/>",
                        "<force name=\"ft_force\" site=\"w3\"/>\n    "
                        "<torque name=\"ft_torque\" site=\"w3\"/>");
  {
    std::string xml = test::ReadFile(n.mjcf);
    xml.replace(xml.find("<joint name=\"wrist_3\" class=\"size1\"/>"), 0, "<site name=\"w3\"/>");
    test::WriteFile(n.mjcf, xml);
  }
  ArmNames on_link = n;
  on_link.ft_site = "w3";
  EXPECT_NE(LoadError(on_link).find("which has a joint"), std::string::npos) << LoadError(on_link);

  // A welded wrist: only 5 joints to the TCP.
  n = ShippedNames();
  n.mjcf = ModelVariant("<joint name=\"wrist_3\" class=\"size1\"/>", "");
  {
    std::string xml = test::ReadFile(n.mjcf);
    xml = std::regex_replace(xml, std::regex("<motor name=\"wrist_3\"[^>]*>"), "");
    xml = std::regex_replace(xml, std::regex("<keyframe>[^]*</keyframe>"), "");
    test::WriteFile(n.mjcf, xml);
  }
  EXPECT_NE(LoadError(n).find("expected 6 joints between the world and TCP site 'tcp', found 5"),
            std::string::npos)
      << LoadError(n);

  n = ShippedNames();
  n.mjcf = ModelVariant("<motor name=\"elbow\" joint=\"elbow\" class=\"size3\"/>", "");
  EXPECT_NE(LoadError(n).find("joint 'elbow' has no <motor> actuator"), std::string::npos);
}

}  // namespace
}  // namespace ftlab
