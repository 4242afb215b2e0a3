// The Force-Torque Sensor stage (sim/feedback) against physics: known wrenches, a static contact
// (mj_contactForce), the TCP Jacobian against finite differences, and statics with a weld.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "control/ft_feedback.h"
#include "ik/ik_solver.h"
#include "orientation/rotation.h"
#include "model/arm_model.h"
#include "model/arm_state.h"
#include "sim/contact_stage.h"
#include "sim/feedback.h"
#include "test_util.h"

namespace ftlab {
namespace {

ArmModel Arm() { return ArmModel::Load(test::ShippedArm()); }

// The arm at the fig. 4 contact pose (TCP 2 mm before the face, tool along a = RPY(0,85,0)).
Vec6 ContactPoseQ(const ArmModel& arm, double x) {
  IkSolver ik(arm);
  const Vec6 seed = (Vec6() << -0.44, -1.73, 2.27, -0.65, 1.12, -1.54).finished();
  const IkResult r = ik.Solve({Vec3(x, 0.0, 0.30), RpyToMatrix({0, 85 * M_PI / 180, 0})}, &seed,
                              IkOptions());
  EXPECT_TRUE(r.converged);
  return r.q;
}

struct Probe {
  Mat6 J;          // TCP Jacobian (linear; angular), in B (= world for arm6)
  Wrench sensor;   // tool on environment from the FT sensor, about the TCP
  Wrench computed; // eq. 12 from the applied joint torques
  Wrench truth;    // the referee (sim/contact_stage): contacts' and fixture's
};

// The run's own Force-Torque Sensor stage (an ideal sensor: no bias, noise or filter).
Probe Measure(const ArmModel& arm, const mjModel* m, mjData* d, const Vec6& tau) {
  FeedbackStage stage(arm, FtSensorSpec{}, /*weld_fixture=*/false);
  ContactStage contacts(arm, m);
  ContactReading contact;
  Wrench truth;
  contacts.Measure(m, d, &contact, &truth);
  ArmState s;
  SenseArm(arm, d, &s);
  FtFeedback fb;
  stage.Capture(d);
  stage.Compute(m, d, s, tau, truth, 0.0, 1e-3, &fb);
  return {fb.J, fb.sensor, fb.computed, fb.truth};
}

double Diff(const Wrench& a, const Vec3& f, const Vec3& t) { return (a.f - f).norm() + (a.t - t).norm(); }

TEST(FtPhysics, TcpJacobianMatchesFiniteDifferencesOfFk) {
  const ArmModel arm = Arm();
  IkSolver ik(arm);
  const mjModel* m = arm.model();
  MjDataPtr d = arm.MakeData();
  const Vec6 q = (Vec6() << 0.3, -1.2, 1.4, -0.4, 0.7, 0.2).finished();
  for (int i = 0; i < 6; ++i) d->qpos[arm.qpos_adr(i)] = q[i];
  mj_forward(m, d.get());
  std::vector<mjtNum> jp(3 * m->nv), jr(3 * m->nv);
  mj_jacSite(m, d.get(), jp.data(), jr.data(), arm.tcp_site());
  Vec3 p0;
  Mat3 R0;
  ik.Fk(q, &p0, &R0);
  for (int i = 0; i < 6; ++i) {
    const double h = 1e-7;
    Vec6 qh = q;
    qh[i] += h;
    Vec3 p;
    Mat3 R;
    ik.Fk(qh, &p, &R);
    const Vec3 v = (p - p0) / h, w = MatrixToRotationVector(R * R0.transpose()) / h;
    const int c = arm.dof_adr(i);
    EXPECT_LT((v - Vec3(jp[c], jp[m->nv + c], jp[2 * m->nv + c])).norm(), 1e-5);
    EXPECT_LT((w - Vec3(jr[c], jr[m->nv + c], jr[2 * m->nv + c])).norm(), 1e-5);
  }
}

TEST(FtPhysics, KnownWrenchAppliedToTheToolIsRecovered) {
  const ArmModel arm = Arm();
  const mjModel* m = arm.model();
  MjDataPtr data = arm.MakeData();
  mjData* d = data.get();
  const Vec6 q = ContactPoseQ(arm, 0.45);  // in free space
  for (int i = 0; i < 6; ++i) d->qpos[arm.qpos_adr(i)] = q[i];
  mj_forward(m, d);
  // A wrench on the tool at the TCP through xfrc_applied (force at the body's COM plus the moment
  // that moves it to the TCP), balanced exactly by the motors: tau = bias - J^T W.
  const Vec3 F(3.0, -4.0, 12.0), T(0.3, 0.2, -0.5);
  const int body = m->site_bodyid[arm.tcp_site()];
  const Vec3 r = Vec3(d->site_xpos + 3 * arm.tcp_site()) - Vec3(d->xipos + 3 * body);
  Eigen::Map<Vec3>(d->xfrc_applied + 6 * body) = F;
  Eigen::Map<Vec3>(d->xfrc_applied + 6 * body + 3) = T + r.cross(F);
  Probe p = Measure(arm, m, d, Vec6::Zero());
  Vec6 W;
  W << F, T;
  ArmState s;
  SenseArm(arm, d, &s);
  const Vec6 tau = s.bias - p.J.transpose() * W;
  for (int i = 0; i < 6; ++i) d->ctrl[arm.actuator(i)] = tau[i];
  mj_forward(m, d);
  for (int i = 0; i < m->nv; ++i) ASSERT_NEAR(d->qacc[i], 0.0, 1e-7);
  p = Measure(arm, m, d, tau);
  // The "environment" pushes the tool with W, so the tool's wrench on it is -W.
  EXPECT_LT(Diff(p.sensor, -F, -T), 1e-7);
  EXPECT_LT(Diff(p.computed, -F, -T), 1e-7);
  EXPECT_LT(Diff(p.truth, Vec3::Zero(), Vec3::Zero()), 1e-7);  // no constraint carries it
}

TEST(FtPhysics, StaticContactAllFeedbackPathsAgreeWithMujocoContactForces) {
  const ArmModel arm = Arm();
  const mjModel* m = arm.model();
  MjDataPtr data = arm.MakeData();
  mjData* d = data.get();
  const Vec6 q = ContactPoseQ(arm, 0.5495);  // 0.5 mm before the face
  for (int i = 0; i < 6; ++i) d->qpos[arm.qpos_adr(i)] = q[i];
  mj_forward(m, d);
  // Push 20 N along the face normal (+x) with tau = bias + J^T F and a little joint damping, until
  // the arm rests against the face.
  const Vec3 F_cmd(20.0, 0.0, 0.0);
  Probe p;
  Vec6 tau;
  for (int k = 0; k < 1500; ++k) {
    p = Measure(arm, m, d, Vec6::Zero());
    ArmState s;
    SenseArm(arm, d, &s);
    Vec6 W;
    W << F_cmd, Vec3::Zero();
    tau = s.bias + p.J.transpose() * W - 5.0 * s.qd;
    for (int i = 0; i < 6; ++i) d->ctrl[arm.actuator(i)] = tau[i];
    mj_step(m, d);
  }
  mj_forward(m, d);
  mj_rnePostConstraint(m, d);
  ASSERT_GT(d->ncon, 0);
  p = Measure(arm, m, d, tau);
  // MuJoCo's own contact forces on the tool (contact frame -> world), as the tool's wrench on the
  // workpiece about the TCP.
  const Vec3 p_T(d->site_xpos + 3 * arm.tcp_site());
  Vec3 F_c = Vec3::Zero(), T_c = Vec3::Zero();
  const int tool = m->site_bodyid[arm.tcp_site()];
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    if (b1 != tool && b2 != tool) continue;
    mjtNum f6[6];
    mj_contactForce(m, d, c, f6);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> frame(con.frame);
    // f6 is the force body2 gets from body1 in the contact frame (rows of `frame`).
    Vec3 f_on_b2 = frame.transpose() * Vec3(f6[0], f6[1], f6[2]);
    Vec3 t_on_b2 = frame.transpose() * Vec3(f6[3], f6[4], f6[5]);
    const Vec3 f_tool_on_env = b2 == tool ? Vec3(-f_on_b2) : f_on_b2;
    const Vec3 t_tool_on_env = b2 == tool ? Vec3(-t_on_b2) : t_on_b2;
    F_c += f_tool_on_env;
    T_c += t_tool_on_env + (Vec3(con.pos) - p_T).cross(f_tool_on_env);
  }
  EXPECT_NEAR(F_c.x(), 20.0, 0.05);                     // J^T F reproduces F at the tool
  EXPECT_LT(Diff(p.truth, F_c, T_c), 1e-3) << p.truth.f.transpose() << " | " << F_c.transpose();
  EXPECT_LT(Diff(p.sensor, F_c, T_c), 0.05) << p.sensor.f.transpose();
  EXPECT_LT(Diff(p.computed, F_c, T_c), 0.05) << p.computed.f.transpose();
  // With a weld fixture the stage synthesises the sensor's reading from the ground truth, so an
  // ideal sensor then reports the truth itself.
  FeedbackStage welded(arm, FtSensorSpec{}, /*weld_fixture=*/true);
  ArmState s;
  SenseArm(arm, d, &s);
  FtFeedback fb;
  welded.Capture(d);
  welded.Compute(m, d, s, tau, p.truth, 0.0, 1e-3, &fb);
  EXPECT_TRUE(welded.synthesised_sensor());
  EXPECT_LT(Diff(fb.sensor, fb.truth.f, fb.truth.t), 1e-9);
}

TEST(FtPhysics, EquationsOfMotionGiveTheWeldTorqueWhereMujocoSensorsDoNot) {
  // A hinge driven with 1 N*m whose tool is welded to the world: statics says the weld carries
  // exactly 1 N*m. M qacc - qfrc_smooth recovers it; MuJoCo 2.2.2's torque sensor (and
  // qfrc_constraint) do not in a weld-closed loop (google-deepmind/mujoco#2533), which is why
  // ftlab takes its ground truth, and a weld fixture's sensor reading, from the former.
  const char* xml = R"(<mujoco><option gravity="0 0 0"/><worldbody>
    <body name="link"><joint name="j" axis="0 0 1"/><geom type="box" size=".1 .02 .02" mass="1"/>
      <body name="sb" pos="0 0 0.1"><site name="s"/><geom type="sphere" size=".01" mass=".1"/>
        <body name="tool" pos="0 0 0.05"><geom type="sphere" size=".01" mass=".1"/></body>
      </body></body>
    <body name="fix" pos="0 0 0.15"/></worldbody>
    <equality><weld body1="tool" body2="fix"/></equality>
    <actuator><motor joint="j"/></actuator>
    <sensor><torque site="s"/></sensor></mujoco>)";
  const std::string path = test::WriteFile(test::TempDir("weld") + "/weld.xml", xml);
  char err[1000] = "";
  MjModelPtr m(mj_loadXML(path.c_str(), nullptr, err, sizeof(err)));
  ASSERT_TRUE(m) << err;
  MjDataPtr d(mj_makeData(m.get()));
  d->ctrl[0] = 1.0;
  for (int k = 0; k < 4000; ++k) mj_step(m.get(), d.get());
  mj_forward(m.get(), d.get());
  mjtNum Mq[1];
  mj_mulM(m.get(), d.get(), Mq, d->qacc);
  EXPECT_NEAR(Mq[0] - d->qfrc_smooth[0], -1.0, 1e-6);  // the weld balances the motor
  RecordProperty("mujoco_torque_sensor_z", std::to_string(d->sensordata[2]));
}

}  // namespace
}  // namespace ftlab
