// Scenario files (YAML): model names, physics, initial state, phases, loads, outputs, expect.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/types.h"
#include "control/joint_pd.h"
#include "scenario/yaml_reader.h"
#include "sim/arm_model.h"

namespace ftlab {

/// Joint-space PD hold/track of a fixed target (phase controller "joint_pd").
struct JointPdPhase {
  std::optional<Vec6> target_q;  ///< rad; nullopt = the joint positions at the phase start
  JointPdGains gains;
};

/// One entry of `phases:`; phases run in order.
struct Phase {
  std::string name;
  std::string controller;           ///< "joint_pd" (later issues add more)
  std::optional<double> duration;   ///< s; nullopt only for the last phase (runs to the end)
  std::variant<JointPdPhase> spec;  ///< controller-specific settings
};

/// An external wrench on the tool via xfrc_applied: value(t) = shape(t) * (force, torque).
struct LoadEvent {
  enum class Frame { kWorld, kTool };
  std::string name;
  Vec3 force = Vec3::Zero();   ///< N
  Vec3 torque = Vec3::Zero();  ///< N*m, about the application site
  Frame frame = Frame::kWorld; ///< kTool: components in the site frame, rotating with it
  std::string site;            ///< application point; "" = the TCP site
  double start = 0.0;          ///< s
  double duration = 0.0;       ///< s; infinity = until the end
  double rise_time = 0.0;      ///< s; linear ramp up (and down at the end); 0 = step
  /// Shape factor in [0, 1] at time t.
  double Shape(double t) const;
};

/// An `expect:` bound on one metric.
struct Bound {
  std::string metric;
  std::optional<double> min, max;
  std::string where;  ///< file:line:col of the bound (for messages)
};

struct Scenario {
  std::string file;  ///< path as given
  std::string name;
  std::string description;
  ArmNames model;               ///< model.mjcf resolved against the scenario's folder
  double timestep = 0.001;      ///< s, physics step (overrides the MJCF's)
  double controller_period = 0.002;  ///< s, multiple of timestep; zero-order hold between samples
  int substeps = 2;             ///< controller_period / timestep
  Vec6 q0 = Vec6::Zero();       ///< rad
  Vec6 qd0 = Vec6::Zero();      ///< rad/s
  double duration = 1.0;        ///< s
  std::vector<Phase> phases;
  std::vector<LoadEvent> loads;
  std::string out_dir;          ///< default "runs/<name>"
  int log_decimation = 1;       ///< log every Nth controller sample
  std::vector<Bound> expect;
  YAML::Node resolved;          ///< every value explicit, after --set overrides
};

/// Reads and validates a scenario file, applying `overrides` ("key.path=value") first.
/// Throws ScenarioError ("file:line:col: key.path: message") on any bad input; does not load the
/// MJCF (see CheckScenarioModel).
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// Loads the scenario's model and checks what depends on it (joint limits of q0 and targets, load
/// sites). Throws ModelError / ScenarioError.
ArmModel LoadScenarioModel(const Scenario& s);

/// The resolved scenario as YAML text.
std::string ResolvedYaml(const Scenario& s);

}  // namespace ftlab
