// The contact ground truth (sim/contact_stage, logged as contact_*, F_contact*, n_contacts,
// t_touch) against two independent references: the equations of motion (F_true, from
// M qacc - qfrc_smooth) and the workpiece's geometry in the MJCF.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/runner.h"
#include "test_util.h"

namespace ftlab {
namespace {

struct Table {
  TimeseriesTable t;
  int Col(const std::string& name) const {
    for (size_t i = 0; i < t.columns.size(); ++i) {
      if (t.columns[i].name == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double At(size_t row, const std::string& name) const {
    return t.values[row * t.columns.size() + Col(name)];
  }
  Vec3 At3(size_t row, const std::string& a, const std::string& b, const std::string& c) const {
    return Vec3(At(row, a), At(row, b), At(row, c));
  }
};

Table RunTable(const std::string& rel, const std::vector<std::string>& sets = {}) {
  Scenario s = LoadScenario(test::SourcePath(rel), sets);
  const RunPlan plan = PlanScenario(s);
  Table tab;
  RunOptions o;
  o.write_outputs = false;
  o.table = &tab.t;
  const RunResult r = RunScenario(s, plan, o);
  EXPECT_LE(r.ExitCode(), 1) << r.diagnostic;
  return tab;
}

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
    // What: the contact list's force is the equations of motion's constraint wrench (no other
    // constraint acts on the arm) to 1e-4 relative (measured: 2.1e-5 at 20 N, printed below).
    EXPECT_NEAR((fc - ft).norm(), 0.0, 1e-4 * (1 + ft.norm())) << "row " << i;
    worst = std::max(worst, (fc - ft).norm() / (1 + ft.norm()));
    // Normal and friction parts of it (the normal part pushes into the surface).
    EXPECT_NEAR(fn, -fc.dot(normal), 1e-9 * (1 + fn));
    EXPECT_NEAR(fs, (fc - fc.dot(normal) * normal).norm(), 1e-9 * (1 + fn));
  }
  std::printf("contact force vs equations of motion: worst relative difference %.2g\n", worst);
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

}  // namespace
}  // namespace ftlab
