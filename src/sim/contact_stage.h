// The ground truth of the tool's environment, read from MuJoCo's constraint forces after the
// physics step they are of: where the tool touches its environment, the outward normal there,
// the force it exerts (the contact list, mj_contactForce), and the referee wrench every
// contact_* metric judges (F_true, T_true): the tool's contacts' wrench about the TCP plus a
// fixture's (a weld or connect between the tool side and the rest). It is independent of the
// eq. 12 and sensor paths (physics as the referee).
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "common/sample.h"
#include "model/arm_model.h"

namespace ftlab {

class ContactStage {
 public:
  /// The tool is the subtree of arm.ft_body() (sensor's tool side and the tool).
  ContactStage(const ArmModel& arm, const mjModel* m);
  /// Reads d's contacts and the referee wrench (in B, the tool's on its environment, about the
  /// TCP). Valid only when d's kinematics, contact list and constraint forces are of the same
  /// step: after mj_forward, or after mj_step2 (before the next mj_step1). No allocation.
  ///
  /// The contacts' part is the contact list's forces and torques (condim 4/6) with their
  /// moments about the TCP. A fixture's part comes from the equations of motion, the
  /// generalized constraint force M qacc - qfrc_smooth less every other constraint row's
  /// J^T f, mapped through the TCP Jacobian: MuJoCo 2.2.2's own weld force (efc_force, and the
  /// qfrc_constraint and site sensors made of it) disagrees with qacc when a weld closes the
  /// loop (google-deepmind/mujoco#2533). Without a fixture the referee is the contact list's.
  void Measure(const mjModel* m, mjData* d, ContactReading* out, Wrench* truth);

 private:
  // The fixture's wrench in W (the tool's on the environment, about the TCP); 0 without one.
  void FixtureWrench(const mjModel* m, mjData* d, Vec3* f_W, Vec3* t_W);

  const ArmModel& arm_;
  std::vector<char> tool_geom_;   // per geom: on the tool side
  std::vector<char> fixture_eq_;  // per equality: a weld/connect between the tool side and the rest
  std::vector<mjtNum> scratch_;   // the Jacobian (6 nv), M qacc and J^T f (nv each), the masked
                                  // forces (njmax)
};

}  // namespace ftlab
