#include "scenario/run_plan.h"
#include "scenario/scenario.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ops/force_torque/force_torque.h"
#include "ops/joint_pd/joint_pd.h"
#include "orientation/rotation.h"
#include "test_util.h"

namespace ftlab {
namespace {

// A valid scenario; tests replace one line to make it bad.
std::string BaseScenario() {
  return "name: t\n"
         "model:\n"
         "  mjcf: " + test::SourcePath("mjcf/arm6.xml") + "\n"
         "  tcp_site: tcp\n"
         "  ft_site: ft_site\n"
         "  force_sensor: ft_force\n"
         "  torque_sensor: ft_torque\n"
         "physics:\n"
         "  timestep: 0.001\n"
         "  controller_period: 0.002\n"
         "duration: 0.5\n"
         "initial:\n"
         "  q_deg: [0, -90, 90, -90, -90, 0]\n"
         "phases:\n"
         "  - name: hold\n"
         "    controller: joint_pd\n"
         "    kp: [3000, 3000, 3000, 300, 300, 300]\n"
         "loads:\n"
         "  - force: [0, 0, -10]\n"
         "    start: 0.1\n"
         "    duration: 0.1\n"
         "expect:\n"
         "  joint_error_final_rad: {max: 0.001}\n";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string Write(const std::string& text) {
  return test::WriteFile(test::TempDir("scenario") + "/s.yaml", text);
}

// The error message of loading `text` (with its model), or "" if it loads.
std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    Scenario s = LoadScenario(Write(text), sets);
    PlanScenario(s);
  } catch (const ScenarioError& e) {
    return e.what();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ValidFileWithDefaultsAndDegrees) {
  const Scenario s = LoadScenario(Write(BaseScenario()));
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.substeps, 2);
  EXPECT_NEAR(s.q0[1], -M_PI / 2, 1e-15);
  ASSERT_EQ(s.phases.size(), 1u);
  const auto& pd = ops::PhaseSpecAs<ops::JointPdSpec>(*s.phases[0].spec);
  EXPECT_EQ(JointPdGainsFrom(pd.gains).kp[3], 300.0);
  EXPECT_EQ(JointPdGainsFrom(pd.gains).kd[0], JointPdGains().kd[0]);  // default filled
  ASSERT_EQ(s.loads.size(), 1u);
  EXPECT_EQ(s.loads[0].site, "tcp");  // defaults to the TCP
  EXPECT_EQ(s.out_dir, "runs/t");
  // The resolved copy states defaults explicitly.
  EXPECT_EQ(s.resolved["phases"][0]["kd"].size(), 6u);
  EXPECT_EQ(s.resolved["outputs"]["log_decimation"].as<int>(), 1);
}

TEST(Scenario, EveryShippedScenarioValidates) {
  for (const auto& e : std::filesystem::directory_iterator(test::SourcePath("scenarios"))) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    Scenario s = LoadScenario(e.path().string());
    EXPECT_NO_THROW(PlanScenario(s));
  }
}

TEST(Scenario, UnknownKeySuggestsNearestWithLocation) {
  const std::string err = ErrorOf(Replace(BaseScenario(), "  tcp_site: tcp", "  tcp_sit: tcp"));
  EXPECT_NE(err.find("s.yaml:4:3: model.tcp_sit: unknown key; did you mean 'tcp_site'?"),
            std::string::npos)
      << err;
}

TEST(Scenario, WrongTypeNamesKeyAndExpectation) {
  const std::string err = ErrorOf(Replace(BaseScenario(), "duration: 0.5", "duration: fast"));
  EXPECT_NE(err.find("s.yaml:11:11: duration: expected a finite number in (0, 1000000], got "
                     "\"fast\""),
            std::string::npos)
      << err;
  const std::string list_err =
      ErrorOf(Replace(BaseScenario(), "[3000, 3000, 3000, 300, 300, 300]", "[1, 2]"));
  EXPECT_NE(list_err.find("phases.0.kp: expected a list of 6 numbers"), std::string::npos)
      << list_err;
}

TEST(Scenario, MissingFieldNamesIt) {
  const std::string err = ErrorOf(Replace(BaseScenario(), "  force_sensor: ft_force\n", ""));
  EXPECT_NE(err.find("model.force_sensor: missing; expected a string"), std::string::npos) << err;
}

TEST(Scenario, OutOfRangeValues) {
  EXPECT_NE(ErrorOf(Replace(BaseScenario(), "timestep: 0.001", "timestep: -1"))
                .find("physics.timestep: expected a finite number in (0, 0.01]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(BaseScenario(), "controller_period: 0.002", "controller_period: 0.0025"))
                .find("expected a whole multiple of physics.timestep"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(BaseScenario(), "duration: 0.5", "duration: .nan")).find("duration:"),
            std::string::npos);
  // Joint limits come from the model: elbow is limited to +-pi.
  const std::string limit =
      ErrorOf(Replace(BaseScenario(), "[0, -90, 90, -90, -90, 0]", "[0, -90, 200, -90, -90, 0]"));
  EXPECT_NE(limit.find("initial.q.2: 3.49066 rad is outside joint 'elbow' range"),
            std::string::npos)
      << limit;
  EXPECT_NE(ErrorOf(Replace(BaseScenario(), "start: 0.1", "start: 7")).find("loads.0.start"),
            std::string::npos);
}

TEST(Scenario, BadModelPathAndMissingParts) {
  EXPECT_NE(ErrorOf(Replace(BaseScenario(), "mjcf/arm6.xml", "mjcf/nope.xml"))
                .find("model.mjcf: model file"),
            std::string::npos);
  const std::string site = ErrorOf(Replace(BaseScenario(), "tcp_site: tcp", "tcp_site: tip"));
  EXPECT_NE(site.find("arm6.xml: site 'tip' not found (sites in the model: flange, ft_site, tcp)"),
            std::string::npos)
      << site;
  const std::string sensor =
      ErrorOf(Replace(BaseScenario(), "torque_sensor: ft_torque", "torque_sensor: ft_force"));
  EXPECT_NE(sensor.find("sensor 'ft_force' is not a torque sensor"), std::string::npos) << sensor;
}

TEST(Scenario, DuplicateKeysAndUnknownMetrics) {
  EXPECT_NE(ErrorOf(Replace(BaseScenario(), "duration: 0.5\n", "duration: 0.5\nduration: 0.6\n"))
                .find("duration: duplicate key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(BaseScenario(), "joint_error_final_rad:", "joint_eror_final_rad:"))
                .find("unknown metric; did you mean 'joint_error_final_rad'?"),
            std::string::npos);
}

TEST(Scenario, SetOverridesAnyValueAndIsNamedInErrors) {
  const Scenario s = LoadScenario(Write(BaseScenario()),
                                  {"duration=0.25", "phases.0.kd=[1,2,3,4,5,6]", "name=other"});
  EXPECT_EQ(s.duration, 0.25);
  EXPECT_EQ(JointPdGainsFrom(ops::PhaseSpecAs<ops::JointPdSpec>(*s.phases[0].spec).gains).kd[5], 6.0);
  EXPECT_EQ(s.name, "other");
  const std::string err = ErrorOf(BaseScenario(), {"physics.timestp=0.002"});
  EXPECT_NE(err.find("--set physics.timestp=0.002: physics.timestp: unknown key; did you mean "
                     "'timestep'?"),
            std::string::npos)
      << err;
  EXPECT_THROW(LoadScenario(Write(BaseScenario()), {"phases.3.kp=1"}), ScenarioError);
  EXPECT_THROW(LoadScenario(Write(BaseScenario()), {"novalue"}), ScenarioError);
}

// A setpoint direction on a cone (form: cone): Fig. 4's force given as 5 deg off the face's normal
// is a of RPY(0, 85, 0); its keys are checked with their place.
TEST(Scenario, ConeDirectionIsReadAndChecked) {
  const std::string fig4 = test::SourcePath("scenarios/fig4_force.yaml");
  const std::string key = "phases.0.force.direction=";
  const Scenario s = LoadScenario(fig4, {key + "{form: cone, normal: [1, 0, 0], reference: [0, 0, 1], "
                                               "inclination: 5}"});
  const Vec3 d = ops::PhaseSpecAs<ops::ForceTorqueSpec>(*s.phases[0].spec).force.direction;
  EXPECT_NEAR((d - RpyToMatrix(Vec3(0, 85 * M_PI / 180, 0)).col(2)).norm(), 0, 1e-15);
  auto error = [&](const std::string& dir) {
    try {
      LoadScenario(fig4, {key + dir});
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::pair<const char*, const char*> cases[] = {
      {"{form: cone, normal: [1, 0, 0], reference: [2, 0, 0], inclination: 5}",
       "phases.0.force.direction.reference: the cone's reference"},
      {"{form: cone, normal: [0, 0, 0], reference: [0, 0, 1], inclination: 5}",
       "phases.0.force.direction.normal: the cone's normal"},
      {"{form: cone, normal: [1, 0, 0], reference: [0, 0, 1], inclination: 181}",
       "phases.0.force.direction.inclination"},
      {"{form: cone, normal: [1, 0, 0], reference: [0, 0, 1]}",
       "phases.0.force.direction.inclination"},
      {"{form: cone, normal: [1, 0], reference: [0, 0, 1], inclination: 5}",
       "phases.0.force.direction.normal"},
      {"{form: cone, normal: [1, 0, 0], reference: [0, 0, 1], inclination: 5, tilt: 3}",
       "phases.0.force.direction.tilt"},
      {"{form: conic, values: [0, 0, 0]}", "a direction also takes form: cone"},
  };
  for (const auto& [dir, want] : cases) {
    EXPECT_NE(error(dir).find(want), std::string::npos) << dir << ": " << error(dir);
  }
}

TEST(Scenario, YamlSyntaxErrorHasLineAndColumn) {
  const std::string err = ErrorOf("name: [unclosed\nmodel: {}\n");
  EXPECT_NE(err.find("s.yaml:"), std::string::npos);
  EXPECT_NE(err.find("YAML syntax error"), std::string::npos) << err;
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

std::string PoseScenario(const std::string& orientation, const std::string& position) {
  return Replace(BaseScenario(), "  q_deg: [0, -90, 90, -90, -90, 0]\n",
                 "  pose:\n"
                 "    position: " + position + "\n"
                 "    orientation: " + orientation + "\n"
                 "    seed_deg: [30, -100, 110, -50, 60, 0]\n");
}

TEST(ScenarioPose, InitialPoseInRpyIsSolvedByIk) {
  Scenario s = LoadScenario(
      Write(PoseScenario("{form: rpy, degrees: true, values: [45, 45, 45]}", "[0.35, 0.25, 0.55]")));
  ASSERT_TRUE(s.initial_pose.has_value());
  EXPECT_EQ(s.initial_pose->ik.form, IkResidualForm::kRpy);  // follows the form
  const RunPlan plan = PlanScenario(s);
  const ArmModel& arm = plan.arm;
  ASSERT_EQ(plan.ik_reports.size(), 1u);
  EXPECT_TRUE(plan.ik_reports[0].result.converged);
  // Independent check with MuJoCo: the TCP at q0 is at the requested pose.
  MjDataPtr d = arm.MakeData();
  for (int i = 0; i < kArmDof; ++i) d->qpos[arm.qpos_adr(i)] = plan.q0[i];
  mj_kinematics(arm.model(), d.get());
  EXPECT_LT((Vec3(d->site_xpos + 3 * arm.tcp_site()) - Vec3(0.35, 0.25, 0.55)).norm(), 1e-6);
  const Mat3 R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      d->site_xmat + 9 * arm.tcp_site());
  EXPECT_LT(RotationDistance(R, RpyToMatrix(Vec3::Constant(M_PI / 4))), 1e-6);
}

TEST(ScenarioPose, BadOrientationsAreNamed) {
  const std::string oa = ErrorOf(
      PoseScenario("{form: oa, values: [0, 1, 0, 0, 0.6, 0.8]}", "[0.35, 0.25, 0.55]"));
  EXPECT_NE(oa.find("initial.pose.orientation.values: o (0, 1, 0) and a (0, 0.6, 0.8) are not "
                    "orthogonal"),
            std::string::npos)
      << oa;
  const std::string form = ErrorOf(
      PoseScenario("{form: euler-xyz, values: [0, 1, 0]}", "[0.35, 0.25, 0.55]"));
  EXPECT_NE(form.find("initial.pose.orientation.form: 'euler-xyz': proper Euler"),
            std::string::npos)
      << form;
  const std::string count =
      ErrorOf(PoseScenario("{form: quat, values: [1, 0, 0]}", "[0.35, 0.25, 0.55]"));
  EXPECT_NE(count.find("initial.pose.orientation.values: expected a list of 4 numbers"),
            std::string::npos)
      << count;
}

TEST(ScenarioPose, UnreachablePoseIsBadInputNamingTheKey) {
  const std::string err =
      ErrorOf(PoseScenario("{form: rpy, values: [0, 0, 0]}", "[3.0, 0.0, 0.5]") +
              "", {"initial.pose.ik.time_budget_s=0.05"});
  EXPECT_NE(err.find("initial.pose: unreachable pose (rpy target): target not reached"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("s.yaml:14:5"), std::string::npos) << err;  // the pose map
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

TEST(ScenarioDrives, ShippedFig3DrivesMatchTheModelArmature) {
  Scenario s = LoadScenario(test::SourcePath("scenarios/fig3_positioning.yaml"));
  EXPECT_TRUE(s.drives.dc_motor);
  EXPECT_NO_THROW(PlanScenario(s));
  // A gear ratio that contradicts the MJCF armature (J_m N^2) is refused, naming the joint.
  Scenario bad = LoadScenario(test::SourcePath("scenarios/fig3_positioning.yaml"),
                              {"drives.gear_ratio=[101, 101, 50, 101, 101, 101]"});
  try {
    PlanScenario(bad);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("drives.rotor_inertia.2: J_m N^2 = 0.025"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("joint 'elbow'"), std::string::npos);
  }
}

TEST(ScenarioMove, TooShortPhaseAndMissingTargetAreErrors) {
  Scenario s = LoadScenario(test::SourcePath("scenarios/fig3_positioning.yaml"),
                            {"phases.1.duration=0.2"});
  try {
    PlanScenario(s);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("phases.1.duration: the planned move takes"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LoadScenario(test::SourcePath("scenarios/fig3_positioning.yaml"),
                            {"phases.1={controller: move, duration: 1.0}"}),
               ScenarioError);
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

TEST(ScenarioLaw, DefaultsByTaskAndValidatedAgainstIt) {
  const std::string fig4_path = test::SourcePath("scenarios/fig4_force.yaml");
  const Scenario s = LoadScenario(fig4_path);
  EXPECT_EQ(s.phases[0].law, "ft_pid");
  EXPECT_EQ(LoadScenario(test::SourcePath("scenarios/fig3_positioning.yaml")).phases[0].law,
            "joint_pid");
  EXPECT_EQ(LoadScenario(test::SourcePath("scenarios/hold.yaml")).phases[0].law, "joint_pd");
  try {
    LoadScenario(fig4_path, {"phases.0.law=joint_pid"});
    ADD_FAILURE() << "a joint law on a force task was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--set phases.0.law=joint_pid: phases.0.law: expected one of "
                                     "'ft_pid' 'compliance', got \"joint_pid\"");
  }
  // The resolved scenario names the law, so a re-run of it uses the same one.
  EXPECT_NE(ResolvedYaml(s).find("law: ft_pid"), std::string::npos);
}

// The resolved scenario writes each number as the shortest text that reads back as the same
// double (0.99, not yaml-cpp's 0.98999999999999999), an exponent with a point in its mantissa
// (5.0e-04, a float to YAML 1.1 readers such as PyYAML, where 5e-04 is a string); read again it
// gives the same doubles, 0.1 + 0.2 = 0.30000000000000004 included.
TEST(ScenarioResolved, NumbersAreTheShortestExactText) {
  const std::string fig4 = test::SourcePath("scenarios/fig4_force.yaml");
  const Scenario s = LoadScenario(
      fig4, {"environment.contact_solimp=[0.5, 0.99, 0.002]", "physics.timestep=0.0005",
             "environment.friction=0.30000000000000004"});
  const std::string y = ResolvedYaml(s);
  EXPECT_NE(y.find("contact_solimp: [0.5, 0.99, 0.002]"), std::string::npos) << y;
  EXPECT_NE(y.find("timestep: 5.0e-04\n"), std::string::npos);
  EXPECT_NE(y.find("friction: 0.30000000000000004\n"), std::string::npos);
  const std::string again = test::WriteFile(test::TempDir("resolved") + "/s.yaml", y);
  const Scenario r = LoadScenario(again);
  EXPECT_EQ(r.timestep, 0.0005);
  EXPECT_EQ(*r.friction, 0.1 + 0.2);
  EXPECT_EQ(*r.contact_solimp, Vec3(0.5, 0.99, 0.002));
}

}  // namespace
}  // namespace ftlab
