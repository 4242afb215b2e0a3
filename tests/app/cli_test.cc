// The ftlab binary end to end: exit codes 0/1/2/3 and one-line messages naming the file and key.
#include <fcntl.h>
#include <gtest/gtest.h>

#include <sstream>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <regex>
#include <nlohmann/json.hpp>

#include "scenario/scenario.h"
#include "io/run_folder.h"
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
  // The summary lists the metrics that apply, not the nulls.
  EXPECT_EQ(r.output.find(" null\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("  joint_error_final_rad "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("metrics do not apply to this run"), std::string::npos) << r.output;
}

TEST(Cli, SummaryPrintsTimesAtTheControllerResolution) {
  const auto r = test::RunFtlab("run scenarios/fig5_torque.yaml --out " + test::TempDir("cli_t"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  force_settling_time_s              0.023\n"), std::string::npos)
      << r.output;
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

TEST(Cli, DivergenceExits3WithDiagnosticAndItsEvidence) {
  const std::string out = test::TempDir("cli_div");
  const auto r = test::RunFtlab("run scenarios/hold.yaml --out " + out +
                                " --set 'loads.0.force=[0, 1e12, 0]' --video");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("simulation diverged"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("evidence: " + out), std::string::npos) << r.output;
  EXPECT_NE(test::ReadFile(out + "/metrics.json").find("\"status\": \"diverged\""),
            std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/timeseries.csv"));
  EXPECT_FALSE(fs::exists(out + "/video.mp4"));  // the video is of completed runs only
}

// A force phase that never reaches the surface fails loudly (exit 1), naming its closest
// approach, in `run` and in `check` - never a pass with every force metric null.
TEST(Cli, AForcePhaseThatNeverTouchesFailsNamingTheClosestApproach) {
  const std::string out = test::TempDir("never");
  // 2 mm from the face at 2 mm/s: 0.3 s is too short to reach it.
  const auto r = test::RunFtlab("run scenarios/fig4_force.yaml --set duration=0.3 --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("FAILED: phase 'force_operation' never touched the surface: the largest "
                          "|F_r| during the approach was "),
            std::string::npos)
      << r.output;
  const auto c = test::RunFtlab("check scenarios/fig4_force.yaml --set duration=0.3");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.output.find("never touched the surface"), std::string::npos) << c.output;
}

// Every executable and script answers --help with its usage, exit 0 and no work done (no build,
// no benchmark, no run); a missing required option is exit 2 saying which.
TEST(Cli, EveryExecutableAndScriptAnswersHelp) {
  const std::string bin = fs::path(FTLAB_BINARY).parent_path().string();
  std::vector<std::string> commands = {
      "'" + std::string(FTLAB_BINARY) + "' --help", "bash scripts/test_sanitize.sh -h",
      "/usr/bin/python3 tests/recompute/recompute_metrics.py --help",
      "bash tests/slurm/slurm_sweep_test.sh --help"};
  // Every script in scripts/, whatever its name: a new one cannot be left out.
  std::vector<std::string> scripts;
  for (const auto& e : fs::directory_iterator(test::SourcePath("scripts"))) {
    const std::string name = e.path().filename().string(), ext = e.path().extension().string();
    if (ext == ".sh") scripts.push_back("bash scripts/" + name + " --help");
    if (ext == ".py") scripts.push_back("/usr/bin/python3 scripts/" + name + " --help");
  }
  std::sort(scripts.begin(), scripts.end());
  EXPECT_GE(scripts.size(), 9u);
  commands.insert(commands.end(), scripts.begin(), scripts.end());
  if (fs::exists(bin + "/python/ftlab")) {  // the Python package (not in the ASan build)
    for (const char* py : {"examples/python/pi_force_law.py", "bench/python_law_bench.py"}) {
      commands.push_back("PYTHONPATH='" + bin + "/python' /usr/bin/python3 " + py + " --help");
    }
  }
  commands.push_back("'" + bin + "/ftlab_reference' --help");
  for (const char* b : {"ftlab_bench_loop", "ftlab_bench_sweep", "ftlab_bench_render", "ftlab_bench_ik"}) {
    if (fs::exists(bin + "/" + b)) commands.push_back("'" + bin + "/" + b + "' --help");  // not in ASan
  }
  for (const std::string& c : commands) {
    const auto r = test::RunShell(c);
    EXPECT_EQ(r.exit_code, 0) << c << "\n" << r.output;
    EXPECT_GT(r.output.size(), 20u) << c;
    EXPECT_EQ(r.output.find("Built target"), std::string::npos) << c << " built something";
    EXPECT_EQ(r.output.find("N jobs s"), std::string::npos) << c << " ran its benchmark";
    EXPECT_EQ(r.output.find("mj_step us"), std::string::npos) << c << " ran its benchmark";
  }
  const auto tune = test::RunFtlab("tune scenarios/fig4_force.yaml");
  EXPECT_EQ(tune.exit_code, 2);
  EXPECT_NE(tune.output.find("--loop is required"), std::string::npos) << tune.output;
}

// Paths on the command line resolve against the working directory; `check` finds the shipped
// scenarios from any folder; radians beyond a turn are refused as a likely unit slip.
TEST(Cli, CommandLinePathsResolveAgainstTheWorkingDirectory) {
  const std::string exe = "'" + std::string(FTLAB_BINARY) + "'";
  const auto from_elsewhere = test::RunShell("cd / && " + exe + " check");
  EXPECT_EQ(from_elsewhere.exit_code, 0) << from_elsewhere.output;
  size_t shipped = 0;  // every scenario file of the repository's scenarios/
  for (const auto& e : std::filesystem::directory_iterator(test::SourcePath("scenarios"))) {
    shipped += e.path().extension() == ".yaml";
  }
  EXPECT_NE(from_elsewhere.output.find(std::to_string(shipped) + " scenarios: " +
                                       std::to_string(shipped) + " passed, 0 failed"),
            std::string::npos)
      << from_elsewhere.output;
  const auto mjcf = test::RunFtlab("validate scenarios/hold.yaml --set model.mjcf=mjcf/arm6.xml");
  EXPECT_EQ(mjcf.exit_code, 0) << mjcf.output;
  const auto rad = test::RunFtlab(
      "validate scenarios/fig4_force.yaml --set initial.pose.orientation.degrees=false");
  EXPECT_EQ(rad.exit_code, 2);
  EXPECT_NE(rad.output.find("initial.pose.orientation.values: angle 85 rad is more than a whole "
                            "turn"),
            std::string::npos)
      << rad.output;
}

TEST(Cli, ValidateShippedScenarios) {
  const auto r = test::RunFtlab("validate scenarios/hold.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("scenarios/hold.yaml: ok"), std::string::npos);
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

TEST(CliOrient, RpyToQuaternionKnownValue) {
  // RPY(45, 45, 45): q = (cr cp cy + sr sp sy, sr cp cy - cr sp sy, cr sp cy + sr cp sy,
  // cr cp sy - sr sp cy) with c = cos 22.5, s = sin 22.5.
  const double c = std::cos(M_PI / 8), s = std::sin(M_PI / 8);
  const double w = c * c * c + s * s * s, x = s * c * c - c * s * s;
  const double y = c * s * c + s * c * s, z = c * c * s - s * s * c;
  const auto r = test::RunFtlab("orient --from rpy --deg 45 45 45 --to quat");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["quat"][0].get<double>(), w, 1e-12);
  EXPECT_NEAR(j["quat"][1].get<double>(), x, 1e-12);
  EXPECT_NEAR(j["quat"][2].get<double>(), y, 1e-12);
  EXPECT_NEAR(j["quat"][3].get<double>(), z, 1e-12);
}

TEST(CliOrient, EveryFormPrintedAndLockFlagged) {
  const auto r = test::RunFtlab("orient --from rpy --deg 10 90 30");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j.size(), 17u + 2u);  // 17 forms + units + sequence_convention
  EXPECT_TRUE(j["rpy"]["gimbal_lock"].get<bool>());
  EXPECT_EQ(j["oa"]["a"].size(), 3u);
  const auto bad = test::RunFtlab("orient --from oa 0 1 0 0 0.6 0.8");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("not orthogonal"), std::string::npos);
  EXPECT_EQ(test::RunFtlab("orient --from ypr 1 2 3").exit_code, 2);
}

TEST(CliIk, ConvergedExits0UnreachableExits1) {
  auto r = test::RunFtlab(
      "ik --model mjcf/arm6.xml --site tcp --pos 0.5 0.1 0.35 --orient rpy 0 85 0 --deg "
      "--seed 0 -90 90 -90 -90 0 --mode jacobian-free");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_LT(j["position_error"].get<double>(), 1e-6);
  EXPECT_EQ(j["residual"], "rpy");
  EXPECT_EQ(j["q"].size(), 6u);
  r = test::RunFtlab("ik --model mjcf/arm6.xml --site tcp --pos 3 0 0.3 --orient quat 1 0 0 0 "
                     "--budget-ms 20");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("ftlab: ik: target not reached"), std::string::npos);
  const size_t open = r.output.find('{');
  j = nlohmann::json::parse(r.output.substr(open, r.output.rfind('}') + 1 - open));
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_GT(j["position_error"].get<double>(), 1.0);
  EXPECT_EQ(test::RunFtlab("ik --model mjcf/arm6.xml --site nope --pos 0 0 0 --orient rpy 0 0 0")
                .exit_code,
            2);
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

TEST(CliCheck, ShippedScenariosPassAndARegressionExits1) {
  auto r = test::RunFtlab("check");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("scenarios: "), std::string::npos);
  EXPECT_NE(r.output.find("0 failed"), std::string::npos) << r.output;
  r = test::RunFtlab("check scenarios/fig5_torque.yaml --set phases.0.gains.feedforward=false "
                     "--set phases.0.gains.torque.ki=20 --set phases.0.gains.force.ki=20");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("FAIL"), std::string::npos);
}

TEST(CliSweep, WritesOneRowPerVariant) {
  const std::string out = test::TempDir("sweep");
  const auto r = test::RunFtlab("sweep scenarios/hold.yaml --vary duration=0.6,0.8 "
                                "--vary 'loads.0.force=[0,10,0],[0,20,0]' --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = test::ReadFile(out + "/sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4);  // header + 2 x 2 variants
  EXPECT_EQ(csv.rfind("duration,loads.0.force,exit_code,", 0), 0u) << csv.substr(0, 80);
  EXPECT_NE(csv.find("\"[0,20,0]\""), std::string::npos);
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// One variant's MuJoCo error (a stack too small for the contact) and another's physics fault stop
// only their own runs: every other variant finishes, on two threads, and each row says why.
TEST(CliSweep, DivergingVariantsAreExit3OnTheirRowsAndTheOthersFinish) {
  const std::string dir = test::TempDir("diverge");
  std::string xml = test::ReadFile(test::SourcePath("mjcf/arm6.xml"));
  const size_t at = xml.find("<size ");
  ASSERT_NE(at, std::string::npos);
  xml.insert(at + 6, "nstack=\"240\" ");  // loads, but overflows MuJoCo's stack at contact
  // Without the dome: at qpos0 (where MuJoCo compiles the model) the arm passes through it, and
  // those contacts would overflow this stack already at load.
  const size_t dome = xml.find("<geom name=\"dome\"");
  ASSERT_NE(dome, std::string::npos);
  xml.erase(dome, xml.find("/>", dome) + 2 - dome);
  const std::string tiny = test::WriteFile(dir + "/tiny_stack.xml", xml);
  const auto r = test::RunFtlab("sweep scenarios/fig4_force.yaml --jobs 2 --vary model.mjcf=" +
                                test::SourcePath("mjcf/arm6.xml") + "," + tiny +
                                " --vary phases.0.gains.force.ki=800,1e7 --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("MuJoCo error: Stack overflow"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("FT sensor overload"), std::string::npos) << r.output;
  std::stringstream csv(test::ReadFile(dir + "/sweep.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> exits;
  while (std::getline(csv, line)) {
    std::stringstream row(line);
    std::string mjcf, ki, code;
    std::getline(row, mjcf, ',');
    std::getline(row, ki, ',');
    std::getline(row, code, ',');
    exits.push_back(code);
  }
  // Rows in the product's order (first axis fastest): the good model with ki 800 passes.
  EXPECT_EQ(exits, (std::vector<std::string>{"0", "3", "3", "3"}));
  // Each failed row carries its diagnostic in the last column.
  const std::string table = test::ReadFile(dir + "/sweep.csv");
  EXPECT_NE(table.find(",MuJoCo error: Stack overflow at t = "), std::string::npos) << table;
  EXPECT_NE(table.find(",FT sensor overload: |F| = "), std::string::npos);
}

TEST(CliSweep, ParallelJobsGiveTheSameTable) {
  const std::string a = test::TempDir("jobs1"), b = test::TempDir("jobs2");
  const std::string vary = "sweep scenarios/hold.yaml --vary duration=0.6,0.7,0.8 --vary "
                           "'phases.0.kp=[3000,3000,3000,300,300,300],[2000,2000,2000,200,200,200]'";
  ASSERT_EQ(test::RunFtlab(vary + " --jobs 1 --out " + a).exit_code, 0);
  ASSERT_EQ(test::RunFtlab(vary + " --jobs 2 --out " + b).exit_code, 0);
  EXPECT_EQ(test::ReadFile(a + "/sweep.csv"), test::ReadFile(b + "/sweep.csv"));
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

const char* kShardVary =
    " --vary phases.0.gains.torque.ki=800,1200,1600 --vary phases.0.gains.force.ki=800,1200";

// All shards merged give the unsharded table, byte for byte; a missing or foreign part is refused.
TEST(CliSweep, ShardsMergedEqualTheUnshardedTable) {
  const std::string whole = test::TempDir("whole"), parts = test::TempDir("parts");
  const std::string base = std::string("sweep scenarios/fig5_torque.yaml") + kShardVary;
  ASSERT_EQ(test::RunFtlab(base + " --out " + whole).exit_code, 0);
  for (int k = 1; k <= 4; ++k) {  // 6 variants in 4 shards: 2, 2, 1, 1
    const auto r = test::RunFtlab(base + " --jobs 1 --shard " + std::to_string(k) + "/4 --out " + parts);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("part-" + std::to_string(k) + "-of-4.json"), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(parts + "/sweep.csv"));  // parts only, until merged
  const auto m = test::RunFtlab("sweep --merge " + parts);
  ASSERT_EQ(m.exit_code, 0) << m.output;
  const std::string merged = test::ReadFile(parts + "/sweep.csv");
  EXPECT_EQ(merged, test::ReadFile(whole + "/sweep.csv"));
  EXPECT_EQ(std::count(merged.begin(), merged.end(), '\n'), 1 + 6);

  // A missing shard.
  std::filesystem::remove(parts + "/part-3-of-4.json");
  auto bad = test::RunFtlab("sweep --merge " + parts);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("shard 3 of 4 is missing"), std::string::npos) << bad.output;
  // A part of another sweep (different --set) in the same folder.
  ASSERT_EQ(test::RunFtlab(base + " --set duration=0.25 --shard 3/4 --out " + parts).exit_code, 0);
  bad = test::RunFtlab("sweep --merge " + parts);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("part-3-of-4.json: belongs to a different sweep"), std::string::npos)
      << bad.output;
  EXPECT_EQ(test::RunFtlab("sweep scenarios/fig5_torque.yaml" + std::string(kShardVary) +
                           " --shard 5/4").exit_code, 2);
}

// The Slurm script end to end, with a stand-in sbatch that runs the array's tasks one after
// another (with the SLURM_ARRAY_* variables Slurm sets) and then the merge job.
TEST(CliSweep, SlurmScriptRunsShardsAndMerges) {
  const std::string dir = test::TempDir("slurm"), whole = test::TempDir("whole");
  std::filesystem::create_directories(dir + "/bin");
  test::WriteFile(dir + "/bin/sbatch", R"(#!/usr/bin/env bash
array="" wrap="" args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --array=*) array=${1#--array=} ;;
    --wrap=*) wrap=${1#--wrap=} ;;
    --parsable|--job-name=*|--cpus-per-task=*|--output=*|--dependency=*|--chdir=*|--export=*) ;;
    *) args+=("$1") ;;
  esac
  shift
done
echo "array=$array wrap=$wrap" >> "$(dirname "$0")/calls.log"
if [ -n "$wrap" ]; then bash -c "$wrap" > /dev/null || exit 1; echo 43; exit 0; fi
lo=${array%-*} hi=${array#*-}
for ((k = lo; k <= hi; k++)); do
  SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_MIN=$lo SLURM_ARRAY_TASK_COUNT=$((hi - lo + 1)) \
    SLURM_CPUS_PER_TASK=2 "${args[@]}" > /dev/null || exit 1
done
echo 42
)");
  std::filesystem::permissions(dir + "/bin/sbatch", std::filesystem::perms::owner_all);
  const std::string scenario = std::string("scenarios/fig5_torque.yaml") + kShardVary;
  ASSERT_EQ(test::RunFtlab("sweep " + scenario + " --out " + whole).exit_code, 0);
  const auto r = test::RunShell("PATH='" + dir + "/bin':\"$PATH\" FTLAB='" + FTLAB_BINARY +
                                "' scripts/sweep_slurm.sh submit 3 " + dir + "/out " + scenario);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("submitted array job 42 (3 tasks) and merge job 43"), std::string::npos)
      << r.output;
  for (int k = 1; k <= 3; ++k) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/part-" + std::to_string(k) + "-of-3.json"));
  }
  EXPECT_EQ(test::ReadFile(dir + "/out/sweep.csv"), test::ReadFile(whole + "/sweep.csv"));
  const std::string calls = test::ReadFile(dir + "/bin/calls.log");
  EXPECT_NE(calls.find("array=1-3"), std::string::npos) << calls;
  EXPECT_NE(calls.find("sweep --merge"), std::string::npos) << calls;
}

// Progress lines go to a terminal only: piped output (CI, logs) stays clean.
TEST(CliProgress, QuietWhenStderrIsNotATerminal) {
  const auto r = test::RunFtlab("check scenarios/hold.yaml");
  EXPECT_EQ(r.output.find("\r"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("ETA"), std::string::npos);
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// MJCF problems through the whole CLI: each broken model is a clean exit 2 whose message names the
// model file (and what is wrong); seeded truncations and byte garbage never crash or hang.
TEST(CliMjcfMutation, BrokenModelsAreCleanErrorsNamingTheFile) {
  const std::string dir = test::TempDir("mjcf");
  const std::string xml = test::ReadFile(test::SourcePath("mjcf/arm6.xml"));
  std::string scenario = test::ReadFile(test::SourcePath("scenarios/fig5_torque.yaml"));
  const size_t at = scenario.find("../mjcf/arm6.xml");
  ASSERT_NE(at, std::string::npos);
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string x = xml;
    const size_t p = x.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    if (p != std::string::npos) x.replace(p, from.size(), to);
    return x;
  };
  struct Case {
    std::string name, xml, expect;  // expect: a phrase of the message ("" = any clean error)
  };
  std::vector<Case> cases = {
      {"slide_joint", edit("<joint name=\"elbow\" class=\"size3\"", "<joint name=\"elbow\" type=\"slide\" class=\"size3\""), "is not a hinge"},
      {"five_joints", std::regex_replace(edit("<joint name=\"wrist_3\" class=\"size1\"/>", ""),
                                         std::regex("<motor name=\"wrist_3\"[^>]*>|<keyframe>[^]*</keyframe>"), ""),
       "expected 6 joints"},
      {"seven_joints", edit("<joint name=\"wrist_3\" class=\"size1\"/>",
                            "<joint name=\"wrist_3\" class=\"size1\"/><joint name=\"extra\" class=\"size1\" axis=\"1 0 0\"/>"),
       ""},
      {"no_force_sensor", edit("<force name=\"ft_force\" site=\"ft_site\"/>", ""), "force sensor 'ft_force' not found"},
      {"no_torque_sensor", edit("<torque name=\"ft_torque\" site=\"ft_site\"/>", ""), "torque sensor 'ft_torque' not found"},
      {"sensor_on_tcp", edit("<torque name=\"ft_torque\" site=\"ft_site\"/>", "<torque name=\"ft_torque\" site=\"tcp\"/>"), "is on site 'tcp'"},
      {"no_motor", edit("<motor name=\"elbow\" joint=\"elbow\" class=\"size3\"/>", ""), "has no <motor> actuator"},
      {"no_tcp", edit("<site name=\"tcp\"", "<site name=\"tool_tip\""), "site 'tcp' not found"},
      {"not_xml", "this is not XML\n", "cannot load MJCF"},
      {"empty", "", "cannot load MJCF"},
  };
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<size_t> pos(0, xml.size() - 1);
  for (int k = 0; k < 8; ++k) cases.push_back({"truncated" + std::to_string(k), xml.substr(0, pos(rng)), ""});
  for (int k = 0; k < 8; ++k) {
    std::string g = xml;
    for (int j = 0; j < 4; ++j) g[pos(rng)] = static_cast<char>(rng() & 0xff);
    cases.push_back({"garbage" + std::to_string(k), g, "?"});  // may still be a valid model
  }
  // The model file missing altogether.
  {
    std::string s = scenario;
    s.replace(at, 16, dir + "/missing.xml");
    test::WriteFile(dir + "/missing.yaml", s);
    const auto r = test::RunFtlab("validate " + dir + "/missing.yaml");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("missing.xml"), std::string::npos) << r.output;
  }
  for (const Case& c : cases) {
    const std::string model = test::WriteFile(dir + "/" + c.name + ".xml", c.xml);
    std::string s = scenario;
    s.replace(at, 16, model);
    const std::string path = test::WriteFile(dir + "/" + c.name + ".yaml", s);
    const auto r = test::RunFtlab("validate " + path);
    if (c.expect == "?" && r.exit_code == 0) continue;  // garbage that left a valid model
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.name + ".xml"), std::string::npos) << c.name << ": " << r.output;
    if (!c.expect.empty() && c.expect != "?") {
      EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.name << ": " << r.output;
    }
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << c.name << ": " << r.output;
  }
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// SIGINT / SIGTERM during a run: exit 128 + signal, and the folder's earlier complete set
// untouched - no file of the interrupted run under a final name (that would look complete),
// no staging folder or .partial litter beside it.
using test::StagingExists;

int InterruptRun(int sig, const std::string& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_RDWR);
    dup2(null, 0), dup2(null, 1), dup2(null, 2);
    if (chdir(FTLAB_SOURCE_DIR) != 0) _exit(99);
    execl(FTLAB_BINARY, FTLAB_BINARY, "run", "scenarios/fig3_positioning.yaml", "--set",
          "duration=600", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(98);
  }
  // Wait until the run is stepping (its staging folder is being written), then interrupt.
  for (int i = 0; i < 3000 && !StagingExists(out); ++i) usleep(10000);
  EXPECT_TRUE(StagingExists(out));
  usleep(100000);
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

TEST(CliInterrupt, SigintAndSigtermLeaveTheEarlierSetUntouched) {
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string out = test::TempDir("run" + std::to_string(sig));
    // (exit 1: 0.2 s without the load leaves hold's bounds null; a complete set all the same)
    ASSERT_EQ(test::RunFtlab("run scenarios/hold.yaml --set duration=0.2 --set 'loads=[]' --out " +
                             out).exit_code, 1);
    const std::string before = test::ReadFile(out + "/manifest.json");
    EXPECT_EQ(InterruptRun(sig, out), 128 + sig);
    EXPECT_EQ(test::ReadFile(out + "/manifest.json"), before);
    EXPECT_EQ(VerifyManifest(out), "");
    EXPECT_FALSE(StagingExists(out));
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(out)) left.push_back(e.path().filename());
    std::sort(left.begin(), left.end());
    EXPECT_EQ(left, (std::vector<std::string>{"manifest.json", "metrics.json", "scenario.yaml",
                                              "timeseries.csv"}));
  }
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// ftlab tune from a detuned force loop: the gain it writes meets every bound the shipped
// scenario is regression-checked against (an independent judge), the fragment applies through
// --set-file, and the run with it reproduces the "after" numbers the tuner reported.
// tune tunes ftlab's built-in laws; a phase under a users' law is not silently "tuned".
TEST(CliTune, APhaseUnderAUsersLawIsNotTuned) {
  const auto r = test::RunFtlab("tune scenarios/fig4_admittance.yaml --loop force --out " +
                                test::TempDir("tune_user") + "/g.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no force_torque phase to tune for --loop force (a phase under a "
                          "users' law is tuned through its law.params"),
            std::string::npos)
      << r.output;
}

// --key tunes a named key (here the baseline law's force integral) on the loop's criteria: from
// K_iF = 25, where Fig. 4's force never settles before the load, to a gain with which the run
// settles (judged by the run's own metrics.json, not by the tuner's table).
TEST(CliTune, KeyTunesTheNamedKeyAndAKeyWithoutANumberIsOneLine) {
  const std::string dir = test::TempDir("tune_key");
  const std::string frag = dir + "/force_gains.yaml";
  const std::string base = "scenarios/fig4_force.yaml --loop force --span 4 "
                           "--set phases.0.law.name=compliance ";
  const auto t = test::RunFtlab("tune " + base + "--set phases.0.law.params.force_ki=25 "
                                "--key phases.0.law.params.force_ki --out " + frag);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find("keys: phases.0.law.params.force_ki"), std::string::npos) << t.output;
  EXPECT_NE(test::ReadFile(frag).find("--key phases.0.law.params.force_ki"), std::string::npos);
  const auto keys = ReadOverridesFile(frag);
  ASSERT_EQ(keys.size(), 1u);
  ASSERT_EQ(keys[0].rfind("phases.0.law.params.force_ki=", 0), 0u) << keys[0];
  EXPECT_GT(std::stod(keys[0].substr(keys[0].find('=') + 1)), 25.0);
  auto settling = [&](const std::string& out, const std::string& set) {
    test::RunFtlab("run scenarios/fig4_force.yaml --set phases.0.law.name=compliance " + set +
                   " --out " + out);
    return nlohmann::json::parse(test::ReadFile(out + "/metrics.json"))["metrics"]
        ["force_settling_time_s"];
  };
  EXPECT_TRUE(settling(dir + "/before", "--set phases.0.law.params.force_ki=25").is_null());
  EXPECT_TRUE(settling(dir + "/after", "--set-file " + frag).is_number());
  for (const std::string& key : {"phases.0.nope.x", "phases.0.law.name", "phases.7.duration"}) {
    const auto e = test::RunFtlab("tune " + base + "--key " + key + " --out " + dir + "/x.yaml");
    EXPECT_EQ(e.exit_code, 2) << key;
    EXPECT_NE(e.output.find("tune --key " + key + ": the resolved scenario has no number there"),
              std::string::npos)
        << e.output;
  }
  const auto zero = test::RunFtlab("tune " + base + "--set phases.0.law.params.force_ki=0 --key "
                                   "phases.0.law.params.force_ki --out " + dir + "/x.yaml");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.output.find("the scenario's value is 0; expected a positive number"),
            std::string::npos)
      << zero.output;
}

// Robust tuning: one sample of measurement delay makes Fig. 5 unstable with its shipped gains;
// tuned over {the scenario's plant, the delayed plant} for the worst of them, the tied integral
// gains and the reference model's response time restore every shipped bound on the delayed
// plant (judged by that run's own metrics) and keep them on the nominal one.
TEST(CliTune, GainsTunedOverPlantsRestoreFig5UnderAOneSampleDelay) {
  const std::string dir = test::TempDir("robust");
  const std::string frag = dir + "/gains.yaml";
  const auto t = test::RunFtlab("tune scenarios/fig5_torque.yaml --loop torque --plant plant.delay.measurement=1 "
                                "--gain phases.0.gains.force.ki,phases.0.gains.torque.ki "
                                "--gain phases.0.gains.response_time_constant --out " + frag);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const auto keys = ReadOverridesFile(frag);
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_EQ(keys[0].substr(keys[0].find('=')), keys[1].substr(keys[1].find('=')));  // tied
  const auto shipped = test::RunFtlab("run scenarios/fig5_torque.yaml --set plant.delay.measurement=1 --out " + dir + "/a");
  EXPECT_NE(shipped.exit_code, 0) << shipped.output;
  for (const char* delay : {"0", "1"}) {
    const std::string out = dir + "/tuned" + delay;
    const auto r = test::RunFtlab("run scenarios/fig5_torque.yaml --set-file " + frag +
                                  " --set plant.delay.measurement=" + delay + " --out " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto m = nlohmann::json::parse(test::ReadFile(out + "/metrics.json"))["metrics"];
    EXPECT_LE(m["contact_torque_overshoot_pct"].get<double>(), 0.5);
    EXPECT_LE(m["contact_torque_settling_time_s"].get<double>(), 0.05);
  }
  const auto bad = test::RunFtlab("tune scenarios/fig5_torque.yaml --loop torque --plant 'plant.delay.measurement' --out " + dir + "/x.yaml");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("is no KEY=VALUE"), std::string::npos) << bad.output;
  const auto bad2 = test::RunFtlab("tune scenarios/fig5_torque.yaml --loop torque --plant plant.delay.measurment=1 --out " + dir + "/x.yaml");
  EXPECT_EQ(bad2.exit_code, 2);
  EXPECT_NE(bad2.output.find("did you mean 'measurement'"), std::string::npos) << bad2.output;
}

// --truth judges the criteria on the ground-truth contact wrench: from the detuned k_i = 100 the
// tuned gain meets the contact goals (as the run's own metrics.json says), and the fragment
// names the contact metrics and the option.
TEST(CliTune, TruthJudgesTheContactWrench) {
  const std::string dir = test::TempDir("tune_truth");
  const std::string frag = dir + "/force_gains.yaml";
  const auto t = test::RunFtlab("tune scenarios/fig4_force.yaml --loop force --truth "
                                "--set phases.0.gains.force.ki=100 --out " + frag);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const std::string text = test::ReadFile(frag);
  EXPECT_NE(text.find("--loop force --truth"), std::string::npos) << text;
  EXPECT_NE(text.find("#   contact_force_steady_state_error_pct: "), std::string::npos) << text;
  EXPECT_EQ(text.find("#   force_steady_state_error_pct: "), std::string::npos) << text;
  const auto r = test::RunFtlab("run scenarios/fig4_force.yaml --out " + dir + "/tuned --set-file " + frag);
  ASSERT_NE(r.exit_code, 3) << r.output;
  const auto m = nlohmann::json::parse(test::ReadFile(dir + "/tuned/metrics.json"))["metrics"];
  EXPECT_LE(m["contact_force_overshoot_pct"].get<double>(), 0.1);
  EXPECT_LE(m["contact_force_steady_state_error_pct"].get<double>(), 0.1);
  EXPECT_LE(m["contact_force_settling_time_s"].get<double>(), 0.05);
  // The detuned start misses the contact's steady state.
  const auto d = test::RunFtlab("run scenarios/fig4_force.yaml --out " + dir + "/detuned "
                                "--set phases.0.gains.force.ki=100");
  const auto md = nlohmann::json::parse(test::ReadFile(dir + "/detuned/metrics.json"))["metrics"];
  EXPECT_GT(md["contact_force_steady_state_error_pct"].get<double>(), 0.1);
  // The position loop has no contact wrench to judge: one line, exit 2.
  const auto pos = test::RunFtlab("tune scenarios/fig3_positioning.yaml --loop position --truth --out " + dir + "/p.yaml");
  EXPECT_EQ(pos.exit_code, 2) << pos.output;
  EXPECT_NE(pos.output.find("tune --truth: judges the contact wrench; expected --loop force or torque"),
            std::string::npos) << pos.output;
}

TEST(CliTune, DetunedForceLoopIsTunedBackWithinTheShippedBounds) {
  const std::string dir = test::TempDir("tune");
  const std::string frag = dir + "/force_gains.yaml";
  const auto t = test::RunFtlab("tune scenarios/fig4_force.yaml --loop force "
                                "--set phases.0.gains.force.ki=100 --out " + frag);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find("gain "), std::string::npos);
  const std::string text = test::ReadFile(frag);
  EXPECT_NE(text.find("# before: gain 100,"), std::string::npos) << text;
  EXPECT_NE(text.find("force_recovery_time_s"), std::string::npos);
  const auto keys = ReadOverridesFile(frag);
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_EQ(keys[0].rfind("phases.0.gains.force.ki=", 0), 0u) << keys[0];
  const double ki = std::stod(keys[0].substr(keys[0].find('=') + 1));
  EXPECT_GT(ki, 300.0);  // the detuned 100 fails the bounds (checked below), the tuned gain not
  // Ranked by sub-sample settling: the pick lies within the range that ties at the controller
  // period, and that range holds more than the pick (without the ranking they would tie).
  const size_t eq = text.find("# Equal at the controller period");
  ASSERT_NE(eq, std::string::npos) << text;
  const size_t g = text.find("gains ", eq) + 6;
  const double lo = std::stod(text.substr(g)), hi = std::stod(text.substr(text.find(" .. ", g) + 4));
  EXPECT_LE(lo, ki);
  EXPECT_GE(hi, ki);
  EXPECT_GT(hi / lo, 1.05) << text;
  // The detuned start fails the shipped bounds; the tuned gain passes them all.
  EXPECT_EQ(test::RunFtlab("run scenarios/fig4_force.yaml --out " + dir + "/detuned "
                           "--set phases.0.gains.force.ki=100").exit_code, 1);
  const auto r = test::RunFtlab("run scenarios/fig4_force.yaml --out " + dir + "/tuned --set-file " + frag);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The run reproduces the "after" metrics of the fragment's comments, digit for digit.
  const auto metrics = nlohmann::json::parse(test::ReadFile(dir + "/tuned/metrics.json"))["metrics"];
  const std::string after = text.substr(text.find("# after:"));
  int compared = 0;
  for (const char* m : {"force_settling_time_s", "force_recovery_time_s", "force_overshoot_pct",
                        "force_steady_state_error_pct"}) {
    const size_t at = after.find(std::string("#   ") + m + ": ");
    ASSERT_NE(at, std::string::npos) << m;
    const size_t v = at + 6 + std::string(m).size();
    EXPECT_EQ(after.substr(v, after.find('\n', v) - v), metrics[m].dump()) << m;
    ++compared;
  }
  EXPECT_EQ(compared, 4);
  // --set wins over --set-file.
  EXPECT_EQ(test::RunFtlab("run scenarios/fig4_force.yaml --out " + dir + "/both --set-file " + frag +
                           " --set phases.0.gains.force.ki=100").exit_code, 1);
  // Nothing to tune: a clean error.
  const auto none = test::RunFtlab("tune scenarios/hold.yaml --loop force --out " + dir + "/x.yaml");
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("no force_torque phase to tune"), std::string::npos) << none.output;
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// Baselines catch a change the bounds let through: the force feed-forward off moves fig4's
// overshoot from 0.075% to 0.237% (its bound is 0.5%).
TEST(CliBaseline, FeedForwardOffPassesTheBoundsButFailsTheBaselineWithATable) {
  const std::string junit = test::TempDir("junit") + "/check.xml";
  const auto ok = test::RunFtlab("check scenarios/fig4_force.yaml --baseline tests/baselines");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  const auto off = test::RunFtlab("check scenarios/fig4_force.yaml --baseline tests/baselines "
                                  "--set phases.0.gains.feedforward=false --junit " + junit);
  EXPECT_EQ(off.exit_code, 1) << off.output;
  EXPECT_EQ(off.output.find("FAIL"), std::string::npos) << "a bound failed: " << off.output;
  EXPECT_NE(off.output.find("metrics differ from tests/baselines/fig4_force.json"),
            std::string::npos) << off.output;
  EXPECT_TRUE(std::regex_search(off.output, std::regex(
      R"(force_overshoot_pct\s+0\.0752\d*\s+0\.2367\d*\s+\+215%)"))) << off.output;
  const std::string xml = test::ReadFile(junit);
  EXPECT_NE(xml.find("<testsuite name=\"ftlab check\" tests=\"1\" failures=\"1\">"),
            std::string::npos) << xml;
  EXPECT_NE(xml.find("force_overshoot_pct: baseline 0.0752225, now 0.236787 (+215%)"),
            std::string::npos) << xml;
}

TEST(CliBaseline, UpdateKeepsTheTolerancesAndAMissingBaselineFails) {
  const std::string dir = test::TempDir("baselines");
  const auto none = test::RunFtlab("check scenarios/hold.yaml --baseline " + dir);
  EXPECT_EQ(none.exit_code, 1) << none.output;
  EXPECT_NE(none.output.find("no baseline " + dir + "/hold.json"), std::string::npos);
  ASSERT_EQ(test::RunFtlab("check scenarios/hold.yaml --baseline " + dir + " --update-baseline")
                .exit_code, 0);
  // A widened tolerance survives --update-baseline; a run within it passes.
  nlohmann::json b = nlohmann::json::parse(test::ReadFile(dir + "/hold.json"));
  EXPECT_EQ(b["metrics"]["tcp_disturbance_peak_m"]["rel"], 1e-3);
  b["metrics"]["tcp_disturbance_peak_m"]["rel"] = 0.5;
  test::WriteFile(dir + "/hold.json", b.dump(2));
  const auto push = test::RunFtlab("check scenarios/hold.yaml --baseline " + dir +
                                   " --set 'loads.0.force=[0, 24, 0]'");
  // 20 N -> 24 N: the peak moves 20% (within 50%), other load metrics beyond 0.1%.
  EXPECT_EQ(push.output.find("\n  tcp_disturbance_peak_m "), std::string::npos) << push.output;
  EXPECT_NE(push.output.find("\n  tcp_drift_max_m "), std::string::npos) << push.output;
  EXPECT_EQ(push.exit_code, 1) << push.output;
  ASSERT_EQ(test::RunFtlab("check scenarios/hold.yaml --baseline " + dir + " --update-baseline")
                .exit_code, 0);
  b = nlohmann::json::parse(test::ReadFile(dir + "/hold.json"));
  EXPECT_EQ(b["metrics"]["tcp_disturbance_peak_m"]["rel"], 0.5);
  EXPECT_EQ(test::RunFtlab("check --update-baseline scenarios/hold.yaml").exit_code, 2);
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// --deg and --extrinsic may stand anywhere in ik and orient, also between --orient's values.
TEST(CliIk, UnitFlagsMayStandAnywhere) {
  std::string q;
  for (const char* order : {"--orient rpy --deg 0 85 0", "--deg --orient rpy 0 85 0",
                            "--orient rpy 0 85 0 --deg", "--orient --deg rpy 0 85 0"}) {
    const auto r = test::RunFtlab(std::string("ik --model mjcf/arm6.xml --site tcp --pos 0.5 0 "
                                              "0.3 --seed -25 -99 130 -37 64 -88 ") + order);
    EXPECT_EQ(r.exit_code, 0) << order << ": " << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output.substr(0, r.output.rfind('}') + 1));
    if (q.empty()) q = j["q"].dump();
    EXPECT_EQ(j["q"].dump(), q) << order;
  }
  const auto o = test::RunFtlab("orient --from rpy 90 --deg 0 0 --to matrix");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("\"matrix\""), std::string::npos) << o.output;
}

}  // namespace
}  // namespace ftlab

namespace ftlab {
namespace {

// Without --out, each run gets a new folder and `latest` follows; an earlier result stays.
TEST(CliRunHistory, RunsWithoutOutKeepEveryResultAndLinkTheLatest) {
  const std::string base = test::TempDir("history") + "/runs/hold";
  const std::string cmd = "run scenarios/hold.yaml --set duration=0.2 --set 'loads=[]' "
                          "--set outputs.dir=" + base;
  std::vector<std::string> dirs;
  for (int i = 0; i < 3; ++i) {
    const auto r = test::RunFtlab(cmd);
    EXPECT_EQ(r.exit_code, 1) << r.output;  // (0.2 s without the load: hold's bounds are null)
    const std::smatch m = [&] {
      std::smatch x;
      std::regex_search(r.output, x, std::regex("results: (\\S+)/\\{"));
      return x;
    }();
    ASSERT_EQ(m.size(), 2u) << r.output;
    dirs.push_back(m[1]);
  }
  EXPECT_NE(dirs[0], dirs[1]);
  EXPECT_NE(dirs[1], dirs[2]);
  for (const std::string& d : dirs) {
    EXPECT_EQ(fs::path(d).parent_path(), fs::path(base));
    EXPECT_TRUE(std::regex_match(fs::path(d).filename().string(),
                                 std::regex(R"(\d{8}-\d{6}(-\d+)?)"))) << d;
    EXPECT_EQ(VerifyManifest(d), "") << d;
  }
  EXPECT_EQ(fs::read_symlink(base + "/latest"), fs::path(dirs[2]).filename());
}

}  // namespace
}  // namespace ftlab
