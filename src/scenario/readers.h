// The scenario readers of scenario.cc's sections, one file per part of a scenario (internal to
// src/scenario/): phases (read_phase.cc; each kind's own keys are its folder's, ops/<kind>/), the
// plant, the sensor and the drives (read_plant.cc); targets and directions are ops/targets.h's.
// Each reads through a MapReader and throws ScenarioError.
#pragma once

#include <optional>
#include <string>

#include "ops/targets.h"
#include "scenario/scenario.h"
#include "schema/yaml_reader.h"

namespace ftlab::read {

/// Entry k of `phases:` (`last`: the final one), starting at *t_phase (advanced by its
/// duration); `path` is the scenario file, `resolved` the whole resolved scenario.
Phase ReadPhase(MapReader& r, size_t k, bool last, const std::string& path, const Scenario& s,
                double* t_phase, YAML::Node& resolved);
/// While set (for this thread), phases name their laws without loading them (a replay).
void SetReadingForReplay(bool on);

FtSensorSpec ReadSensor(MapReader& m);
/// `plant:` of the scenario's top level `top`.
PlantSpec ReadPlant(MapReader& top);
/// The named plant presets (`plant.preset`), "none" first.
std::vector<std::string> PlantPresetNames();
/// The named friction models (`environment.friction_model`), "mjcf" (the model's own) first.
std::vector<std::string> FrictionModelNames();
/// Writes the keys of root's `plant.preset` and `environment.friction_model` into root where the
/// scenario does not set them (before the scenario is read, after its overrides). An unknown
/// name is left to the section's reader.
void ExpandPresets(YAML::Node root);
DriveSpec ReadDrives(MapReader& d);

}  // namespace ftlab::read
