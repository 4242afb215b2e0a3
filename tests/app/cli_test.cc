// The ftlab binary end to end: exit codes 0/1/2/3 and one-line messages naming the file and key.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

TEST(Cli, RunHoldWritesResultsAndExits0) {
  const std::string out = test::TempDir("cli_hold");
  const auto r = test::RunFtlab("run scenarios/hold.yaml --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("results: " + out), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out + "/metrics.json"));
}

TEST(Cli, FailedBoundExits1AndSaysWhich) {
  const auto r = test::RunFtlab("run scenarios/hold.yaml --out " + test::TempDir("cli_fail") +
                                " --set expect.tcp_drift_max_m.max=1e-12");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("expect tcp_drift_max_m failed: value"), std::string::npos) << r.output;
}

TEST(Cli, BadInputExits2WithFileAndKey) {
  auto r = test::RunFtlab("validate scenarios/hold.yaml --set model.ft_sit=ft_site");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("model.ft_sit: unknown key; did you mean 'ft_site'?"), std::string::npos)
      << r.output;
  r = test::RunFtlab("run no/such/file.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no/such/file.yaml: cannot open scenario file"), std::string::npos);
  r = test::RunFtlab("run scenarios/hold.yaml --set model.force_sensor=nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("force sensor 'nope' not found (force sensors in the model: ft_force)"),
            std::string::npos)
      << r.output;
  r = test::RunFtlab("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Cli, DivergenceExits3WithDiagnosticAndNoResults) {
  const std::string out = test::TempDir("cli_div");
  const auto r = test::RunFtlab("run scenarios/hold.yaml --out " + out +
                                " --set 'loads.0.force=[0, 1e12, 0]'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("simulation diverged"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out + "/metrics.json"));
  EXPECT_FALSE(fs::exists(out + "/timeseries.csv"));
}

TEST(Cli, ValidateShippedScenarios) {
  const auto r = test::RunFtlab("validate scenarios/hold.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("scenarios/hold.yaml: ok"), std::string::npos);
}

}  // namespace
}  // namespace ftlab
