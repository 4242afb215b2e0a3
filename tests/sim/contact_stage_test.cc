// The contact ground truth (sim/contact_stage, logged as contact_*, F_contact*, n_contacts,
// t_touch, and the referee F_true/T_true) against independent references: the equations of
// motion of the run replayed in MuJoCo alone (M qacc - qfrc_smooth, mapped through the TCP
// Jacobian), and the workpiece's geometry in the MJCF.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "orientation/rotation.h"
#include "sim/physics_recorder.h"
#include "sim/runner.h"
#include "sim/session.h"
#include "test_run_table.h"
#include "test_util.h"

namespace ftlab {
namespace {

using test::RunTable;
using test::Table;

// Checks every row of a contact run; returns the number of rows in contact.
long CheckContactRows(const Table& tab, const Vec3& normal, double surface, int axis) {
  long in_contact = 0;
  double first_touch = NAN, worst = 0;
  for (size_t i = 0; i < tab.t.rows(); ++i) {
    const int n = static_cast<int>(tab.At(i, "n_contacts"));
    const Vec3 p = tab.At3(i, "contact_x", "contact_y", "contact_z");
    const Vec3 nn = tab.At3(i, "contact_nx", "contact_ny", "contact_nz");
    const Vec3 fc = tab.At3(i, "F_contactx", "F_contacty", "F_contactz");
    const Vec3 ft = tab.At3(i, "F_truex", "F_truey", "F_truez");
    const double fn = tab.At(i, "F_contact_n"), fs = tab.At(i, "F_contact_t");
    if (std::isnan(first_touch) && tab.At(i, "in_contact") == 1.0) first_touch = tab.At(i, "t");
    if (n == 0) {
      EXPECT_TRUE(std::isnan(p.x()) && std::isnan(nn.x())) << "row " << i;
      EXPECT_EQ(fc.norm(), 0.0);
      EXPECT_EQ(fn, 0.0);
      continue;
    }
    if (fn <= 0) continue;  // touching without force
    ++in_contact;
    // Where: on the surface, within the contact's 1 mm penetration (solimp width).
    EXPECT_NEAR(p[axis], surface, 1.5e-3) << "row " << i;
    EXPECT_NEAR((nn - normal).norm(), 0.0, 1e-6) << "row " << i;
    // What: the referee's force is the contact list's (no fixture here).
    EXPECT_EQ((fc - ft).norm(), 0.0) << "row " << i;
    worst = std::max(worst, (fc - ft).norm() / (1 + ft.norm()));
    // Normal and friction parts of it (the normal part pushes into the surface).
    EXPECT_NEAR(fn, -fc.dot(normal), 1e-9 * (1 + fn));
    EXPECT_NEAR(fs, (fc - fc.dot(normal) * normal).norm(), 1e-9 * (1 + fn));
  }
  std::printf("referee force vs contact list: worst relative difference %.2g\n", worst);
  // t_touch: NaN before, the first in_contact sample's time from then on.
  EXPECT_FALSE(std::isnan(first_touch));
  for (size_t i = 0; i < tab.t.rows(); ++i) {
    const double tt = tab.At(i, "t_touch");
    if (tab.At(i, "t") < first_touch) {
      EXPECT_TRUE(std::isnan(tt)) << "row " << i;
    } else {
      EXPECT_EQ(tt, first_touch) << "row " << i;
    }
  }
  return in_contact;
}

TEST(ContactTruth, FaceContactIsWhereTheGeometrySaysAndCarriesTheEquationsOfMotionsForce) {
  const Table tab = RunTable("scenarios/fig4_force.yaml", {"duration=1.5"});
  // The face x = 0.55, outward normal -x (mjcf/arm6.xml: box centre 0.65, half-size 0.1).
  EXPECT_GT(CheckContactRows(tab, Vec3(-1, 0, 0), 0.55, 0), 200);
}

TEST(ContactTruth, TopContactSeesTheSideLoadAsFrictionThatTheSensorHardlySees) {
  const Table tab = RunTable("examples/scenarios/press_top.yaml");
  // The top z = 0.45, outward normal +z.
  EXPECT_GT(CheckContactRows(tab, Vec3(0, 0, 1), 0.45, 2), 300);
  // While the 5 N side push is fully on (and settled), friction carries all of it.
  long held = 0;
  for (size_t i = 0; i < tab.t.rows(); ++i) {
    const Vec3 load = tab.At3(i, "load_F_Wx", "load_F_Wy", "load_F_Wz");
    if (load.norm() < 5.0 - 1e-9 || !tab.At(i, "loads_settled")) continue;
    ++held;
    EXPECT_NEAR(tab.At(i, "F_contact_t"), 5.0, 0.05) << "t " << tab.At(i, "t");
    EXPECT_NEAR(tab.At(i, "F_contact_n"), 15.0, 0.05);
  }
  EXPECT_GT(held, 50);
}

// The referee against the run's equations of motion, replayed in MuJoCo alone from the inputs
// the run recorded: after each physics step the constraint force on the arm's joints,
// M qacc - qfrc_smooth, is J^T W_on_tool, so the tool's wrench on its environment about the TCP
// is -(J^T)^-1 of it (only the tool's contacts or its fixture act on the arm in these runs: no
// joint friction, no limits). The logged F_true/T_true of every sample agree with it to 1e-6
// relative, and are 0 exactly where nothing acts on the arm (the equations of motion's < 1 nN).
struct Agreement {
  double worst = 0;  // largest relative difference over the samples in contact
  long touching = 0, free = 0;
};

Agreement ReplayAgainstTheEquationsOfMotion(const std::string& rel,
                                            const std::vector<std::string>& sets) {
  Scenario s = LoadScenario(test::SourcePath(rel), sets);
  const RunPlan plan = PlanScenario(s);
  Table tab;
  PhysicsRecord rec;
  RunOptions o;
  o.write_outputs = false;
  o.table = &tab.t;
  o.record = &rec;
  const RunResult r = RunScenario(s, plan, o);
  EXPECT_EQ(r.ExitCode(), 0) << r.diagnostic;
  const mjModel* m = rec.model.get();
  MjDataPtr data(mj_makeData(m));
  mjData* d = data.get();
  mj_copyData(d, m, rec.initial.get());
  // The arm's joints by name (mjcf/arm6.xml), and the TCP site.
  const char* names[6] = {"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2",
                          "wrist_3"};
  int dof[6];
  for (int i = 0; i < 6; ++i) dof[i] = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, names[i])];
  const int tcp = mj_name2id(m, mjOBJ_SITE, "tcp");
  const size_t n_in = static_cast<size_t>(m->nu + 6 * m->nbody);
  std::vector<mjtNum> Mqacc(m->nv), jp(3 * m->nv), jr(3 * m->nv);
  Agreement a;
  auto check = [&](long k) {
    if (k % s.log_decimation != 0) return;
    const size_t row = static_cast<size_t>(k / s.log_decimation);
    if (row >= tab.t.rows()) return;
    mj_mulM(m, d, Mqacc.data(), d->qacc);
    mj_jacSite(m, d, jp.data(), jr.data(), tcp);
    Mat6 J;
    Vec6 Q;
    for (int i = 0; i < 6; ++i) {
      const int c = dof[i];
      J.col(i) << jp[c], jp[m->nv + c], jp[2 * m->nv + c], jr[c], jr[m->nv + c], jr[2 * m->nv + c];
      Q[i] = Mqacc[c] - d->qfrc_smooth[c];
    }
    const Vec6 W = -J.transpose().partialPivLu().solve(Q);  // arm6's base is the world frame
    const Vec3 f = tab.At3(row, "F_truex", "F_truey", "F_truez");
    const Vec3 t = tab.At3(row, "T_truex", "T_truey", "T_truez");
    EXPECT_NEAR(tab.At(row, "t"), k * s.controller_period, 1e-12);
    if (f.norm() + t.norm() == 0.0) {  // nothing touches the tool: nothing acts on the arm
      EXPECT_LT(W.norm(), 1e-9) << "t " << tab.At(row, "t");
      ++a.free;
      return;
    }
    const double rel_f = (f - W.head<3>()).norm() / std::max(1.0, W.head<3>().norm());
    const double rel_t = (t - W.tail<3>()).norm() / std::max(0.1, W.tail<3>().norm());
    a.worst = std::max({a.worst, rel_f, rel_t});
    ++a.touching;
  };
  check(0);  // sample 0: the state after the initial mj_forward
  for (long j = 0; j < r.steps; ++j) {
    mj_step1(m, d);
    mju_copy(d->ctrl, rec.inputs.data() + n_in * j, m->nu);
    mju_copy(d->xfrc_applied, rec.inputs.data() + n_in * j + m->nu, 6 * m->nbody);
    mj_step2(m, d);
    if ((j + 1) % s.substeps == 0) check((j + 1) / s.substeps);
  }
  return a;
}

TEST(ContactTruth, TheRefereeIsTheEquationsOfMotionsWrenchWhileSliding) {
  const Agreement a = ReplayAgainstTheEquationsOfMotion("scenarios/follow_line.yaml",
                                                        {"duration=1.5"});
  std::printf("follow_line: referee vs equations of motion, worst %.2g over %ld samples\n",
              a.worst, a.touching);
  EXPECT_GT(a.touching, 500);
  EXPECT_LT(a.worst, 1e-6);
}

TEST(ContactTruth, TheRefereeOfAWeldFixtureIsTheEquationsOfMotionsWrench) {
  // Fig. 5: the tool welded into the socket (MuJoCo's own weld force disagrees with qacc there:
  // FtPhysics.EquationsOfMotionGiveTheWeldTorqueWhereMujocoSensorsDoNot).
  const Agreement a = ReplayAgainstTheEquationsOfMotion("scenarios/fig5_torque.yaml",
                                                        {"duration=0.3"});
  std::printf("fig5: referee vs equations of motion, worst %.2g over %ld samples\n", a.worst,
              a.touching);
  EXPECT_GT(a.touching, 100);
  EXPECT_LT(a.worst, 1e-6);
}

TEST(ContactTruth, NothingIsLoggedInFreeSpace) {
  // Fig. 3 never touches anything: the referee is 0 in every sample (it was up to 0.39 mN when
  // it came from the next step's inertia with the last step's acceleration).
  const Agreement a = ReplayAgainstTheEquationsOfMotion("scenarios/fig3_positioning.yaml", {});
  EXPECT_EQ(a.touching, 0);
  EXPECT_GT(a.free, 1000);
}

// Force control with motion on the face as shipped (Coulomb friction, mu = 0.5): the path
// program as logged is the scenario's 10 cm line from where the tool is when it starts (its
// first sample a t^2/2 = 0.1 um along), the TCP stays on it, the force along the axis stays at
// 20 N and the contact is never lost while it moves.
TEST(ForceWithMotion, FollowsTheLineWhileHoldingTheForce) {
  const Table tab = RunTable("scenarios/follow_line.yaml");
  const Vec3 a(std::sin(85 * M_PI / 180), 0, std::cos(85 * M_PI / 180));  // RPY(0, 85, 0)'s a
  long moving = 0, cruise = 0;
  Vec3 start = Vec3::Constant(NAN), end = start;
  double f_err_max = 0, path_err_max = 0;
  for (size_t i = 0; i < tab.t.rows(); ++i) {
    const double s = tab.At(i, "path_s");
    if (std::isnan(s) || !(s > 0)) continue;  // the path from its first sample on
    const Vec3 ref = tab.At3(i, "tcp_ref_x", "tcp_ref_y", "tcp_ref_z");
    if (std::isnan(start.x())) start = ref - Vec3(0, 0.5 * 0.2 * 1e-6, 0);
    end = ref;
    if (tab.At(i, "path_v") > 0) ++moving;
    EXPECT_GT(tab.At(i, "F_contact_n"), 0.1) << "contact lost at t " << tab.At(i, "t");
    if (tab.At(i, "path_cruise") != 1.0) continue;
    ++cruise;
    EXPECT_NEAR(tab.At(i, "path_v"), 0.02, 1e-12);
    const Vec3 F = tab.At3(i, "F_rx", "F_ry", "F_rz");
    f_err_max = std::max(f_err_max, std::abs(F.dot(a) - 20.0));
    // Distance from the line through the start along y, in the plane normal to a.
    const Vec3 e = tab.At3(i, "tcp_x", "tcp_y", "tcp_z") - start;
    const Vec3 in_plane = e - e.dot(a) * a;
    path_err_max = std::max(path_err_max, (in_plane - in_plane.dot(Vec3::UnitY()) * Vec3::UnitY()).norm());
  }
  EXPECT_NEAR((end - start - Vec3(0, 0.10, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR(moving * 1e-3, 0.10 / 0.02 + 0.1, 2e-3);  // 5.1 s of motion
  EXPECT_GT(cruise, 4800);
  EXPECT_LT(f_err_max, 0.05);     // N, of 20 (measured 0.0031)
  EXPECT_LT(path_err_max, 1e-4);  // m: the goal (measured 3.8e-5)
  std::printf("follow_line: force error max %.4f N, path error max %.2g m\n", f_err_max,
              path_err_max);
}

// The motion metrics' twins on the truth, by hand: follow_line regulates 20 N along a, 5 deg off
// the face's normal, and the motion directions hold the TCP on its plane, so the face takes the
// force along a with no tangential part in the tilt's plane: F_n cos 5 = 20 N. Against the
// setpoint's share along the normal, 20 cos 5, the normal force is off by 1/cos 5 - cos 5 =
// 0.763% of |F_p| (the sliding friction is normal to a and moves nothing of it); along a the
// truth is within 0.01%.
TEST(ForceWithMotion, TheTruthsTwinsOfTheMotionMetrics) {
  Scenario s = LoadScenario(test::SourcePath("scenarios/follow_line.yaml"));
  const RunPlan plan = PlanScenario(s);
  RunOptions o;
  o.write_outputs = false;
  const RunResult r = RunScenario(s, plan, o);
  ASSERT_EQ(r.ExitCode(), 0) << r.diagnostic;
  const double c5 = std::cos(5 * M_PI / 180);
  EXPECT_NEAR(r.metrics["contact_motion_normal_force_error_rms_pct"].get<double>(),
              100 * (1 / c5 - c5), 0.01);
  EXPECT_LT(r.metrics["contact_motion_force_error_rms_pct"].get<double>(), 0.01);
  EXPECT_LT(r.metrics["contact_motion_force_error_max_pct"].get<double>(), 0.05);
  // A run without motion has none of them.
  Scenario f = LoadScenario(test::SourcePath("scenarios/fig4_force.yaml"), {"duration=0.2"});
  const RunResult rf = RunScenario(f, PlanScenario(f), o);
  EXPECT_TRUE(rf.metrics["contact_motion_normal_force_error_rms_pct"].is_null());
}

// The corners of the grid, 0.5 and 10 cm/s x mu 0.1 and 1.0: `check` gets each corner's
// metrics (no bounds), its speed and mu, once the run has ended with exit 0.
template <typename Check>
void AtTheGridsCorners(const char* file, Check check) {
  for (const char* speed : {"0.005", "0.1"}) {
    for (const double mu : {0.1, 1.0}) {
      Scenario s = LoadScenario(test::SourcePath(file),
                                {std::string("phases.0.motion.speed=") + speed,
                                 "environment.friction=" + std::to_string(mu), "expect={}"});
      RunOptions o;
      o.write_outputs = false;
      const RunResult r = RunScenario(s, PlanScenario(s), o);
      ASSERT_EQ(r.ExitCode(), 0) << file << " " << speed << " " << mu << ": " << r.diagnostic;
      check(r.metrics, std::string(speed) + " m/s, mu " + std::to_string(mu), mu);
    }
  }
}

// Coulomb sliding on the face (scenarios/follow_line.yaml) at the grid's corners: the contact
// list's F_t/F_n while sliding is the scenario's mu to 2% (MuJoCo's Coulomb cone, the reference),
// the contact never opens while the tool moves, and the force along a on the truth stays within
// 1% RMS.
TEST(ForceWithMotion, TheCoulombContactSlidesAtMuOverTheGrid) {
  AtTheGridsCorners(
      "scenarios/follow_line.yaml", [](const auto& m, const std::string& at, double mu) {
        EXPECT_NEAR(m["motion_friction_ratio"].template get<double>(), mu, 0.02 * mu) << at;
        EXPECT_EQ(m["motion_contact_lost_s"].template get<double>(), 0.0) << at;
        EXPECT_LT(m["contact_motion_force_error_rms_pct"].template get<double>(), 1.0) << at;
        EXPECT_LT(m["motion_path_error_max_m"].template get<double>(), 1e-4) << at;
      });
}

// The dome (scenarios/follow_curve.yaml: the normal sensed, Coulomb friction) at the same
// corners: it slides at mu to 2%, the contact never opens, the normal force on the truth holds
// within the 2% RMS and the tool within 1 deg of its reference. At 0.5 cm/s this needs
// the estimator's tau spanning 1 mm of surface (normal_length; 0.1 s alone diverges), and at every
// speed the estimate held once the program stops (a sticking tool's sway is no slide).
TEST(ForceWithMotion, TheDomeOnTheCoulombContactHoldsOverTheGrid) {
  AtTheGridsCorners(
      "scenarios/follow_curve.yaml", [](const auto& m, const std::string& at, double mu) {
        EXPECT_NEAR(m["motion_friction_ratio"].template get<double>(), mu, 0.02 * mu) << at;
        EXPECT_EQ(m["motion_contact_lost_s"].template get<double>(), 0.0) << at;
        EXPECT_LT(m["contact_motion_normal_force_error_rms_pct"].template get<double>(), 2.0) << at;
        EXPECT_LT(m["motion_orientation_error_max_rad"].template get<double>(), M_PI / 180) << at;
      });
}

// F_p as a program along the path (examples/scenarios/follow_line_program.yaml: 20 N, 30 N from
// 3 cm, 25 N from 6 cm, 0.3 s quintic ramps): the logged program steps at the first sample whose
// planned arclength reaches `at`, is the quintic's midpoint (the mean of its ends) 150 samples
// later, and the physics' normal force holds each plateau.
TEST(ForceWithMotion, TheForceIsAProgramAlongThePath) {
  const Table tab = RunTable("examples/scenarios/follow_line_program.yaml");
  const Vec3 a(std::sin(85 * M_PI / 180), 0, std::cos(85 * M_PI / 180));
  struct Step { double at, from, to; };
  const Step steps[] = {{0.03, 20, 30}, {0.06, 30, 25}};
  size_t i = 0;
  for (const Step& st : steps) {
    while (i < tab.t.rows() && !(tab.At(i, "path_s") >= st.at - 1e-12)) {
      const double F = tab.At3(i, "F_px", "F_py", "F_pz").norm();
      if (tab.At(i, "path_v") > 0) EXPECT_NEAR(F, st.from, 1e-9) << i;  // moving, before `at`
      ++i;
    }
    ASSERT_LT(i + 400, tab.t.rows());
    EXPECT_NEAR(tab.At3(i, "F_px", "F_py", "F_pz").norm(), st.from, 1e-9);  // the ramp's start
    EXPECT_NEAR(tab.At3(i + 150, "F_px", "F_py", "F_pz").norm(), (st.from + st.to) / 2, 1e-9);
    EXPECT_NEAR(tab.At3(i + 300, "F_px", "F_py", "F_pz").norm(), st.to, 1e-9);
    // 0.1 s after the ramp the contact's own normal force is on the new plateau (the face's
    // normal is x; the force axis is 5 degrees off it, so F_n = |F_p| cos 5 deg).
    EXPECT_NEAR(tab.At(i + 400, "F_contact_n"), st.to * a.x(), 0.01 * st.to) << st.at;
    const Vec3 F = tab.At3(i + 400, "F_rx", "F_ry", "F_rz");
    EXPECT_NEAR(F.dot(a), st.to, 0.002 * st.to) << st.at;
    i += 301;
  }
}

// A move after a lift-off starts where the lift-off left the arm: its first reference is the
// joints of that sample, the tool then goes on the straight line from that place to the target
// (0.50, 0.05, 0.30) written in the scenario, never touches the face again, and ends there. The
// same move planned from the previous target (the initial pose, 10 cm back along the line)
// drove the tool into the face (FT overload, 2850 N). A re-planned move longer than its phase
// stops the run with one line.
TEST(ForceWithMotion, AMoveAfterTheLiftOffStartsWhereTheArmIs) {
  const Table tab = RunTable("examples/scenarios/follow_line_then_move.yaml");
  size_t k0 = 0;
  while (k0 < tab.t.rows() && tab.At(k0, "phase") < 1) ++k0;
  ASSERT_LT(k0 + 100, tab.t.rows());
  for (int j = 1; j <= 6; ++j) {
    const std::string i = std::to_string(j);
    EXPECT_NEAR(tab.At(k0, "q_ref" + i), tab.At(k0, "q" + i), 1e-9) << "joint " << j;
  }
  const Vec3 p0 = tab.At3(k0, "tcp_x", "tcp_y", "tcp_z"), p1(0.50, 0.05, 0.30);
  EXPECT_GT((p1 - p0).norm(), 0.03);  // the move does go somewhere (measured 0.040 m)
  const Vec3 u = (p1 - p0).normalized();
  double off_line = 0, force = 0;
  for (size_t i = k0; i < tab.t.rows(); ++i) {
    const Vec3 d = tab.At3(i, "tcp_x", "tcp_y", "tcp_z") - p0;
    off_line = std::max(off_line, (d - d.dot(u) * u).norm());
    force = std::max(force, tab.At(i, "F_contact_n"));
  }
  EXPECT_LT(off_line, 1e-4);  // m
  EXPECT_LT(force, 0.1);      // N: no contact after the lift-off
  EXPECT_LT((tab.At3(tab.t.rows() - 1, "tcp_x", "tcp_y", "tcp_z") - p1).norm(), 1e-4);
  // Back to the line's start: planned at load from the initial pose it fits in 1.2 s; planned
  // from where the lift-off left the arm it takes 2.03 s.
  Scenario s = LoadScenario(test::SourcePath("examples/scenarios/follow_line_then_move.yaml"),
                            {"phases.1.target_pose.position=[0.50, -0.05, 0.30]",
                             "phases.1.duration=1.2"});
  const RunPlan plan = PlanScenario(s);
  RunOptions o;
  o.write_outputs = false;
  const RunResult r = RunScenario(s, plan, o);
  EXPECT_EQ(r.status, RunResult::Status::kDiverged);
  EXPECT_NE(r.diagnostic.find("phases.1 'move_away': the move planned from where the force phase "
                              "left the arm takes"),
            std::string::npos)
      << r.diagnostic;
  EXPECT_EQ(r.diagnostic.find('\n'), std::string::npos);
}

// The tool's inertia below the sensor, on the dome at 2 cm/s (follow_curve): the sensor carries
// the force that turns the tool along the sphere, so the sensed normal force sits above the
// contact's. The model's inertial wrench (F_tool_inertia, logged) is what the physics says the
// difference is (sensor minus the contact list's truth, MuJoCo's site sensor against its
// contacts); sensor.inertia_compensation subtracts it: the mean difference along the normal
// falls from 2.2 mN to under 10% of it (measured 0.0095 mN).
struct NormalGap {
  double sensed_minus_truth = 0, model = 0;  // mean along the inward normal, N
};

NormalGap DomeGap(const std::vector<std::string>& sets) {
  const Table tab = RunTable("scenarios/follow_curve.yaml", sets);
  NormalGap g;
  long n = 0;
  for (size_t i = 0; i < tab.t.rows(); ++i) {
    if (tab.At(i, "path_cruise") != 1.0) continue;
    const Vec3 in = -tab.At3(i, "contact_nx", "contact_ny", "contact_nz");
    const Vec3 d = tab.At3(i, "F_sensorx", "F_sensory", "F_sensorz") -
                   tab.At3(i, "F_truex", "F_truey", "F_truez");
    g.sensed_minus_truth += d.dot(in);
    g.model += tab.At3(i, "F_tool_inertiax", "F_tool_inertiay", "F_tool_inertiaz").dot(in);
    ++n;
  }
  EXPECT_GT(n, 3000);
  g.sensed_minus_truth /= n;
  g.model /= n;
  return g;
}

TEST(ForceWithMotion, TheToolsInertiaIsWhatTheSensorReadsBeyondTheContact) {
  const NormalGap off = DomeGap({});
  std::printf("dome, 2 cm/s: sensed - truth along the normal %.4g mN, the model's inertia %.4g mN\n",
              off.sensed_minus_truth * 1e3, off.model * 1e3);
  EXPECT_GT(off.sensed_minus_truth, 1.5e-3);  // N: measured 2.2 mN
  EXPECT_NEAR(off.model, off.sensed_minus_truth, 0.05 * off.sensed_minus_truth);
  const NormalGap on = DomeGap({"sensor.inertia_compensation=true"});
  std::printf("with the compensation: %.4g mN\n", on.sensed_minus_truth * 1e3);
  EXPECT_LT(std::abs(on.sensed_minus_truth), 0.1 * off.sensed_minus_truth);
}

// Force control with motion on the dome, the controller told nothing of its geometry
// (motion.surface: sensed), against the MJCF's sphere: centre c = (0.65, 0.15, 0.2), radius
// 0.15 m, with the TCP on the tip's surface. While it moves the TCP stays on the sphere and in
// the plane z = 0.2 of its great circle, the tool's axis a and the force axis point at the centre,
// the force along the axis holds 20 N, and the normal turns by the 8 cm of arc (30.6 deg).
TEST(ForceWithMotion, FollowsTheDomeFromTheSensedNormal) {
  const Table tab = RunTable("scenarios/follow_curve.yaml");
  const Vec3 c(0.65, 0.15, 0.2);
  const double R = 0.15;
  long moving = 0;
  double r_err = 0, z_err = 0, a_err = 0, axis_err = 0, f_err = 0, turn = 0;
  for (size_t i = 0; i < tab.t.rows(); ++i) {
    if (!(tab.At(i, "path_v") > 0)) continue;
    ++moving;
    const Vec3 p = tab.At3(i, "tcp_x", "tcp_y", "tcp_z");
    const Vec3 inward = (c - p).normalized();
    r_err = std::max(r_err, std::abs((p - c).norm() - R));
    z_err = std::max(z_err, std::abs(p.z() - c.z()));
    const Mat3 R_BT = RpyToMatrix(Vec3(tab.At(i, "tcp_roll"), tab.At(i, "tcp_pitch"), tab.At(i, "tcp_yaw")));
    a_err = std::max(a_err, std::acos(std::min(1.0, R_BT.col(2).dot(inward))));
    const Vec3 Fp = tab.At3(i, "F_px", "F_py", "F_pz");
    axis_err = std::max(axis_err, std::acos(std::min(1.0, Fp.normalized().dot(inward))));
    if (tab.At(i, "path_cruise") == 1.0) {
      f_err = std::max(f_err, std::abs(tab.At3(i, "F_rx", "F_ry", "F_rz").dot(Fp.normalized()) - 20));
    }
    turn = std::acos(inward.x());
    EXPECT_GT(tab.At(i, "F_contact_n"), 0.1) << "contact lost at t " << tab.At(i, "t");
  }
  const double deg = M_PI / 180;
  EXPECT_GT(moving, 4000);
  // m: the contact's penetration (measured 2.3e-4 on the Coulomb contact, whose impedance starts
  // at 0.5: 0.15-0.17 mm on the face at 20 N; the MJCF's stiffer start sank 6e-6)
  EXPECT_LT(r_err, 3e-4);
  EXPECT_LT(z_err, 1e-4);       // m (measured 2.2e-5)
  EXPECT_LT(a_err, 1 * deg);    // the 1 deg (measured 0.19 deg)
  EXPECT_LT(axis_err, 0.5 * deg);  // measured 0.30 deg
  EXPECT_LT(f_err, 0.4);        // N of 20: the 2% goal (measured 0.0026)
  EXPECT_NEAR(turn, 0.08 / R, 0.5 * deg);  // the 8 cm of arc on the TCP's sphere
  std::printf("follow_curve: |p - c| - R max %.2g m, z %.2g m, a %.3f deg, force axis %.3f deg, "
              "force error %.4f N, normal turned %.2f deg\n",
              r_err, z_err, a_err / deg, axis_err / deg, f_err, turn / deg);
}

// The same turn from wrist_3 at +0.4 deg instead of -29.6 deg: the turn and its release need
// 2 pi + 0.45 rad of wrist_3, so it reaches its +2 pi limit. The run fails with one line naming
// the joint, when and how long (a limit's constraint force is not the controller's).
TEST(Screwing, AJointAtItsLimitFailsTheRunWithOneLine) {
  Scenario s = LoadScenario(test::SourcePath("scenarios/screw.yaml"),
                            {"initial.pose.orientation.values=[180, 0, -115]"});
  const RunPlan plan = PlanScenario(s);
  ASSERT_NEAR(plan.q0[5], 0.4 * M_PI / 180, 0.01);
  RunOptions o;
  o.write_outputs = false;
  const RunResult r = RunScenario(s, plan, o);
  EXPECT_EQ(r.ExitCode(), 1);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].rfind("joint 6 'wrist_3' reached its limit at t = ", 0), 0u) << r.failures[0];
  EXPECT_NE(r.failures[0].find("range [-6.28319, 6.28319]"), std::string::npos) << r.failures[0];
  EXPECT_EQ(r.failures[0].find('\n'), std::string::npos);
}

// environment.noslip_iterations and environment.condim reach the run's model (every geom's
// condim; the MJCF's values without them), environment.friction_model: coulomb sets its four
// keys where the scenario does not, and their bad values are refused naming the key.
TEST(ContactEnvironment, NoslipAndCondimGoToTheRunModel) {
  const std::string file = test::SourcePath("scenarios/fig4_force.yaml");  // the MJCF's contact
  const ArmModel arm = ArmModel::Load(LoadScenario(file).model);
  const MjModelPtr shipped = MakeRunModel(LoadScenario(file), arm, Vec6::Zero());
  EXPECT_EQ(shipped->opt.noslip_iterations, 0);
  EXPECT_EQ(shipped->opt.impratio, 1.0);
  const int tip = mj_name2id(shipped.get(), mjOBJ_GEOM, "tool_tip");
  ASSERT_GE(tip, 0);
  EXPECT_EQ(shipped->geom_condim[tip], 6);  // the MJCF's
  EXPECT_EQ(shipped->geom_solimp[mjNIMP * tip], 0.95);
  const Scenario s = LoadScenario(
      file, {"environment.noslip_iterations=10", "environment.condim=3", "environment.impratio=0.01"});
  const MjModelPtr m = MakeRunModel(s, arm, Vec6::Zero());
  EXPECT_EQ(m->opt.noslip_iterations, 10);
  EXPECT_EQ(m->opt.impratio, 0.01);
  for (int g = 0; g < m->ngeom; ++g) EXPECT_EQ(m->geom_condim[g], 3) << g;
  // The Coulomb model: the note's four settings, each a key the scenario may still set.
  const MjModelPtr c =
      MakeRunModel(LoadScenario(file, {"environment.friction_model=coulomb"}), arm, Vec6::Zero());
  EXPECT_EQ(c->opt.noslip_iterations, 10);
  EXPECT_EQ(c->opt.impratio, 0.01);
  for (int g = 0; g < c->ngeom; ++g) {
    EXPECT_EQ(c->geom_condim[g], 3) << g;
    EXPECT_EQ(c->geom_solimp[mjNIMP * g], 0.5) << g;
    EXPECT_EQ(c->geom_solimp[mjNIMP * g + 1], 0.99) << g;
    EXPECT_EQ(c->geom_solimp[mjNIMP * g + 2], 0.002) << g;
  }
  const MjModelPtr c50 = MakeRunModel(
      LoadScenario(file, {"environment.friction_model=coulomb", "environment.noslip_iterations=50"}),
      arm, Vec6::Zero());
  EXPECT_EQ(c50->opt.noslip_iterations, 50);
  EXPECT_EQ(c50->opt.impratio, 0.01);
  auto error = [&](const std::string& set) { return test::LoadError(file, set); };
  EXPECT_NE(error("environment.condim=2").find("environment.condim: expected 1, 3, 4 or 6"),
            std::string::npos);
  EXPECT_NE(error("environment.noslip_iterations=-1").find("environment.noslip_iterations"),
            std::string::npos);
  EXPECT_NE(error("environment.noslip_iterations=2.5").find("environment.noslip_iterations"),
            std::string::npos);
  EXPECT_NE(error("environment.friction_model=stribeck")
                .find("environment.friction_model: expected one of 'mjcf' 'coulomb', got \"stribeck\""),
            std::string::npos);
}

}  // namespace
}  // namespace ftlab
