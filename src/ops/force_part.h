// An operation's part of a force-torque phase: one folder under ops/ declares the part's keys,
// reads them, programs its samples, names its record's columns and measures its metrics, and
// ops/registry.cc lists it. A phase composes the parts it names (`lift_off:` ...) explicitly: the
// force task calls each at fixed points of its sample, in registration order.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/types.h"
#include "control/control_law.h"
#include "metrics/part_metrics.h"
#include "schema/key_spec.h"
#include "schema/yaml_reader.h"

namespace ftlab::ops {

/// What a part may check of the force phase it is composed into, when it is read.
struct ForceCore {
  double force_magnitude = 0;            ///< N: the force setpoint's final magnitude
  double torque_magnitude = 0;           ///< N*m: the torque setpoint's
  double torque_ramp_time = 0;           ///< s: the torque setpoint's ramp
  double force_ramp_time = 0;            ///< s: the force setpoint's
  Vec3 force_direction = Vec3::UnitX();  ///< unit: the force's direction in its own frame
};

/// What a part sees of a force phase at its first sample.
struct ForceStart {
  Mat3 R_BT = Mat3::Identity();     ///< the TCP's orientation (B)
  Mat3 R_frame = Mat3::Identity();  ///< the force direction's frame in B
  Vec3 dir_F = Vec3::UnitX();       ///< unit, B: the force setpoint's direction
  Vec3 dir_T = Vec3::UnitX();       ///< unit, B: the torque setpoint's
  double touch_threshold = 1.0;     ///< N: the touch's |F_r|
};

/// What a run's part accumulator is told before the run.
struct PartRunSetup {
  std::vector<ForceCore> phases;  ///< each phase's core (zeros for position phases)
  long n_samples = 0;             ///< the run's scheduled controller samples
};

/// A part's keys as read, one per phase that names the part (each part derives its own).
class PartSpec {
 public:
  virtual ~PartSpec() = default;
};

/// One controller sample of a force phase in contact, as the force task shares it with a part.
struct ForceStep {
  LawInput* in = nullptr;         ///< the law's input: setpoints, velocity program, flags
  long k_contact = 0;             ///< the touch's sample
  double F_last = 0, T_last = 0;  ///< N, N*m: the magnitudes programmed at the last sample
  double F_now = 0, T_now = 0;    ///< this sample's (Magnitudes may change them)
  Vec3 dir_F = Vec3::UnitX();     ///< unit, B: the force setpoint's direction at the phase start
  Vec3 dir_T = Vec3::UnitX();     ///< unit, B: the torque setpoint's
  bool touched_now = false;       ///< this is the touch's sample (or the phase's first in contact)
  /// At Finish: a part's program rules the magnitudes at this sample (the lift-off's ramp).
  bool magnitudes_ruled = false;
  /// s from the touch to the end of the phase's motion (0: none): the motion sets it at Finish.
  double program_end = 0;
  // What the sample reports (TaskStatus), which a part may change at Finish: the planned TCP
  // position and orientation (NaN: none), and the setpoints' directions now.
  Vec3 p_ref = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Mat3 R_ref = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 status_dir_F = Vec3::UnitX(), status_dir_T = Vec3::UnitX();
  double* record = nullptr;  ///< the part's own slots of this sample's record
};

/// A part's program over one phase.
class PartProgram {
 public:
  virtual ~PartProgram() = default;
  /// The phase's first sample: the part starts afresh.
  virtual void Start(const ForceStart& start) { (void)start; }
  /// After the setpoints' own ramps, before F_p and T_p are set: may change F_now and T_now.
  virtual void Magnitudes(ForceStep* step) { (void)step; }
  /// True if at sample k this part's magnitudes rule over the phase's force program along a path.
  virtual bool RulesMagnitudes(long k) const {
    (void)k;
    return false;
  }
  /// Last in the sample, after the setpoints and the motion: may change any of the law's input.
  virtual void Finish(ForceStep* step) { (void)step; }
};

/// One slot of a part's record: its timeseries.csv column.
struct PartColumn {
  std::string name;
  std::string unit;
  double idle = 0;  ///< the value outside the part (before it, other phases, runs without it)
};

/// A joint of the model outside the arm that a part watches (a nut's hinge): each sample of the
/// phase its position and velocity (the physics' ground truth) go into two of the part's record
/// slots, and a video replays the joint from the position's column.
struct JointProbe {
  std::string key;       ///< the part's key that names the joint ("joint"), for messages
  std::string joint;     ///< its MJCF name
  std::string expected;  ///< what a wrong name is told to give ("the nut's, e.g. nut_hinge")
  int q_slot = 0;        ///< the record slot of its position (relative to the part's first)
  int qd_slot = 1;       ///< and of its velocity
};

/// An operation's part: everything ftlab knows of it.
class ForcePart {
 public:
  virtual ~ForcePart() = default;
  /// The force_torque phase's key that composes the part into the phase ("lift_off").
  virtual KeySpec Key() const = 0;
  /// The part's own sections, their paths relative to the phase ("lift_off").
  virtual std::vector<SectionSpec> Sections() const = 0;
  /// Reads the part's map from the phase's reader (the key is present), checking that it can be
  /// composed with the phase (ScenarioError naming the key if not).
  virtual std::shared_ptr<const PartSpec> Read(MapReader& phase, const ForceCore& core) const = 0;
  /// The part's program for one phase (dt: the controller period).
  virtual std::unique_ptr<PartProgram> MakeProgram(const PartSpec& spec, double dt) const = 0;
  /// The record's slots, in order (at most a few; ops/registry.cc checks they fit).
  virtual std::vector<PartColumn> Columns() const = 0;
  /// The metrics the part writes to metrics.json.
  virtual std::vector<PartMetricInfo> Metrics() const = 0;
  /// A run's accumulator of those metrics.
  virtual std::unique_ptr<PartAccumulator> MakeAccumulator(const PartRunSetup& setup) const = 0;
  /// s after the touch at which an event of the part ends the force step's window (the motion's
  /// start; none by default): the step metrics are judged up to the sample then.
  virtual std::optional<double> StepWindowEnd(const PartSpec& spec) const {
    (void)spec;
    return std::nullopt;
  }
  /// The joints of the model the part watches in a phase (none by default): a hinge outside the
  /// arm each (checked when the run is planned).
  virtual std::vector<JointProbe> Probes(const PartSpec& spec) const {
    (void)spec;
    return {};
  }
};

/// A part's spec as the part's own type (for the part that read it).
template <typename T>
const T& SpecAs(const PartSpec& spec) {
  return dynamic_cast<const T&>(spec);
}

}  // namespace ftlab::ops
