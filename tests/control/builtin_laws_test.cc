// ftlab's built-in laws as factories: their declared parameters against the values the seed's
// laws document (hand-stated), the typed structs they bind to, and the laws they make.
#include "control/builtin_laws.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace ftlab {
namespace {

const LawParam& Param(const LawFactory& f, const std::string& name) {
  for (const LawParam& p : f.params) {
    if (p.name == name) return p;
  }
  ADD_FAILURE() << f.name << " declares no " << name;
  static const LawParam none;
  return none;
}

TEST(BuiltInLaws, TheTaskLawsAreRegisteredForTheirTasks) {
  EXPECT_EQ(TaskLaws().Names(), (std::vector<std::string>{"joint_pd", "joint_pid", "ft_pid"}));
  EXPECT_EQ(TaskLaws().Find("joint_pd")->tasks, std::vector<std::string>{"joint_pd"});
  EXPECT_EQ(TaskLaws().Find("joint_pid")->tasks, (std::vector<std::string>{"move", "hold"}));
  EXPECT_EQ(TaskLaws().Find("ft_pid")->tasks, std::vector<std::string>{"force_torque"});
  for (const char* task : {"joint_pd", "move", "hold", "force_torque"}) {
    EXPECT_NE(TaskLaws().Find(BuiltInLawFor(task)), nullptr) << task;
  }
}

// ReadLawParams opens a group's map once, for its consecutive parameters: every law's groups
// (force.*, torque.*) are declared together, and no name is declared twice.
TEST(BuiltInLaws, EachGroupIsDeclaredInOneRunAndNoNameTwice) {
  for (const std::string& name : TaskLaws().Names()) {
    std::vector<std::string> closed, seen;
    std::string open;
    for (const LawParam& p : TaskLaws().Find(name)->params) {
      EXPECT_EQ(std::count(seen.begin(), seen.end(), p.name), 0) << name << ": " << p.name;
      seen.push_back(p.name);
      const size_t dot = p.name.find('.');
      const std::string g = dot == std::string::npos ? "" : p.name.substr(0, dot);
      if (g == open) continue;
      if (!open.empty()) closed.push_back(open);
      if (!g.empty()) EXPECT_EQ(std::count(closed.begin(), closed.end(), g), 0) << name << ": " << g;
      open = g;
    }
  }
}

// The defaults as documented: ki = 800 1/s on force and torque, D_t = 200 N s/m, D_r = 5,
// path K_p = 20000 N/m, K_i = 20 1/s, tau_c = 3 ms, tau_d = 4 ms; joint PID bandwidth 30 rad/s
// (> 0: an open bound); joint PD kp 2000, kd 100 per joint.
TEST(BuiltInLaws, DeclaredDefaultsTypesAndRangesAreTheLawsOwn) {
  const LawFactory ft = FtPidLawFactory();
  ASSERT_EQ(ft.params.size(), 19u);
  EXPECT_EQ(ft.params[0].name, "force.kp");
  EXPECT_EQ(Param(ft, "force.ki").def, 800.0);
  EXPECT_EQ(Param(ft, "torque.ki").def, 800.0);
  EXPECT_EQ(Param(ft, "force.kp").def, 0.0);
  EXPECT_EQ(Param(ft, "translational_damping").def, 200.0);
  EXPECT_EQ(Param(ft, "rotational_damping").def, 5.0);
  EXPECT_EQ(Param(ft, "path_stiffness").def, 20000.0);
  EXPECT_EQ(Param(ft, "path_integral").def, 20.0);
  EXPECT_EQ(Param(ft, "reference_time_constant").def, 0.003);
  EXPECT_EQ(Param(ft, "response_time_constant").def, 0.004);
  EXPECT_EQ(Param(ft, "feedforward").type, LawParam::Type::kFlag);
  EXPECT_EQ(Param(ft, "feedforward").def, 1.0);
  EXPECT_EQ(Param(ft, "inertial_decoupling").def, 1.0);
  EXPECT_EQ(Param(ft, "force.ki").unit, "1/s");
  for (const LawParam& p : ft.params) {
    if (p.type == LawParam::Type::kNumber) {
      EXPECT_EQ(p.min, 0.0) << p.name;
      EXPECT_TRUE(std::isinf(p.max)) << p.name;
      EXPECT_FALSE(p.min_open) << p.name;
    }
  }
  const LawFactory pid = JointPidLawFactory();
  EXPECT_EQ(Param(pid, "bandwidth").def, 30.0);
  EXPECT_TRUE(Param(pid, "bandwidth").min_open);
  EXPECT_EQ(Param(pid, "inertia_compensation").def, 1.0);
  const LawFactory pd = JointPdLawFactory();
  EXPECT_EQ(Param(pd, "kp").type, LawParam::Type::kJoints);
  EXPECT_EQ(Param(pd, "kp").def, 2000.0);
  EXPECT_EQ(Param(pd, "kd").def, 100.0);
  const LawParams d = DefaultParams(pd);
  EXPECT_EQ(d.size(), 13u);  // 6 + 6 + bias_compensation
  EXPECT_EQ(d.at("kp[5]"), 2000.0);
  EXPECT_EQ(d.at("bias_compensation"), 1.0);
}

// Each parameter lands in its own member: every one set to a distinct value, read back by name.
TEST(BuiltInLaws, EveryParameterBindsToItsOwnMember) {
  LawParams v = DefaultParams(FtPidLawFactory());
  double x = 1.0;
  for (auto& [name, value] : v) value = (x += 1.0);  // alphabetical: 2, 3, 4, ...
  v["feedforward"] = 0.0;
  v["inertial_decoupling"] = 1.0;
  const FtLawParams p = FtLawParamsFrom(v, 0.002);
  EXPECT_EQ(p.approach_joint_stiffness, v.at("approach_joint_stiffness"));
  EXPECT_EQ(p.approach_stiffness, v.at("approach_stiffness"));
  EXPECT_EQ(p.gains.force.kd, v.at("force.kd"));
  EXPECT_EQ(p.gains.force.ki, v.at("force.ki"));
  EXPECT_EQ(p.gains.force.kp, v.at("force.kp"));
  EXPECT_EQ(p.gains.force.tf, v.at("force.tf"));
  EXPECT_EQ(p.gains.torque.kd, v.at("torque.kd"));
  EXPECT_EQ(p.gains.torque.ki, v.at("torque.ki"));
  EXPECT_EQ(p.gains.torque.kp, v.at("torque.kp"));
  EXPECT_EQ(p.gains.torque.tf, v.at("torque.tf"));
  EXPECT_EQ(p.orientation_stiffness, v.at("orientation_stiffness"));
  EXPECT_EQ(p.path_integral, v.at("path_integral"));
  EXPECT_EQ(p.path_stiffness, v.at("path_stiffness"));
  EXPECT_EQ(p.gains.reference_time_constant, v.at("reference_time_constant"));
  EXPECT_EQ(p.gains.response_time_constant, v.at("response_time_constant"));
  EXPECT_EQ(p.rotational_damping, v.at("rotational_damping"));
  EXPECT_EQ(p.translational_damping, v.at("translational_damping"));
  EXPECT_FALSE(p.gains.feedforward);
  EXPECT_TRUE(p.inertial_decoupling);
  EXPECT_EQ(p.gains.force.ts, 0.002);  // the controller period
  EXPECT_EQ(p.gains.torque.ts, 0.002);

  LawParams g = DefaultParams(JointPdLawFactory());
  for (int i = 0; i < 6; ++i) g[JointParamName("kp", i)] = 10.0 * (i + 1);
  g["bias_compensation"] = 0.0;
  const JointPdGains pd = JointPdGainsFrom(g);
  EXPECT_EQ(pd.kp, (Vec6() << 10, 20, 30, 40, 50, 60).finished());
  EXPECT_EQ(pd.kd, Vec6::Constant(100.0));
  EXPECT_FALSE(pd.bias_compensation);

  LawParams j = DefaultParams(JointPidLawFactory());
  j["bandwidth"] = 12.5;
  j["derivative_filter"] = 0.01;
  j["inertia_compensation"] = 0.0;
  const PositionGains pg = PositionGainsFrom(j);
  EXPECT_EQ(pg.bandwidth, 12.5);
  EXPECT_EQ(pg.derivative_filter, 0.01);
  EXPECT_FALSE(pg.inertia_compensation);
}

// The factories make the laws with their parameters: a joint PD from its kp, kd by hand.
TEST(BuiltInLaws, TheFactoryMakesTheLawWithItsParameters) {
  LawParams g = DefaultParams(JointPdLawFactory());
  g["kp[0]"] = 100.0;
  g["kd[2]"] = 10.0;
  g["bias_compensation"] = 0.0;
  const auto law = JointPdLawFactory().make(g, 1e-3);
  EXPECT_EQ(law->name(), "joint_pd");
  LawInput in;
  in.q_p << 0.5, 0, 0, 0, 0, 0;
  in.qd << 0, 0, 1, 0, 0, 0;
  in.bias = Vec6::Constant(7.0);  // not added: bias_compensation off
  const LawOutput out = law->Update(in);
  EXPECT_NEAR(out.value[0], 100.0 * 0.5, 1e-12);
  EXPECT_NEAR(out.value[2], -10.0 * 1.0, 1e-12);
  EXPECT_NEAR(out.value[1], 0.0, 1e-12);
  EXPECT_EQ(JointPidLawFactory().make(DefaultParams(JointPidLawFactory()), 1e-3)->name(),
            "joint_pid");
  EXPECT_EQ(FtPidLawFactory().make(DefaultParams(FtPidLawFactory()), 1e-3)->name(), "ft_pid");
}

}  // namespace
}  // namespace ftlab
