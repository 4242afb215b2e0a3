// External loads (the seed's Force_L / Torque_L at t_L) and the ikine-FT block: the loads'
// wrenches go into mjData::xfrc_applied each physics step; ikine-FT maps them to the joint
// torques they exert, J^T (F_L; T_L). Load times are snapped once to physics steps
// (n = round(t / dt)), so a load never starts a step late from accumulated floating-point time.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "common/types.h"
#include "model/arm_model.h"
#include "scenario/scenario.h"

namespace ftlab {

class LoadStage {
 public:
  /// Resolves each load's site in `m` (checked by PlanScenario); dt is the physics step (s).
  /// Loads that start relative to the first touch wait until Touch() is called.
  LoadStage(const std::vector<LoadEvent>& loads, const ArmModel& arm, const mjModel* m, double dt);

  /// The first touch of a force phase at physics step n: touch-relative loads start from it.
  void Touch(long n);
  /// Writes every load's wrench at physics step n into d->xfrc_applied (at the body's COM) and
  /// returns the totals in W (N, N*m).
  void Apply(const mjModel* m, mjData* d, long n, Vec3* f_total_W, Vec3* t_total_W) const;
  /// ikine-FT: the joint torques the loads exert at physics step n (N*m).
  Vec6 JointTorques(const mjModel* m, const mjData* d, long n);
  /// A load is fully on (shape 1) and 100 ms old at step n: the static estimate has settled.
  bool Settled(long n) const;
  bool empty() const { return loads_.empty(); }
  size_t size() const { return loads_.size(); }
  /// Load k at physics step n: false if it is off; else its application point, force and
  /// torque in W (as Apply writes them) and its shape factor in (0, 1].
  bool Active(size_t k, const mjData* d, long n, Vec3* point_W, Vec3* f_W, Vec3* t_W,
              double* shape) const;

 private:
  double Shape(size_t k, long n) const;  // in [0, 1]
  // The load's wrench at step n in W, or false if it is off.
  bool Wrench(size_t k, const mjData* d, long n, Vec3* f, Vec3* tq) const;

  std::vector<LoadEvent> loads_;
  std::vector<long> start_, length_;  // physics steps (length: LONG_MAX = until the end)
  std::vector<int> site_, body_;
  const ArmModel& arm_;
  double dt_;
  std::vector<mjtNum> jac_;
  bool touched_ = false;
};

}  // namespace ftlab
