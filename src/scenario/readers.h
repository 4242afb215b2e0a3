// The scenario readers of scenario.cc's sections, one file per part of a scenario (internal to
// src/scenario/): targets and directions (read_pose.cc), phases (read_phase.cc), the plant, the
// sensor and the drives (read_plant.cc). Each reads through a MapReader and throws ScenarioError.
#pragma once

#include <optional>
#include <string>

#include "scenario/scenario.h"
#include "schema/yaml_reader.h"

namespace ftlab::read {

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
/// A force or torque setpoint {magnitude, initial, direction, frame, ramp_time}.
SetpointSpec ReadSetpoint(MapReader& r, const std::string& key);

/// Entry k of `phases:` (`last`: the final one), starting at *t_phase (advanced by its
/// duration); `path` is the scenario file, `resolved` the whole resolved scenario.
Phase ReadPhase(MapReader& r, size_t k, bool last, const std::string& path, const Scenario& s,
                double* t_phase, YAML::Node& resolved);
/// While set (for this thread), phases name their laws without loading them (a replay).
void SetReadingForReplay(bool on);

FtSensorSpec ReadSensor(MapReader& m);
/// `plant:` of the scenario's top level `top`.
PlantSpec ReadPlant(MapReader& top);
DriveSpec ReadDrives(MapReader& d);

}  // namespace ftlab::read
