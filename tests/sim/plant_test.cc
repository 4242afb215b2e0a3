// `plant:` end to end: the controller's own model gives exactly the plant's terms when nothing is
// perturbed, and each perturbation does what it says - a payload error in the gravity-only
// sensor reading, joint friction in the drive torque at speed, delays by their sample counts, a
// motor-constant error in the delivered torque - against hand-derived values and MuJoCo's model.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "model/arm_model.h"
#include "test_util.h"

namespace ftlab {
namespace {

using Rows = std::vector<std::map<std::string, std::string>>;

Rows RunScen(const std::string& out, const std::string& args, nlohmann::json* metrics = nullptr) {
  const auto r = test::RunFtlab("run " + args + " --out " + out);
  EXPECT_LE(r.exit_code, 1) << r.output;
  if (metrics) *metrics = nlohmann::json::parse(test::ReadFile(out + "/metrics.json")).at("metrics");
  return test::ReadCsv(out + "/timeseries.csv");
}

// An empty plant: the controller computes M, bias, passive torques and the tool's centre of
// mass on its own model and data, and the run is the same to the last bit.
TEST(Plant, AnEmptySectionGivesTheSameRunBitForBit) {
  const std::string dir = test::TempDir("empty");
  for (const char* scen : {"scenarios/fig4_force.yaml", "scenarios/fig5_torque.yaml", "scenarios/hold.yaml"}) {
    const auto a = test::RunFtlab(std::string("run ") + scen + " --out " + dir + "/a");
    const auto b = test::RunFtlab(std::string("run ") + scen + " --set 'plant={}' --out " + dir + "/b");
    ASSERT_EQ(a.exit_code, 0) << a.output;
    ASSERT_EQ(b.exit_code, 0) << b.output;
    EXPECT_EQ(test::ReadFile(dir + "/a/timeseries.csv"), test::ReadFile(dir + "/b/timeseries.csv")) << scen;
    EXPECT_NE(test::ReadFile(dir + "/b/scenario.yaml").find("plant:"), std::string::npos);
  }
}

// The tool 20% heavier than the controller's model: at rest and free, the compensated sensor
// reading is off by 0.2 m_tool g; a centre of mass 5 cm off sideways adds m_tool g x 5 cm of
// torque to the raw reading.
TEST(Plant, APayloadErrorShowsInTheGravityOnlySensorReading) {
  const ArmModel arm = ArmModel::Load(test::ShippedArm());
  const double m_tool = arm.tool_mass();  // MuJoCo's compiled subtree mass
  ASSERT_GT(m_tool, 0.1);
  const std::string dir = test::TempDir("payload");
  nlohmann::json nominal, heavy;
  const Rows a = RunScen(dir + "/a", "scenarios/hold.yaml", &nominal);
  const Rows b = RunScen(dir + "/b", "scenarios/hold.yaml --set plant.tool.mass_error_pct=20", &heavy);
  const double g = 9.81;
  EXPECT_LT(nominal.at("tool_weight_error_N").get<double>(), 0.01);
  EXPECT_NEAR(heavy.at("tool_weight_error_N").get<double>(), 0.2 * m_tool * g, 0.005 * m_tool * g);
  // The raw reading in B at the end: the support of the tool grows by 0.2 m g, straight up.
  auto f = [](const Rows& r, const char* c) { return std::stod(r.back().at(c)); };
  EXPECT_NEAR(f(b, "F_Bz[N]") - f(a, "F_Bz[N]"), 0.2 * m_tool * g, 0.01 * m_tool * g);  // it holds the tool up
  EXPECT_NEAR(f(b, "F_Bx[N]") - f(a, "F_Bx[N]"), 0.0, 0.01 * m_tool * g);

  const Rows c = RunScen(dir + "/c", "scenarios/hold.yaml --set 'plant.tool.com_offset=[0.05, 0, 0]'");
  const double dtx = f(c, "T_Bx[N*m]") - f(a, "T_Bx[N*m]"), dty = f(c, "T_By[N*m]") - f(a, "T_By[N*m]");
  EXPECT_NEAR(std::hypot(dtx, dty), m_tool * g * 0.05, 0.01 * m_tool * g * 0.05);
}

// Coulomb friction of 5 N*m on the base joint: while it turns at speed, the drive delivers 5 N*m
// more along the motion than without (the joint regulator's integral supplies it); a viscous
// 3 N*m*s/rad adds 3 qd.
TEST(Plant, JointFrictionIsTheDriveTorqueItCostsAtSpeed) {
  const std::string dir = test::TempDir("friction");
  const Rows a = RunScen(dir + "/a", "scenarios/fig3_positioning.yaml");
  const Rows b = RunScen(dir + "/b", "scenarios/fig3_positioning.yaml --set 'plant.joint_friction.coulomb=[5, 0, 0, 0, 0, 0]'");
  const Rows c = RunScen(dir + "/c", "scenarios/fig3_positioning.yaml --set 'plant.joint_friction.viscous=[3, 0, 0, 0, 0, 0]'");
  ASSERT_EQ(a.size(), b.size());
  int n = 0;
  double worst_c = 0, worst_v = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    const double qd = std::stod(a[k].at("qd1[rad/s]"));
    if (std::fabs(qd) < 0.2) continue;  // at speed: the dry friction slides
    const double t0 = std::stod(a[k].at("tau_act1[N*m]"));
    const double dc = (std::stod(b[k].at("tau_act1[N*m]")) - t0) * (qd > 0 ? 1 : -1);
    const double dv = std::stod(c[k].at("tau_act1[N*m]")) - t0 - 3.0 * std::stod(c[k].at("qd1[rad/s]"));
    worst_c = std::max(worst_c, std::fabs(dc - 5.0));
    worst_v = std::max(worst_v, std::fabs(dv));
    ++n;
  }
  EXPECT_GT(n, 1000);
  EXPECT_LT(worst_c, 0.01);   // N*m of 5
  EXPECT_LT(worst_v, 0.02);   // N*m of up to 2.8
}

int FirstAbove(const std::vector<double>& x, double threshold) {
  for (size_t k = 0; k < x.size(); ++k) {
    if (std::fabs(x[k] - x[0]) > threshold) return static_cast<int>(k);
  }
  return -1;
}

// A measurement delay of 3 samples: the 20 N push on the tool reaches the controller's sensor
// reading 3 samples after it reaches the raw reading. An actuation delay of 2: with ideal drives
// the torque delivered over the sample after k is the command of sample k - 2.
TEST(Plant, DelaysAreTheirSampleCounts) {
  const std::string dir = test::TempDir("delay");
  const Rows a = RunScen(dir + "/a", "scenarios/hold.yaml");
  const Rows b = RunScen(dir + "/b", "scenarios/hold.yaml --set plant.delay.measurement=3");
  const int raw_a = FirstAbove(test::CsvColumn(a, "F_By[N]"), 10), raw_b = FirstAbove(test::CsvColumn(b, "F_By[N]"), 10);
  const int seen_a = FirstAbove(test::CsvColumn(a, "F_sensory[N]"), 10);
  const int seen_b = FirstAbove(test::CsvColumn(b, "F_sensory[N]"), 10);
  ASSERT_GT(raw_a, 0);
  EXPECT_EQ(raw_a, raw_b);  // the physics is not delayed
  EXPECT_EQ(seen_a, raw_a);
  EXPECT_EQ(seen_b, raw_b + 3);

  for (int n : {0, 2}) {
    const Rows c = RunScen(dir + "/c" + std::to_string(n),
                       "scenarios/hold.yaml --set plant.delay.actuation=" + std::to_string(n));
    int checked = 0;
    for (size_t k = n + 1; k < c.size(); ++k) {
      for (int j = 1; j <= 6; ++j) {
        const std::string i = std::to_string(j);
        ASSERT_EQ(c[k].at("tau_act" + i + "[N*m]"), c[k - 1 - n].at("tau" + i + "[N*m]")) << k;
      }
      ++checked;
    }
    EXPECT_GT(checked, 700);
  }
}

// A motor 10% stronger than its controller assumes: the delivered torque is 1.1 times what the
// current means to the controller, k_t N i, with k_t and N of the drives' preset.
TEST(Plant, AMotorConstantErrorScalesTheDeliveredTorque) {
  const std::string dir = test::TempDir("motor");
  const Rows r = RunScen(dir + "/a", "scenarios/hold.yaml --set drives.model=dc_motor --set 'drives.torque_constant=[0.1, 0.1, 0.1, 0.05, 0.05, 0.05]'"
                                 " --set 'drives.gear_ratio=[100, 100, 100, 100, 100, 100]'"
                                 " --set plant.motor.torque_constant_error_pct=10");
  const auto& last = r.back();
  int checked = 0;
  for (int j = 1; j <= 6; ++j) {
    const std::string i = std::to_string(j);
    const double kt = j <= 3 ? 0.1 : 0.05;
    const double current = std::stod(last.at("i" + i + "[A]"));
    if (std::fabs(current) < 1e-3) continue;
    EXPECT_NEAR(std::stod(last.at("tau_act" + i + "[N*m]")) / (kt * 100 * current), 1.1, 1e-6) << j;
    ++checked;
  }
  EXPECT_GE(checked, 3);  // the joints that carry gravity
}

// A tool 20% heavier than the model reads 0.2 m g in free space, above Fig. 4's 1 N touch
// threshold: the approach takes it for a touch at once and drives the tool into the face
// (overload). approach.tare zeroes the reading at the approach's first sample: the touch is
// found at the face (later: the damping-only approach lets the 1.1 N of uncompensated weight
// pull the tool down and slow it, 1.27 s against 1.20 s).
TEST(Plant, ATaredApproachFindsTheFaceDespiteAPayloadError) {
  const std::string dir = test::TempDir("tare");
  nlohmann::json nominal, tared;
  RunScen(dir + "/a", "scenarios/fig4_force.yaml", &nominal);
  const auto heavy = test::RunFtlab("run scenarios/fig4_force.yaml --set plant.tool.mass_error_pct=20 --out " + dir + "/b");
  EXPECT_EQ(heavy.exit_code, 3) << heavy.output;
  EXPECT_NE(heavy.output.find("FT sensor overload"), std::string::npos) << heavy.output;
  RunScen(dir + "/c", "scenarios/fig4_force.yaml --set plant.tool.mass_error_pct=20 --set phases.0.approach.tare=true", &tared);
  const double t0 = nominal.at("force_phases").at(0).at("t_contact_s").get<double>();
  const double t1 = tared.at("force_phases").at(0).at("t_contact_s").get<double>();
  EXPECT_GT(t0, 1.0);
  EXPECT_GT(t1, t0);
  EXPECT_LT(t1, t0 + 0.1);
  EXPECT_LT(tared.at("contact_force_steady_state_error_pct").get<double>(), 0.1);
}

// Dry friction of 1 N*m on every joint stalls Fig. 4's damping-only approach (0.4 N at 2 mm/s);
// with gains.approach_stiffness the lag behind the planned advance pushes until it breaks away.
TEST(Plant, AnApproachStiffnessBreaksTheJointsStiction) {
  const std::string dir = test::TempDir("stiction");
  const std::string base = "scenarios/fig4_force.yaml --set phases.0.approach.tare=true --set plant.joint_friction.coulomb=1";
  const auto stalled = test::RunFtlab("run " + base + " --out " + dir + "/a");
  EXPECT_EQ(stalled.exit_code, 1);
  EXPECT_NE(stalled.output.find("never touched the surface"), std::string::npos) << stalled.output;
  nlohmann::json m;
  RunScen(dir + "/b", base + " --set phases.0.gains.approach_stiffness=5000", &m);
  EXPECT_GT(m.at("force_phases").at(0).at("t_contact_s").get<double>(), 1.0);
  EXPECT_LT(m.at("contact_force_steady_state_error_pct").get<double>(), 0.1);
}

// UR5e-class joint friction (7-12 N*m) stalls even the Cartesian lag's approach within Fig. 4's
// run; a joint-space lag (gains.approach_joint_stiffness) breaks each joint's own stiction, and
// the run touches and meets the steady-state goal. The touch's impact is the drive torque that
// balanced the sliding friction, now on the contact: far above the 20 N step.
TEST(Plant, AJointSpaceApproachBreaksUR5eClassStiction) {
  const std::string dir = test::TempDir("ur5e_friction");
  const std::string base = "scenarios/fig4_force.yaml --set phases.0.approach.tare=true "
                           "--set 'plant.joint_friction.coulomb=[12, 12, 10, 7, 7, 7]' "
                           "--set 'plant.joint_friction.viscous=[15, 15, 12, 9, 9, 9]'";
  const auto stalled = test::RunFtlab("run " + base + " --set phases.0.gains.approach_stiffness=5000 --out " + dir + "/a");
  EXPECT_EQ(stalled.exit_code, 1);
  EXPECT_NE(stalled.output.find("never touched the surface"), std::string::npos) << stalled.output;
  test::RunFtlab("run " + base + " --set phases.0.gains.approach_joint_stiffness=5000 --out " + dir + "/b");
  const auto m = nlohmann::json::parse(test::ReadFile(dir + "/b/metrics.json"))["metrics"];
  ASSERT_FALSE(m.at("force_phases").empty());
  EXPECT_LT(m.at("force_phases").at(0).at("t_contact_s").get<double>(), 1.3);
  EXPECT_LT(m.at("contact_force_steady_state_error_pct").get<double>(), 0.1);
  EXPECT_GT(m.at("contact_force_overshoot_pct").get<double>(), 20.0);
}

TEST(Plant, ThePerturbationsAreInTheResolvedScenario) {
  const std::string dir = test::TempDir("resolved");
  RunScen(dir + "/a", "scenarios/hold.yaml --set plant.tool.mass_error_pct=-20 --set plant.joint_friction.coulomb=2");
  const std::string y = test::ReadFile(dir + "/a/scenario.yaml");
  for (const char* key : {"plant:", "mass_error_pct: -20", "coulomb: 2", "viscous: [0, 0, 0, 0, 0, 0]",
                          "measurement: 0", "torque_constant_error_pct: [0, 0, 0, 0, 0, 0]"}) {
    EXPECT_NE(y.find(key), std::string::npos) << key << "\n" << y;
  }
}

// The published plant preset: every key it stands for is in the resolved scenario at the
// published value (UR5e-class friction, the FT 300-S's noise, one sample of delay, 5% payload
// error), a key the scenario sets itself wins, and the run is the one with those keys written
// out by hand (the same CSV to the last bit).
TEST(Plant, ThePresetIsThePublishedKeysWhereTheScenarioSetsNone) {
  const std::string dir = test::TempDir("preset");
  RunScen(dir + "/p", "scenarios/hold.yaml --set plant.preset=ur5e_ft300s --set plant.delay.measurement=0");
  const std::string y = test::ReadFile(dir + "/p/scenario.yaml");
  for (const char* key : {"preset: ur5e_ft300s", "coulomb: [12, 12, 10, 7, 7, 7]",
                          "viscous: [15, 15, 12, 9, 9, 9]", "mass_error_pct: 5",
                          "measurement: 0", "force_noise: 0.1", "torque_noise: 0.005"}) {
    EXPECT_NE(y.find(key), std::string::npos) << key << "\n" << y;
  }
  RunScen(dir + "/h", "scenarios/hold.yaml --set 'plant.joint_friction.coulomb=[12, 12, 10, 7, 7, 7]' "
                      "--set 'plant.joint_friction.viscous=[15, 15, 12, 9, 9, 9]' "
                      "--set plant.tool.mass_error_pct=5 --set sensor.force_noise=0.1 "
                      "--set sensor.torque_noise=0.005");
  EXPECT_EQ(test::ReadFile(dir + "/p/timeseries.csv"), test::ReadFile(dir + "/h/timeseries.csv"));
}

// Bad plant input is one line naming the key and what was expected.
TEST(Plant, BadInputIsOneLineNamingTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plant.tool.mass_error_pct=-95", "plant.tool.mass_error_pct: expected"},
      {"plant.tool.com_ofset=[0,0,0]", "plant.tool.com_ofset: unknown key; did you mean 'com_offset'?"},
      {"'plant.tool.com_offset=[1, 0, 0]'", "plant.tool.com_offset: expected an offset of at most 0.5 m"},
      {"'plant.joint_friction.coulomb=[1, 2]'", "plant.joint_friction.coulomb: expected"},
      {"plant.joint_friction.coulomb=-1", "plant.joint_friction.coulomb: expected"},
      {"plant.joint_friction.coulomb=much", "plant.joint_friction.coulomb: expected a number or a list of 6"},
      {"plant.delay.measurement=1.5", "plant.delay.measurement: expected"},
      {"plant.delay.actuation=-1", "plant.delay.actuation: expected"},
      {"plant.motor.torque_constant_error_pct=5", "plant: motor errors need DC-motor drives"},
      {"plant.mass=1", "plant.mass: unknown key"},
      {"'sensor.misalignment_deg=[40, 0, 0]'", "sensor.misalignment_deg: expected a rotation of at most 30 deg"},
      {"sensor.scale_error_pct=80", "sensor.scale_error_pct: expected"},
      {"plant.preset=ur5e", "plant.preset: expected one of 'none' 'ur5e_ft300s', got \"ur5e\""},
      {"plant.preset=[1]", "plant.preset: expected"},
  };
  for (const auto& [set, expect] : cases) {
    const auto r = test::RunFtlab("validate scenarios/hold.yaml --set " + set);
    EXPECT_EQ(r.exit_code, 2) << set << "\n" << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << set << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
}

}  // namespace
}  // namespace ftlab
