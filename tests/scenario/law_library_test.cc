// Users' control laws: a law library loaded by path or name, its law made through the registry,
// its typed parameters validated like every other key, and every way a library can be wrong.
#include "scenario/law_library.h"

#include <gtest/gtest.h>

#include "scenario/run_plan.h"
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

}  // namespace
}  // namespace ftlab
