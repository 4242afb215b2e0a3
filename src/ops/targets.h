// What phases aim at, shared by the phase kinds (ops/<kind>/): pose targets solved by the IK,
// force and torque setpoints with their frames, and the readers of both (with orientations,
// directions and joint angles) through a MapReader. Each reader throws ScenarioError.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/types.h"
#include "ik/ik_solver.h"
#include "orientation/rotation.h"
#include "schema/key_spec.h"
#include "schema/yaml_reader.h"

namespace ftlab {

/// A TCP pose target in the base frame, in any orientation form, solved by the Ceres IK.
struct PoseSpec {
  Vec3 position = Vec3::Zero();  ///< m, TCP in the robot base frame B
  Mat3 R = Mat3::Identity();     ///< TCP orientation in B
  std::string form;              ///< the orientation form it was given in (e.g. "rpy")
  IkOptions ik;                  ///< residual form follows `form` unless ik.residual is given
  std::optional<Vec6> seed;      ///< IK seed (rad); default: the previous target / nominal pose
  std::string where;             ///< file:line:col of the pose, for messages
};

/// A force or torque setpoint (eq. 11): magnitude along a unit direction, stepped or ramped
/// from `initial` at the phase start (or at first touch) to `magnitude`.
struct SetpointSpec {
  double magnitude = 0.0;          ///< N or N*m
  double initial = 0.0;            ///< N or N*m at the start (in contact); at touch: the measured
  Vec3 direction = Vec3::UnitX();  ///< unit, in `frame`
  enum class Frame { kBase, kTool, kWorld };
  Frame frame = Frame::kBase;  ///< `direction`'s frame: base B, the TCP frame at the phase
                               ///< start, or the world W
  double ramp_time = 0.0;      ///< s; 0 = step (a quintic ramp otherwise)
};

/// The rotation from a setpoint's frame to B at the phase start (tool: R_BT; world: R_WB^T).
Mat3 FrameRotation(const SetpointSpec& sp, const Mat3& R_BT, const Mat3& R_WB = Mat3::Identity());
/// A setpoint's direction (unit, B) at the phase start.
Vec3 SetpointDirection(const SetpointSpec& sp, const Mat3& R_BT,
                       const Mat3& R_WB = Mat3::Identity());

/// A key in radians that also takes `name_deg` in degrees.
KeySpec AnglesKey(std::string name, std::string meaning);
/// The declared sections of a pose target at `at` ("initial.pose", "phases[].target_pose"):
/// the pose, its orientation and its IK options.
void AddPoseSections(std::vector<SectionSpec>* s, const std::string& at);
/// The declared sections of a force or torque setpoint at `at` ("phases[].force"), `unit` its
/// magnitude's: the setpoint and its direction's forms.
void AddSetpointSections(std::vector<SectionSpec>* s, const std::string& at,
                         const std::string& unit);

/// The keys of a phase's target, `target_q` (or `target_q_deg`) and `target_pose`, with the
/// default `def` in words (a pose target's sections: AddPoseSections at "target_pose").
std::vector<KeySpec> TargetKeys(const std::string& def);

namespace read {

/// `key` (rad) or `key_deg` (deg), not both; nullopt if neither is given, `def` is nullopt and
/// !required.
std::optional<Vec6> ReadAngles6(MapReader& r, const std::string& key, std::optional<Vec6> def,
                                bool required);
/// A list of 3 numbers, `def` if absent.
Vec3 ReadVec3(MapReader& r, const std::string& key, const Vec3& def);
/// {form, values, degrees, extrinsic} -> rotation; *form_out (may be null) gets the form. The
/// caller calls o.Done() (it may read more keys from the same map first).
Mat3 ReadOrientation(MapReader& o, OrientationForm* form_out);
/// A pose target: {position, orientation, ik, seed / seed_deg}.
PoseSpec ReadPose(MapReader& r);
/// A unit direction: a vector, an axis of an orientation, or a direction on a cone.
Vec3 ReadDirection(MapReader& r, const std::string& key, const Vec3& def);
/// A phase's target: `target_q` / `target_q_deg` into *q or `target_pose` into *pose, not both
/// (both left nullopt if neither is given).
void ReadTarget(MapReader& r, std::optional<Vec6>* q, std::optional<PoseSpec>* pose);
/// A force or torque setpoint {magnitude, initial, direction, frame, ramp_time}.
SetpointSpec ReadSetpoint(MapReader& r, const std::string& key);

}  // namespace read
}  // namespace ftlab
