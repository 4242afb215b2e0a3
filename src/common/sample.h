// The typed per-sample record of a run: what every observer (time-series log, metric
// accumulators, render record) reads at each controller sample. Frames: W world, B robot base,
// S FT sensor site, T TCP; wrenches are those the tool exerts on the environment, about the TCP.
#pragma once

#include <array>

#include "common/types.h"

namespace ftlab {

/// The tool's contacts at one instant, in B (the robot base; NaN point and normal without contact).
struct ContactReading {
  int count = 0;                 ///< contacts between the tool side of the sensor and the rest
  Vec3 point_B = Vec3::Zero();   ///< m: the normal-force-weighted mean of the contact points
  Vec3 normal_B = Vec3::Zero();  ///< unit: the environment's outward normal (weighted mean)
  Vec3 force_B = Vec3::Zero();   ///< N: the force the tool exerts on the environment (sum)
  double normal_force = 0;      ///< N: sum of the normal components (>= 0)
  double tangential_force = 0;  ///< N: |force_B - (force_B . normal_B) normal_B| (friction)
};

/// What the operations' parts (ops/) record per sample, each part in its own slots: ops/registry.h
/// assigns them in registration order, and timeseries.csv writes them, in that order, last.
constexpr int kPartSlots = 16;
using PartRecord = std::array<double, kPartSlots>;

/// The task kind of a phase (the scenario's `controller:`).
enum class TaskKind { kJointPd, kMove, kHold, kForceTorque };

struct Sample {
  long k = 0;         ///< controller sample index from the run's start (windows use it)
  double t = 0.0;     ///< s, physics time of the sample
  int phase = -1;     ///< index of the active phase
  TaskKind kind = TaskKind::kHold;
  // Sensed state.
  Vec6 q = Vec6::Zero(), qd = Vec6::Zero();  ///< rad, rad/s
  Vec3 p_BT = Vec3::Zero();                  ///< m
  Mat3 R_BT = Mat3::Identity();
  Vec3 f_S = Vec3::Zero();                   ///< N, raw FT force in S
  Vec3 f_B = Vec3::Zero(), tau_B = Vec3::Zero();  ///< N, N*m: raw FT reading expressed in B
  Vec3 weight_S = Vec3::Zero();  ///< N: what the sensor reads at rest with a free tool, in S
  Vec3 weight_B = Vec3::Zero();  ///< the same in B
  // The run's final commanded TCP pose (last move's end or joint_pd pose target), in B.
  bool has_goal = false;
  Vec3 p_goal = Vec3::Zero();
  Mat3 R_goal = Mat3::Identity();
  Vec3 rpy_goal = Vec3::Zero();  ///< rad, R_goal as RPY (constant: computed once, not per row)
  // Position reference (NaN where the task has no joint or TCP reference).
  Vec6 q_ref = Vec6::Zero(), q_err = Vec6::Zero();  ///< rad
  Vec3 p_ref = Vec3::Zero();                        ///< m, planned TCP position (moves, paths)
  Mat3 R_ref = Mat3::Identity();  ///< planned TCP orientation (NaN where none: a path's)
  // Force-torque task (NaN setpoints outside force phases).
  Vec3 F_p = Vec3::Zero(), T_p = Vec3::Zero();  ///< N, N*m: the wrench program
  Vec3 dir_F = Vec3::UnitX(), dir_T = Vec3::UnitX();  ///< unit, B (force phases)
  bool touched = false;     ///< force phase in contact (touch detected)
  bool touched_now = false;  ///< the touch was detected at this sample
  Wrench feedback;   ///< (F_r, T_r): the regulated feedback path
  Wrench sensor, computed, truth;  ///< the three feedback paths (sensor, eq. 12, physics)
  Wrench tool_inertia;  ///< the model's inertial wrench of the tool below the sensor
  // Commands and drives.
  Vec6 tau_cmd = Vec6::Zero();   ///< N*m, regulator output tau*
  Vec6 tau_act = Vec6::Zero();   ///< N*m, delivered by the drives (last physics step)
  Vec6 current = Vec6::Zero(), voltage = Vec6::Zero();  ///< A, V (NaN: ideal drives)
  // Loads.
  Vec3 load_f_W = Vec3::Zero(), load_t_W = Vec3::Zero();  ///< N, N*m: total applied load
  Vec6 tau_ikine = Vec6::Zero();  ///< N*m: ikine-FT J^T W_L of the active loads (NaN: no loads)
  Vec6 tau_load = Vec6::Zero();   ///< N*m: static estimate bias - tau_act (NaN: no loads)
  bool loads_settled = false;     ///< a load is fully on and 100 ms old (ikine-FT comparison)
  // Ground truth of the tool's contacts (the last physics step's, like `truth`).
  ContactReading contact;
  double t_touch = 0.0;  ///< s: the run's first touch of a force phase (NaN before it)
  PartRecord parts{};    ///< the operations' parts' own values (ops/registry.h)
};

}  // namespace ftlab

namespace ftlab {

/// Reads each sample of a run (time-series log, metric accumulators, render record).
class SampleObserver {
 public:
  virtual ~SampleObserver() = default;
  virtual void OnSample(const Sample& s) = 0;
};

}  // namespace ftlab
