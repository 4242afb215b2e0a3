// Users' control laws: a law library loaded by path or name, its law made through the registry,
// its typed parameters validated like every other key, and every way a library can be wrong.
#include "scenario/law_library.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "control/compliance_law.h"
#include "scenario/run_plan.h"
#include "sim/runner.h"
#include "scenario/scenario.h"
#include "test_util.h"

namespace ftlab {
namespace {

const std::string kExample = std::string(FTLAB_LAW_DIR) + "/libftlab_admittance.so";

TEST(LawLibrary, TheExampleLawCommandsWhatItsEquationsSay) {
  std::string error;
  const UserLaw law = LoadUserLaw(kExample, "admittance", &error);
  ASSERT_TRUE(law.factory) << error;
  EXPECT_EQ(law.factory->tasks, std::vector<std::string>{"force_torque"});
  LawParams p;
  for (const LawParam& lp : law.factory->params) p[lp.name] = lp.def;
  p["admittance"] = 0.01;
  p["damping"] = 100;
  p["integral"] = 0;
  p["rotational_damping"] = 2;
  p["orientation_stiffness"] = 0;
  auto ctl = law.factory->make(p, 1e-3);
  LawInput in;
  in.in_contact = true;
  in.F_p = Vec3(0, 0, 20);
  in.feedback.f = Vec3(0, 0, 18);
  in.twist << 0, 0, 0.001, 0, 0.1, 0;
  ctl->Reset(in);
  const LawOutput out = ctl->Update(in);
  ASSERT_EQ(out.kind, LawOutput::Kind::kTcpWrench);
  // U_F = F_p + D (K_a (F_p - F_r) - v) = 20 + 100 (0.01 * 2 - 0.001) = 21.9 along z.
  EXPECT_NEAR((out.value.head<3>() - Vec3(0, 0, 21.9)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.value.tail<3>() - Vec3(0, -0.2, 0)).norm(), 0.0, 1e-12);
  // Before the touch it tracks the task's approach velocity.
  in.in_contact = false;
  in.v_p = Vec3(0, 0, 0.002);
  EXPECT_NEAR(ctl->Update(in).value[2], 100 * (0.002 - 0.001), 1e-12);
}

TEST(LawLibrary, WrongLibrariesAndNamesAreOneLineErrors) {
  std::string error;
  EXPECT_FALSE(LoadUserLaw(kExample, "impedance", &error).factory);
  EXPECT_NE(error.find("has no law 'impedance' (it has 'admittance')"), std::string::npos) << error;
  const std::string not_a_law = "/lib/x86_64-linux-gnu/libm.so.6";
  if (std::filesystem::exists(not_a_law)) {
    EXPECT_FALSE(LoadUserLaw(not_a_law, "admittance", &error).factory);
    EXPECT_NE(error.find("is no ftlab law library"), std::string::npos) << error;
  }
  const std::string junk = test::WriteFile(test::TempDir("junk") + "/libjunk.so", "not an ELF");
  EXPECT_FALSE(LoadUserLaw(junk, "admittance", &error).factory);
  EXPECT_NE(error.find("cannot load law library"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
  EXPECT_EQ(FindLawLibrary("no_such_law", "/"), "");
  EXPECT_EQ(FindLawLibrary(kExample, "/"), kExample);
}

TEST(LawRegistry, NamesAreUnique) {
  LawRegistry r;
  LawFactory f;
  f.name = "x";
  EXPECT_FALSE(r.Add(f));  // no make
  f.make = [](const LawParams&, double) { return std::unique_ptr<ControlLaw>(); };
  EXPECT_TRUE(r.Add(f));
  EXPECT_FALSE(r.Add(f));
  EXPECT_EQ(r.Names(), std::vector<std::string>{"x"});
}

// The shipped scenario with a users' law, with one edit.
std::string LoadError(const std::string& from, const std::string& to) {
  std::string text = test::ReadFile(test::SourcePath("scenarios/fig4_admittance.yaml"));
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const std::string dir = test::TempDir("law_scenario");
  text.replace(text.find("../mjcf/arm6.xml"), 16, test::SourcePath("mjcf/arm6.xml"));
  try {
    LoadScenario(test::WriteFile(dir + "/s.yaml", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LawScenario, ParametersAreTypedAndValidatedWithTheirPlace) {
  EXPECT_EQ(LoadError("admittance: 0.0025", "admittance: 0.0025"), "");
  const std::string typo = LoadError("integral: 300", "integrall: 300");
  EXPECT_NE(typo.find("s.yaml:30:"), std::string::npos) << typo;
  EXPECT_NE(typo.find("phases.0.law.params.integrall"), std::string::npos) << typo;
  const std::string range = LoadError("integral: 300", "integral: -1");
  EXPECT_NE(range.find("phases.0.law.params.integral"), std::string::npos) << range;
  EXPECT_NE(range.find("-1"), std::string::npos) << range;
  const std::string missing = LoadError("library: ftlab_admittance", "library: no_such_law");
  EXPECT_NE(missing.find("phases.0.law.library: law library 'no_such_law' not found"),
            std::string::npos)
      << missing;
  const std::string name = LoadError("name: admittance", "name: impedance");
  EXPECT_NE(name.find("phases.0.law.name:"), std::string::npos) << name;
}

TEST(LawScenario, TheLawRunsInThePlanAndTheResolvedScenarioNamesItsLibrary) {
  const Scenario s = LoadScenario(test::SourcePath("scenarios/fig4_admittance.yaml"));
  ASSERT_TRUE(s.phases[0].user_law);
  EXPECT_EQ(s.phases[0].law, "admittance");
  EXPECT_EQ(s.phases[0].law_params.at("integral"), 300);
  EXPECT_NE(ResolvedYaml(s).find(kExample), std::string::npos);
}

// A law registered by the embedding program (the Python module's way), without a library.
class ConstantTorque : public ControlLaw {
 public:
  ConstantTorque(double tau, bool throws, bool nan) : tau_(tau), throws_(throws), nan_(nan) {}
  const std::string& name() const override {
    static const std::string kName = "host_test";
    return kName;
  }
  void Reset(const LawInput&) override {}
  LawOutput Update(const LawInput& in) override {
    if (throws_ && in.t >= 0.05) throw std::runtime_error("broken law\nsecond line");
    LawOutput o;
    o.value = in.bias + Vec6::Constant(nan_ && in.t >= 0.05 ? std::nan("") : tau_);
    return o;
  }

 private:
  double tau_;
  bool throws_, nan_;
};

void RegisterTestLaw(const std::string& name, bool throws, bool nan) {
  LawFactory f;
  f.name = name;
  f.tasks = {"joint_pd"};
  f.params = {{"tau", "N*m", 0.0, -10.0, 10.0, "added torque"}};
  f.make = [throws, nan](const LawParams& p, double) {
    return std::make_unique<ConstantTorque>(p.at("tau"), throws, nan);
  };
  RegisterHostLaw(std::move(f));
}

RunResult RunHoldWith(const std::string& law) {
  Scenario s = LoadScenario(test::SourcePath("scenarios/hold.yaml"),
                            {"duration=0.2", "loads=[]", "phases.0.law=" + law});
  const RunPlan plan = PlanScenario(s);
  RunOptions o;
  o.write_outputs = false;
  return RunScenario(s, plan, o);
}

TEST(HostLaw, FoundByNameWithoutALibraryAndItsParamsValidated) {
  RegisterTestLaw("host_ok", false, false);
  const Scenario s = LoadScenario(test::SourcePath("scenarios/hold.yaml"),
                                  {"phases.0.law={name: host_ok, params: {tau: 0.5}}"});
  ASSERT_TRUE(s.phases[0].user_law);
  EXPECT_EQ(s.phases[0].user_law->library, "");
  EXPECT_EQ(s.phases[0].law_params.at("tau"), 0.5);
  // The resolved scenario names no library, so it loads again where the law is registered.
  EXPECT_EQ(ResolvedYaml(s).find("library"), std::string::npos);
  try {
    LoadScenario(test::SourcePath("scenarios/hold.yaml"),
                 {"phases.0.law={name: host_ok, params: {tau: 11}}"});
    ADD_FAILURE() << "tau 11 is beyond [-10, 10]";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phases.0.law.params.tau"), std::string::npos) << e.what();
  }
  try {
    LoadScenario(test::SourcePath("scenarios/hold.yaml"), {"phases.0.law={name: host_nope}"});
    ADD_FAILURE() << "an unknown law loads";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("law 'host_nope' is neither built in nor registered"), std::string::npos) << m;
    EXPECT_NE(m.find("'host_ok'"), std::string::npos) << m;
  }
}

TEST(HostLaw, ALawThatThrowsOrCommandsNaNStopsTheRunWithOneLine) {
  RegisterTestLaw("host_ok", false, false);  // (each test runs in its own process)
  RegisterTestLaw("host_throws", true, false);
  RegisterTestLaw("host_nan", false, true);
  const RunResult ok = RunHoldWith("{name: host_ok}");
  EXPECT_TRUE(ok.status == RunResult::Status::kOk ||
              ok.status == RunResult::Status::kExpectFailed) << ok.diagnostic;
  const RunResult thrown = RunHoldWith("{name: host_throws}");
  EXPECT_EQ(thrown.status, RunResult::Status::kDiverged);
  EXPECT_EQ(thrown.ExitCode(), 3);
  EXPECT_NE(thrown.diagnostic.find("control law 'host_throws' failed: broken law"),
            std::string::npos) << thrown.diagnostic;
  EXPECT_EQ(thrown.diagnostic.find('\n'), std::string::npos) << thrown.diagnostic;
  EXPECT_NE(thrown.diagnostic.find("t = 0.05"), std::string::npos) << thrown.diagnostic;
  const RunResult nan = RunHoldWith("{name: host_nan}");
  EXPECT_EQ(nan.status, RunResult::Status::kDiverged);
  EXPECT_NE(nan.diagnostic.find("control law 'host_nan' commanded a non-finite torque"),
            std::string::npos) << nan.diagnostic;
}

// A users' law declares flags and per-joint parameters as ftlab's own laws do: read by type,
// each entry in its range, with the key path in the message.
TEST(HostLaw, FlagAndJointParametersAreReadByTheirType) {
  LawFactory f;
  f.name = "host_typed";
  f.tasks = {"joint_pd"};
  f.params = {{"on", "", 1.0, 0.0, 1.0, "a switch", LawParam::Type::kFlag},
              {"k", "N*m/rad", 5.0, 0.0, 100.0, "per joint", LawParam::Type::kJoints},
              {"w", "rad/s", 1.0, 0.0, 10.0, "open at 0", LawParam::Type::kNumber, true}};
  f.make = [](const LawParams& p, double) { return std::make_unique<ConstantTorque>(0, false, false); };
  RegisterHostLaw(f);
  const std::string hold = test::SourcePath("scenarios/hold.yaml");
  const Scenario s = LoadScenario(
      hold, {"phases.0.law={name: host_typed, params: {on: false, k: [1, 2, 3, 4, 5, 6]}}"});
  EXPECT_EQ(s.phases[0].law_params.at("on"), 0.0);
  EXPECT_EQ(s.phases[0].law_params.at("k[0]"), 1.0);
  EXPECT_EQ(s.phases[0].law_params.at("k[5]"), 6.0);
  EXPECT_EQ(s.phases[0].law_params.at("w"), 1.0);
  EXPECT_EQ(s.phases[0].law_factory, s.phases[0].user_law->factory);
  const auto error = [&](const std::string& params) {
    try {
      LoadScenario(hold, {"phases.0.law={name: host_typed, params: " + params + "}"});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("{on: 3}").find("phases.0.law.params.on"), std::string::npos) << error("{on: 3}");
  EXPECT_NE(error("{k: [1, 2, 3]}").find("phases.0.law.params.k"), std::string::npos);
  EXPECT_NE(error("{k: [1, 2, 3, 4, 5, 101]}").find("in [0, 100]"), std::string::npos)
      << error("{k: [1, 2, 3, 4, 5, 101]}");
  EXPECT_NE(error("{w: 0}").find("in (0, 10]"), std::string::npos) << error("{w: 0}");
  // Names that would read as a group or a joint entry are refused when registered.
  for (const char* bad : {"a.b", "k[1]"}) {
    LawFactory g = f;
    g.name = "host_bad";
    g.params = {{bad, "", 0.0, 0.0, 1.0, ""}};
    EXPECT_THROW(RegisterHostLaw(g), InputError) << bad;
  }
  LawFactory flag = f;
  flag.name = "host_bad_flag";
  flag.params = {{"on", "", 0.5, 0.0, 1.0, "", LawParam::Type::kFlag}};
  EXPECT_THROW(RegisterHostLaw(flag), InputError);
}

// The task's own law runs a phase without `law:`: its factory, with the phase's gains.
TEST(TaskLaw, APhaseWithoutALawRunsItsTasksLawWithItsGains) {
  // hold.yaml's one phase is a joint_pd: its kp / kd are the phase's own keys.
  const Scenario s = LoadScenario(test::SourcePath("scenarios/hold.yaml"),
                                  {"phases.0.kd=[1, 2, 3, 4, 5, 6]"});
  EXPECT_FALSE(s.phases[0].user_law);
  ASSERT_NE(s.phases[0].law_factory, nullptr);
  EXPECT_EQ(s.phases[0].law_factory->name, "joint_pd");
  EXPECT_EQ(s.phases[0].law_params.at("kd[5]"), 6.0);
  EXPECT_EQ(s.phases[0].law_params.at("kp[3]"), 300.0);  // the file's
  EXPECT_EQ(s.phases[0].law_params.at("bias_compensation"), 1.0);
  const Scenario fig4 = LoadScenario(test::SourcePath("scenarios/fig4_force.yaml"));
  const Phase& ft = fig4.phases.back();
  ASSERT_NE(ft.law_factory, nullptr);
  EXPECT_EQ(ft.law_factory->name, "ft_pid");
  EXPECT_EQ(ft.law_params.at("force.ki"), 800.0);
  EXPECT_EQ(ft.law_params.size(), 19u);
}

TEST(HostLaw, SearchDirsFindBareLibraryNames) {
  const std::string dir = test::TempDir("law_search");
  std::filesystem::copy_file(kExample, dir + "/libsearched_law.so",
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(FindLawLibrary("searched_law", "/"), "");
  AddLawSearchDir(dir);
  EXPECT_EQ(FindLawLibrary("searched_law", "/"), dir + "/libsearched_law.so");
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// The baseline (control/compliance_law.h): a built-in law behind a factory, named as a string or
// as a map with typed params, served to force_torque phases only.
TEST(BuiltInFactoryLaw, ComplianceByNameTakesItsDefaultsAndTheResolvedScenarioStatesThem) {
  const Scenario s =
      LoadScenario(test::SourcePath("scenarios/fig4_force.yaml"), {"phases.0.law=compliance"});
  ASSERT_TRUE(s.phases[0].user_law);
  EXPECT_EQ(s.phases[0].law, "compliance");
  EXPECT_EQ(s.phases[0].user_law->library, "");
  const ComplianceParams d;
  EXPECT_EQ(s.phases[0].law_params.at("force_kp"), d.force_kp);
  EXPECT_EQ(s.phases[0].law_params.at("position_bandwidth"), d.position_bandwidth);
  const std::string resolved = ResolvedYaml(s);
  EXPECT_NE(resolved.find("force_kp"), std::string::npos) << resolved;
  EXPECT_EQ(resolved.find("library"), std::string::npos) << resolved;
  // The resolved text loads again to the same law and parameters.
  const std::string dir = test::TempDir("compliance_resolved");
  const Scenario again = LoadScenario(test::WriteFile(dir + "/scenario.yaml", resolved));
  EXPECT_EQ(again.phases[0].law, "compliance");
  EXPECT_EQ(again.phases[0].law_params, s.phases[0].law_params);
}

TEST(BuiltInFactoryLaw, ComplianceParamsAreValidatedAndOnlyForceTorquePhasesTakeIt) {
  const Scenario s = LoadScenario(test::SourcePath("scenarios/fig4_force.yaml"),
                                  {"phases.0.law={name: compliance, params: {force_kp: 3}}"});
  EXPECT_EQ(s.phases[0].law_params.at("force_kp"), 3);
  auto error = [](const std::string& file, const std::string& set) {
    try {
      LoadScenario(test::SourcePath(file), {set});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string range =
      error("scenarios/fig4_force.yaml", "phases.0.law={name: compliance, params: {damping: -1}}");
  EXPECT_NE(range.find("phases.0.law.params.damping"), std::string::npos) << range;
  // hold.yaml's phase is a joint_pd one.
  const std::string hold = error("scenarios/hold.yaml", "phases.0.law=compliance");
  EXPECT_NE(hold.find("phases.0.law: expected one of 'joint_pd'"), std::string::npos) << hold;
  const std::string hold_map = error("scenarios/hold.yaml", "phases.0.law={name: compliance}");
  EXPECT_NE(hold_map.find("serves force_torque, not a 'joint_pd' phase"), std::string::npos)
      << hold_map;
}

// The run with the baseline settles on the commanded force on the face (no load: the step
// window runs to the phase's end).
TEST(BuiltInFactoryLaw, ComplianceHoldsTheFig4ForceOnTheFace) {
  Scenario s = LoadScenario(test::SourcePath("scenarios/fig4_force.yaml"),
                            {"phases.0.law=compliance", "loads=[]", "expect={}"});
  const RunPlan plan = PlanScenario(s);
  RunOptions o;
  o.write_outputs = false;
  const RunResult r = RunScenario(s, plan, o);
  ASSERT_EQ(r.status, RunResult::Status::kOk) << r.diagnostic;
  ASSERT_TRUE(r.metrics.at("force_settling_time_s").is_number());
  EXPECT_LT(r.metrics.at("force_steady_state_error_pct").get<double>(), 0.1);
}

}  // namespace
}  // namespace ftlab
