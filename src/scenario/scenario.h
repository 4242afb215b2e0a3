// Scenario files (YAML): model names, physics, initial state, phases, loads, outputs, expect.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/types.h"
#include "control/builtin_laws.h"
#include "control/ft_feedback.h"
#include "drives/dc_motor.h"
#include "model/arm_model.h"
#include "ops/phase_kind.h"
#include "ops/registry.h"
#include "ops/targets.h"
#include "scenario/law_library.h"
#include "scenario/render_spec.h"
#include "schema/yaml_reader.h"

namespace ftlab {

/// One entry of `phases:`; phases run in order.
struct Phase {
  std::string name;
  std::string controller;           ///< the task's kind: "joint_pd", "move", "hold", "force_torque"
  std::string law;                  ///< the control law (`law:`; default by task, see laws.h)
  std::shared_ptr<const UserLaw> user_law;  ///< a users' law from a library (`law: {name, library}`)
  /// The law that runs the phase, the task's built-in one (TaskLaws) or user_law's: null only
  /// in a scenario read for a replay, which makes no law.
  const LawFactory* law_factory = nullptr;
  LawParams law_params;             ///< its validated parameters (`law.params`, or the gains)
  double law_timeout_s = 5.0;       ///< `law.update_timeout_s`: a library law's call budget (s)
  std::optional<double> duration;   ///< s; nullopt only for the last phase (runs to the end)
  /// The task's kind (ops/registry.h) and its keys as read: every layer asks the spec what the
  /// phase is (null only in a Phase made by hand for a law's tests).
  const ops::PhaseKind* kind = nullptr;
  std::shared_ptr<const ops::PhaseSpec> spec;
  double start = 0.0;               ///< s, from the phase durations
};

/// Joint torque drives between the regulators and MuJoCo's motors (`drives:`).
struct DriveSpec {
  bool dc_motor = false;              ///< false: ideal torque source (tau = tau*)
  std::array<MotorParams, 6> motors;  ///< default: UR5e-sized (size 3, 3, 3, 1, 1, 1)
  double current_bandwidth = 2000.0;  ///< rad/s, PI current loop (pole-zero cancellation)
  double current_loop_period = 1e-4;  ///< s
};

/// `plant:` - how the simulated robot differs from the controller's model. With the section the
/// controller computes its dynamics terms (M, gravity and Coriolis, passive torques, the tool's
/// weight and centre of mass) from its own copy of the nominal model and data, never from the
/// plant's; the plant alone carries the errors below.
struct PlantSpec {
  bool separate_model = false;       ///< the section is present
  double tool_mass_error_pct = 0.0;  ///< the tool's (payload's) mass: plant = (1 + e) nominal
  double tool_inertia_error_pct = 0.0;
  Vec3 tool_com_offset = Vec3::Zero();  ///< m, shift of its centre of mass in its body frame
  Vec6 link_mass_error_pct = Vec6::Zero();  ///< per arm link (mass and inertia scaled alike)
  Vec6 coulomb_friction = Vec6::Zero();     ///< N*m, dry friction added to each joint (MuJoCo
                                            ///< frictionloss: stiction included)
  Vec6 viscous_friction = Vec6::Zero();     ///< N*m*s/rad, added to each joint's damping
  Vec6 torque_constant_error_pct = Vec6::Zero();  ///< motor k_t: plant = (1 + e) nominal
  Vec6 resistance_error_pct = Vec6::Zero();       ///< motor R: plant = (1 + e) nominal
  int measurement_delay = 0;  ///< controller samples: the controller sees sample k - n
  int actuation_delay = 0;    ///< controller samples: a command acts from sample k + n
  bool Perturbs() const;      ///< any perturbation (else the plant equals the model)
};

/// An external wrench on the tool via xfrc_applied: value(t) = shape(t) * (force, torque).
struct LoadEvent {
  enum class Frame { kWorld, kBase, kTool };
  std::string name;
  Vec3 force = Vec3::Zero();   ///< N
  Vec3 torque = Vec3::Zero();  ///< N*m, about the application site
  Frame frame = Frame::kWorld; ///< kBase: components in B; kTool: in the site frame, rotating
                               ///< with it
  std::string site;            ///< application point; "" = the TCP site
  double start = 0.0;          ///< s
  double duration = 0.0;       ///< s; infinity = until the end
  double rise_time = 0.0;      ///< s; linear ramp up (and down at the end); 0 = step
  bool after_touch = false;    ///< `start` counts from the first contact of a force phase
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
  double max_joint_speed = 2 * M_PI;  ///< rad/s; faster is a fault (exit 3; 0 = no check)
  Vec6 q0 = Vec6::Zero();       ///< rad
  std::optional<PoseSpec> initial_pose;  ///< solved into RunPlan::q0 by PlanScenario
  Vec6 qd0 = Vec6::Zero();      ///< rad/s
  double duration = 1.0;        ///< s
  std::vector<Phase> phases;
  std::vector<LoadEvent> loads;
  DriveSpec drives;
  FtSensorSpec sensor;         ///< realism of the FT sensor (`sensor:`)
  PlantSpec plant;             ///< `plant:`
  std::string fixture;         ///< equality (weld) engaged from the start ("" = none)
  /// s: solref time constant given to every geom and equality of the model (the environment's
  /// stiffness); nullopt = as in the MJCF.
  std::optional<double> contact_time_constant;
  /// MuJoCo's solimp (d0, d_width, width m) given to every geom (`environment.contact_solimp`):
  /// the constraint's impedance at zero penetration, at `width` and beyond; nullopt = the MJCF's.
  std::optional<Vec3> contact_solimp;
  std::optional<double> friction;  ///< sliding friction of every geom (`environment.friction`)
  std::optional<double> impratio;  ///< MuJoCo's frictional-to-normal impedance ratio (elliptic
                                   ///< cones; `environment.impratio`)
  /// MuJoCo's noslip post-solve iterations (`environment.noslip_iterations`): over a weak
  /// main-solve friction they make a decoupled contact's friction Coulomb (stick without creep,
  /// slide at mu F_n); not an arm's, whose inertia couples normal and tangent (model/contact_probe.h).
  std::optional<int> noslip_iterations;
  /// Contact dimensions of every geom (`environment.condim`): 3 is sliding friction only; 6 adds
  /// torsional and rolling friction, which share the elliptic cone and which MuJoCo 2.2.2's
  /// noslip leaves viscous.
  std::optional<int> condim;
  std::string out_dir;          ///< default "runs/<name>"
  int log_decimation = 1;       ///< log every Nth controller sample
  std::vector<Bound> expect;
  RenderSpec render;            ///< `render:` (used by --video, --frames and ftlab render)
  YAML::Node resolved;          ///< every value explicit, after --set overrides
};

/// Reads and validates a scenario file, applying `overrides` ("key.path=value") first.
/// Throws ScenarioError ("file:line:col: key.path: message") on any bad input; does not load the
/// MJCF (see CheckScenarioModel).
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// As LoadScenario, for a replay of a finished run (render): users' laws are named but not
/// loaded (a replay needs none; the library may be gone).
Scenario LoadScenarioForReplay(const std::string& path);

/// A scenario fragment: a YAML map of dotted key paths to values (as `ftlab tune` writes), read
/// as --set overrides "key=value" in file order. Throws ScenarioError naming the file.
std::vector<std::string> ReadOverridesFile(const std::string& path);

/// Reads and parses a YAML file (`what` names it in errors: "scenario", "study"): text only,
/// within the size and nesting guard, syntax errors as file:line:col. Throws ScenarioError.
YAML::Node LoadYamlFile(const std::string& path, const std::string& what);

/// Bounds on known metrics under `key` of `parent` ({metric: {min, max}}, absent = none), as
/// `expect:` takes them: an unknown metric is refused with the nearest name.
std::vector<Bound> ReadBounds(MapReader& parent, const std::string& key);

/// The resolved scenario as YAML text.
std::string ResolvedYaml(const Scenario& s);

}  // namespace ftlab
