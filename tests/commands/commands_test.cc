// The command layer: the options' checks that the CLI and the Python module share, and results
// against independent references (a known rotation; the arm's own forward kinematics; a check's
// tables and JUnit report written out by hand).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <algorithm>
#include <functional>

#include "commands/check_command.h"
#include "commands/ik_command.h"
#include "commands/orient_command.h"
#include "commands/study_command.h"
#include "commands/sweep_command.h"
#include "commands/tune_command.h"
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

TEST(CheckCommand, IsValidNamesTheOption) {
  CheckCommandOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.update_baseline = true;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "check: --update-baseline needs --baseline DIR");
  o.baseline_dir = "tests/baselines";
  EXPECT_TRUE(o.IsValid(nullptr));
  o.jobs = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "check: --jobs 0: expected a whole number >= 1");
  o.jobs = 1;
  o.update_baseline = true;
  o.baseline_dir.clear();
  EXPECT_THROW(RunCheckCommand(o, false), InputError);  // checked before anything runs
  // A path that is not there is that scenario's bad input (exit 2), as any unreadable file.
  o.update_baseline = false;
  o.paths = {test::SourcePath("tests/no_such_folder")};
  const CheckCommandResult r = RunCheckCommand(o, false);
  ASSERT_EQ(r.outcomes.size(), 1u);
  EXPECT_EQ(r.ExitCode(), 2);
  EXPECT_NE(r.outcomes[0].message.find("cannot open scenario file"), std::string::npos);
}

// A result made by hand: one scenario passing, one failing a bound (3.5 > 2) and differing from
// its baseline. The tables, the summary and the JUnit report, as written out here.
TEST(CheckCommand, TablesAndJunitOfAResultByHand) {
  CheckCommandResult r;
  CheckOutcome pass, fail;
  pass.file = "a.yaml";
  fail.file = "b<&>.yaml";
  fail.exit_code = 1;
  Bound bound;
  bound.metric = "force_overshoot_pct";
  bound.max = 2.0;
  pass.checks.push_back({bound, 1.25, true});
  fail.checks.push_back({bound, 3.5, false});
  r.outcomes = {pass, fail};
  r.diffs = {{}, {{"force_error_rms_N", "0.1", "0.2", "+100%"}}};
  r.notes = {"", "1 metrics differ from base/b.json"};
  EXPECT_EQ(r.ExitCode(), 1);
  EXPECT_EQ(r.Failed(), 1);
  char line[256];
  std::snprintf(line, sizeof(line), "%-34s %-34s %-14s %-24s %s\n", "b<&>.yaml",
                "force_overshoot_pct", "3.5", "<= 2", "FAIL");
  EXPECT_NE(r.ChecksTable().find(line), std::string::npos) << r.ChecksTable();
  EXPECT_EQ(r.Summary(), "2 scenarios: 1 passed, 1 failed\n");
  EXPECT_NE(r.BaselineReport().find("1 metrics differ from base/b.json"), std::string::npos);
  const std::string x = r.JunitXml();
  EXPECT_NE(x.find("<testsuite name=\"ftlab check\" tests=\"2\" failures=\"1\">"), std::string::npos) << x;
  EXPECT_NE(x.find("<testcase classname=\"ftlab.check\" name=\"a.yaml\"/>"), std::string::npos) << x;
  EXPECT_NE(x.find("name=\"b&lt;&amp;&gt;.yaml\">"), std::string::npos) << x;
  EXPECT_NE(x.find("<failure message=\"expect force_overshoot_pct: 3.5, bound &lt;= 2\" type=\"exit 1\">"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("  force_error_rms_N: baseline 0.1, now 0.2 (+100%)"), std::string::npos) << x;
}

// A shipped scenario against a baseline folder without its file: the run passes its bounds, then
// fails for the missing baseline; two scenarios of one name would share a file and are refused.
TEST(CheckCommand, AMissingBaselineFailsAndTwoOfOneNameAreRefused) {
  CheckCommandOptions o;
  o.paths = {test::SourcePath("scenarios/hold.yaml")};
  o.baseline_dir = test::TempDir("check_no_baseline");
  CheckCommandResult r = RunCheckCommand(o, false);
  ASSERT_EQ(r.outcomes.size(), 1u);
  EXPECT_EQ(r.ExitCode(), 0);
  CompareCheckBaselines(o, &r);
  EXPECT_EQ(r.ExitCode(), 1);
  EXPECT_EQ(r.notes[0], "no baseline " + o.baseline_dir + "/hold.json (write it with --update-baseline)");
  r.outcomes.push_back(r.outcomes[0]);
  r.outcomes[1].file = "copy.yaml";
  r.diffs.resize(2);
  r.notes.resize(2);
  try {
    CompareCheckBaselines(o, &r);
    ADD_FAILURE() << "two scenarios named hold were not refused";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("are both named 'hold' and would share"), std::string::npos) << e.what();
  }
}

TEST(SweepCommand, IsValidNamesTheOption) {
  SweepCommandOptions o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "sweep: a scenario file is required (or --merge DIR)");
  o.scenario = "s.yaml";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("at least one axis is required"), std::string::npos) << why;
  o.axes = {MakeSweepAxis("duration", {"0.1"})};
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.shard = Shard{3, 2};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "--shard 3/2: expected K/N with 1 <= K <= N <= 100000 (e.g. 2/8)");
  o.shard = Shard{2, 2};
  o.jobs = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "sweep: jobs 0: expected at least 1");
  o.jobs = 1;
  o.merge_dir = "parts";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "sweep --merge DIR takes no scenario, --vary or --shard");
  EXPECT_THROW(RunSweepCommand(o), InputError);  // checked before anything runs
}

// Two axes of 2 and 3 values: 6 variants, the first axis fastest; shard 2 of 4 runs the
// variants with index % 4 == 1 (indices 1 and 5), and each row states its values.
TEST(SweepCommand, TheVariantsAreTheProductFirstAxisFastestAndAShardIsEveryNth) {
  SweepCommandOptions o;
  o.scenario = test::SourcePath("scenarios/hold.yaml");
  o.sets = {"loads=[]"};
  o.axes = {MakeSweepAxis("duration", {"0.05", "0.1"}),
            MakeSweepAxis("physics.timestep", {"0.001", "0.0005", "0.00025"})};
  o.write_outputs = false;
  const SweepCommandResult all = RunSweepCommand(o);
  ASSERT_EQ(all.rows.size(), 6u);
  EXPECT_EQ(all.total, 6u);
  EXPECT_EQ(all.rows[1].values, (std::vector<std::string>{"0.1", "0.001"}));
  EXPECT_EQ(all.rows[4].values, (std::vector<std::string>{"0.05", "0.00025"}));
  for (size_t i = 0; i < all.rows.size(); ++i) {
    EXPECT_EQ(all.rows[i].index, i);
    EXPECT_TRUE(all.rows[i].metrics.is_object()) << all.rows[i].message;
  }
  EXPECT_EQ(all.written, "");
  EXPECT_EQ(all.Summary(), "6 variants\n");
  std::string table = all.RowsTable();
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 6);
  std::string label = "duration=0.05 physics.timestep=0.001 ";  // padded to 50, as %-50s
  label.resize(50, ' ');
  EXPECT_EQ(table.substr(0, table.find('\n')).substr(0, 57), label + " exit 1");
  o.shard = Shard{2, 4};
  const SweepCommandResult part = RunSweepCommand(o);
  ASSERT_EQ(part.rows.size(), 2u);
  EXPECT_EQ(ShardSize(6, Shard{2, 4}), 2);  // the indices 1 and 5, counted by hand
  EXPECT_EQ(ShardSize(6, Shard{4, 4}), 1);  // 3
  EXPECT_EQ(ShardSize(6, Shard{7, 8}), 0);  // none: the 7th slice starts past the last
  EXPECT_EQ(ShardSize(0, Shard{1, 1}), 0);
  EXPECT_EQ(part.rows[0].index, 1u);
  EXPECT_EQ(part.rows[1].index, 5u);
  EXPECT_EQ(part.total, 6u);
  // Written, a shard's part names itself and how to join the parts.
  o.write_outputs = true;
  o.out_dir = test::TempDir("sweep_command_parts");
  const SweepCommandResult written = RunSweepCommand(o);
  EXPECT_EQ(written.written, o.out_dir + "/part-2-of-4.json");
  EXPECT_EQ(written.Summary(), "results: " + o.out_dir + "/part-2-of-4.json (2 of 6 variants; "
                               "join the parts with ftlab sweep --merge " + o.out_dir + ")\n");
}

TEST(StudyCommand, IsValidNamesTheOption) {
  StudyCommandOptions o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "study: a study file is required");
  o.study = "studies/robustness.yaml";
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.merge_dir = "runs/x";
  o.out_dir = "elsewhere";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "study --merge DIR takes no --shard or --out (it writes into DIR)");
  o.merge_dir.clear();
  o.shard = Shard{0, 2};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "--shard 0/2: expected K/N with 1 <= K <= N <= 100000 (e.g. 2/8)");
  EXPECT_THROW(RunStudyCommand(o), InputError);  // before the file is read
}

// A result by hand: one claim of two holding, the report's lines as ftlab study prints them.
TEST(StudyCommand, TheReportOfAResultByHand) {
  StudyCommandResult r;
  r.dir = "runs/s_study";
  r.claims = {"a holds", "b fails"};
  r.outcomes.resize(2);
  r.outcomes[0].variants = r.outcomes[0].passing = 3;
  r.outcomes[1].variants = 3;
  r.outcomes[1].passing = 2;
  r.variants = 6;
  r.failed = 1;
  EXPECT_EQ(r.BriefReport(),
            "claim 1 holds: 3 of 3 variants meet every goal (a holds)\n"
            "claim 2 does NOT hold: 2 of 3 variants meet every goal (b fails)\n"
            "results: runs/s_study/{report.md,study.csv,figures/} (6 variants, 1 failed to run)\n");
  EXPECT_EQ(r.ExitCode(), 1);
  r.outcomes.pop_back();
  r.claims.pop_back();
  EXPECT_EQ(r.ExitCode(), 1);  // a variant failed to run
  r.failed = 0;
  EXPECT_EQ(r.ExitCode(), 0);
  r.shard = Shard{1, 2};
  r.study = "s.yaml";
  r.total = 12;
  EXPECT_EQ(r.BriefReport(), "results: runs/s_study/parts/*/part-1-of-2.json (6 of 12 variants; "
                             "join the parts with ftlab study s.yaml --merge runs/s_study)\n");
}

TEST(TuneCommand, IsValidNamesTheOption) {
  TuneCommandOptions o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "tune: a scenario file is required");
  o.scenario = test::SourcePath("scenarios/fig4_force.yaml");
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.tune.keys = {"phases.0.gains.force.ki"};
  o.gains = {{"phases.0.gains.force.ki"}};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "tune: give --key or --gain, not both");
  o.gains.clear();
  o.tune.plants = {{"plant.tool.mass_error_pct"}};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "tune --plant: 'plant.tool.mass_error_pct' is no KEY=VALUE");
  o.tune.plants = {{"plant.tool.mass_errr=20"}};
  EXPECT_TRUE(o.IsValid(&why)) << why;
  try {  // the plant's key is bad input before any run
    RunTuneCommand(o);
    ADD_FAILURE() << "a misspelt plant key tuned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'mass_error_pct'?"), std::string::npos)
        << e.what();
  }
  o.tune.plants.clear();
  o.tune.span = 0.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "tune --span 0.500000: expected a number in [1, 1e6]");
}

}  // namespace
}  // namespace ftlab
