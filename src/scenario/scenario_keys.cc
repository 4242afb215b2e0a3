// The declared keys of a scenario file: every section the scenario readers read, with type, unit
// and meaning. Defaults and ranges are the readers' own (captured by the reference generator).
#include "scenario/scenario_keys.h"

#include "control/builtin_laws.h"
#include "ops/registry.h"

namespace ftlab {
namespace {

using T = KeyType;

KeySpec K(std::string name, T type, std::string unit, std::string meaning) {
  return DeclareKey(std::move(name), type, std::move(unit), std::move(meaning));
}
// A key in radians that also takes `name_deg` in degrees.
KeySpec Angles(std::string name, std::string meaning) {
  return KeySpec{std::move(name), T::kNumbers, "rad", std::move(meaning), true, ""};
}

// The keys of a law's parameters in `group` ("" for its plain ones; "force" for force.kp, ...),
// from the law's own declarations (control/builtin_laws.h); a group is one map key, with its
// meaning from `groups`.
std::vector<KeySpec> LawKeys(const LawFactory& law, const std::string& group,
                             const std::map<std::string, std::string>& groups = {}) {
  std::vector<KeySpec> out;
  std::string last_group;
  for (const LawParam& p : law.params) {
    const size_t dot = p.name.find('.');
    const std::string g = dot == std::string::npos ? "" : p.name.substr(0, dot);
    if (!group.empty()) {
      if (g == group) out.push_back(K(p.name.substr(dot + 1), T::kNumber, p.unit, p.meaning));
      continue;
    }
    if (!g.empty()) {
      if (g != last_group) out.push_back(K(g, T::kMap, "", groups.at(g)));
      last_group = g;
      continue;
    }
    const T type = p.type == LawParam::Type::kFlag     ? T::kBool
                   : p.type == LawParam::Type::kJoints ? T::kNumbers
                                                       : T::kNumber;
    out.push_back(K(p.name, type, p.unit, p.meaning));
  }
  return out;
}

// {form, values, degrees, extrinsic}: an orientation in any form.
std::vector<KeySpec> OrientationKeys() {
  return {
      K("form", T::kString, "",
        "the form: `rpy`, `oa`, `axis-angle`, `quat`, `matrix`, `rotvec`, `euler-zyz`, "
        "`cardan-xyz`, ... (the 6 Euler and 6 Cardan sequences)"),
      K("values", T::kNumbers, "", "the form's values (angles in rad unless `degrees`)"),
      K("degrees", T::kBool, "", "angles in degrees"),
      K("extrinsic", T::kBool, "", "euler-/cardan- sequences about fixed axes"),
  };
}

// A pose target at `at` ("initial.pose", "phases[].target_pose").
void AddPose(std::vector<SectionSpec>* s, const std::string& at) {
  s->push_back(
      {at,
       "",
       "a TCP pose, solved by the IK when the scenario is prepared",
       {K("position", T::kNumbers, "m",
          "the TCP in the base frame (3); an unreachable pose is bad input naming its key (exit "
          "2), and the IK's outcome goes to metrics.json under `ik`"),
        K("orientation", T::kMap, "", "the TCP's orientation in any form"),
        K("ik", T::kMap, "", "the IK's options"),
        Angles("seed", "IK seed (6): picks the arm's branch (elbow, wrist flip)")
            .Default("the previous target (or q0); for `initial.pose` the nominal pose")}});
  s->push_back({at + ".orientation", "", "the pose's orientation", OrientationKeys()});
  s->push_back(
      {at + ".ik",
       "",
       "options of the bounded least-squares IK",
       {K("residual", T::kString, "",
          "the orientation residual: `oa` (6), `axis-angle`, `rpy`, `rotvec`")
            .Default("follows the form"),
        K("mode", T::kString, "", "`analytic` derivatives or `jacobian-free` (numeric)"),
        K("position_tolerance", T::kNumber, "m", "converged below this position error"),
        K("orientation_tolerance", T::kNumber, "rad", "converged below this rotation angle"),
        K("max_restarts", T::kInteger, "",
          "seeded restarts: results are deterministic unless the time budget runs out"),
        K("time_budget_s", T::kNumber, "s", "wall-time budget of the solve")}});
}

// A force or torque setpoint at `at` ("phases[].force").
void AddSetpoint(std::vector<SectionSpec>* s, const std::string& at, const std::string& unit) {
  s->push_back(
      {at,
       "",
       "a setpoint vector (F_p or T_p, the seed's eq. 11)",
       {K("magnitude", T::kNumber, unit, "its modulus: F_p or T_p (the seed's eq. 11)"),
        K("initial", T::kNumber, unit,
          "the setpoint at the phase start: in-contact steps go from initial to magnitude"),
        K("direction", T::kAny, "",
          "a vector `[x, y, z]` (normalised); an axis of an orientation `{form, values, "
          "degrees, extrinsic, axis: n | o | a}`, e.g. Fig. 4's `{form: rpy, degrees: true, "
          "values: [0, 85, 0], axis: a}`; or a direction on a cone `{form: cone, normal, "
          "reference, inclination, azimuth}` (below)")
            .Default("[1, 0, 0]"),
        K("frame", T::kString, "", "`base`, `world`, or `tool` (the TCP frame at the phase start)"),
        K("ramp_time", T::kNumber, "s",
          "quintic ramp from the start (or from the force measured at the touch), rounded to "
          "whole controller samples: the program is exactly at its final value after "
          "round(ramp_time/Ts) samples")}});
  std::vector<KeySpec> axis = OrientationKeys();
  axis.push_back(K("axis", T::kString, "", "which axis of the orientation: `n`, `o` or `a`"));
  s->push_back({at + ".direction", "", "the direction as an axis of an orientation", axis});
  s->push_back(
      {at + ".direction",
       "cone",
       "the direction on a cone about a normal",
       {K("form", T::kString, "", "`cone`"), K("normal", T::kNumbers, "", "the cone's axis (3)"),
        K("reference", T::kNumbers, "",
          "the zero of the azimuth: its part across the normal (3; not parallel to it)"),
        K("inclination", T::kNumber, "deg", "angle from the normal, in [0, 180]"),
        K("azimuth", T::kNumber, "deg",
          "about the normal from the reference, +90° towards normal × reference")}});
}

std::vector<KeySpec> PhaseCommonKeys() {
  return {
      K("name", T::kString, "", "the phase's label").Default("`phaseN`"),
      K("controller", T::kString, "",
        "the task: `joint_pd`, `move` (follow a planned program), `hold` (hold the last target "
        "while loads act), `force_torque` (closed-loop force-torque control)"),
      K("law", T::kAny, "",
        "the control law: a name (the task's built-in law, or a factory law of ftlab with its "
        "defaults), or `{name, library, params}` for a users' law")
          .Default("the task's built-in law: `joint_pd`, `joint_pid` (move, hold), `ft_pid`"),
      K("duration", T::kNumber, "s", "the phase's length; the last phase runs to the end")
          .Default("required, except in the last phase"),
  };
}

std::vector<KeySpec> With(std::vector<KeySpec> keys, const std::vector<KeySpec>& more) {
  keys.insert(keys.end(), more.begin(), more.end());
  return keys;
}

// A phase and its keys per controller.
std::vector<SectionSpec> PhaseKinds() {
  std::vector<SectionSpec> s;
  // joint_pd: default q at the phase start; move: one of them required.
  const auto target = [](const std::string& def) {
    return std::vector<KeySpec>{
        Angles("target_q", "joint target (6)").Default(def),
        K("target_pose", T::kMap, "", "a pose target, solved by the IK (instead of target_q)")
            .Default(def),
    };
  };
  s.push_back({"phases[]", "", "one phase: a task with its control law", PhaseCommonKeys()});
  s.push_back({"phases[]", "joint_pd",
               "joint-space PD, derivative on the measurement, output clamped to the motor limits",
               With(With(PhaseCommonKeys(), target("q at the phase start")),
                    LawKeys(JointPdLawFactory(), ""))});
  s.push_back(
      {"phases[]", "move", "position control along a program planned when the scenario is prepared",
       With(
           With(PhaseCommonKeys(), target("required: target_q or target_pose")),
           {K("path", T::kString, "",
              "`cartesian`: a straight TCP line with the orientation on the SO(3) geodesic, the IK "
              "solved each controller sample (its branch kept); `joint`: joint-space "
              "interpolation"),
            K("profile", T::kString, "",
              "`quintic` or `trapezoidal`: one s(t) for all coordinates, so every axis arrives "
              "together"),
            K("approach_distance", T::kNumber, "m",
              "stop short of a pose target, backed off along its approach axis a (the pre-contact "
              "approach pose); a following `move` to the same pose (a YAML anchor avoids repeating "
              "it) goes straight in"),
            K("limits", T::kMap, "", "the program's speed and acceleration limits"),
            K("gains", T::kMap, "", "the joint regulators' gains")})});
  s.push_back({"phases[]", "hold", "holds the previous phase's final joint target",
               With(PhaseCommonKeys(), {K("gains", T::kMap, "", "the joint regulators' gains")})});
  s.push_back(
      {"phases[]", "force_torque", "the seed's force-torque control (eqs. 11-15)",
       With(PhaseCommonKeys(),
            {K("force", T::kMap, "", "the force setpoint F_p"),
             K("torque", T::kMap, "", "the torque setpoint T_p"),
             K("feedback", T::kString, "",
               "`sensor` (the FT sensor) or `computed` ((J^T)⁻¹ Q_r from the drives' torques, the "
               "seed's eq. 12)"),
             K("gains", T::kMap, "", "the force-torque law's gains"),
             K("approach", T::kMap, "",
               "start in free space: move along the force direction until the touch, then ramp the "
               "force from the measured value; a phase that never touches fails the run")})});
  for (const ops::RegisteredPart& part : ops::ForceParts()) s.back().keys.push_back(part.part->Key());
  return s;
}

// A phase's pose target, users' law and position control.
std::vector<SectionSpec> PositionParts() {
  std::vector<SectionSpec> s;
  AddPose(&s, "phases[].target_pose");
  s.push_back(
      {"phases[].law",
       "",
       "a users' law from a library (or one the embedding program registered)",
       {K("name", T::kString, "", "the law's registered name"),
        K("library", T::kString, "",
          "a shared library: a path (relative to the scenario's folder) or a name looked up as "
          "lib<name>.so in $FTLAB_LAW_PATH and laws/ beside ftlab")
            .Default("none: a law the embedding program registered (a Python law)"),
        K("params", T::kMap, "", "the law's declared parameters, each a number in its range"),
        K("update_timeout_s", T::kNumber, "s",
          "one call of the law may take this long before the watchdog stops the run")}});
  s.push_back(
      {"phases[].law.params", "", "the law's parameters, as the law declares them", {}, true});
  s.push_back({"phases[].limits",
               "",
               "limits of a planned move",
               {K("linear_velocity", T::kNumber, "m/s", "TCP speed"),
                K("linear_acceleration", T::kNumber, "m/s²", "TCP acceleration"),
                K("angular_velocity", T::kNumber, "rad/s", "TCP angular speed"),
                K("angular_acceleration", T::kNumber, "rad/s²", "TCP angular acceleration"),
                K("joint_velocity", T::kNumbers, "rad/s",
                  "per joint (6); programs are stretched until they hold"),
                K("joint_acceleration", T::kNumbers, "rad/s²", "per joint (6)")}});
  s.push_back({"phases[].gains", "", "joint position regulators: a triple real pole at −ω per joint",
               LawKeys(JointPidLawFactory(), "")});
  return s;
}

// The force-torque law's gains and PIDs.
std::vector<SectionSpec> ForceGains() {
  std::vector<SectionSpec> s;
  const LawFactory ft_pid = FtPidLawFactory();
  const std::map<std::string, std::string> pids = {
      {"force",
       "the force PID `{kp, ki, kd, tf}`: the same on each axis (identical X/Y/Z dynamics), on "
       "the reference-model error"},
      {"torque",
       "the torque PID `{kp, ki, kd, tf}`: the same on each axis, on the reference-model error"}};
  s.push_back(
      {"phases[].gains", "force_torque", "the force-torque law `ft_pid`", LawKeys(ft_pid, "", pids)});
  for (const auto& [group, meaning] : pids) {
    s.push_back({"phases[].gains." + group, "", "a digital PID (derivative filtered by tf)",
                 LawKeys(ft_pid, group)});
  }
  return s;
}

// A force phase's setpoints, approach, motion, screwing and lift-off.
std::vector<SectionSpec> ForceParts() {
  std::vector<SectionSpec> s;
  AddSetpoint(&s, "phases[].force", "N");
  AddSetpoint(&s, "phases[].torque", "N·m");
  s.push_back(
      {"phases[].approach",
       "",
       "approach the surface from free space along the force direction",
       {K("speed", T::kNumber, "m/s",
          "the approach's speed along the force direction; the impact is about m_eff·v/τ_c (2 "
          "mm/s ≈ 5 N at τ_c 5 ms)"),
        K("touch_threshold", T::kNumber, "N", "the touch: |F_r| reaches this"),
        K("tare", T::kBool, "",
          "zero the feedback at the approach's first sample (in free space, as an FT sensor is "
          "tared before contact): the wrench read then is subtracted for the rest of the phase, "
          "so a payload error, a bias or a drift up to then no longer reads as a touch; "
          "`feedback_error_sensor_N` still judges the untared sensor path"),
        K("regulate_after", T::kNumber, "s",
          "the PIDs start this long after the touch, in whole samples (the feed-forward alone "
          "takes the impact); default the force ramp + 4 τ_d")
            .Default("the force ramp + 4 τ_d")}});
  return s;
}

// The maps inside a phase, after the phase itself.
std::vector<SectionSpec> Phases() {
  std::vector<SectionSpec> s = PhaseKinds();
  for (auto part : {PositionParts, ForceGains, ForceParts}) {
    for (SectionSpec& x : part()) s.push_back(std::move(x));
  }
  // The operations' parts (ops/registry.h) declare their own sections inside a phase.
  for (const ops::RegisteredPart& part : ops::ForceParts()) {
    for (SectionSpec& x : part.part->Sections()) {
      x.path = "phases[]." + x.path;
      s.push_back(std::move(x));
    }
  }
  return s;
}

std::vector<SectionSpec> Plant() {
  return {
      {"plant",
       "",
       "the simulated robot differs from the controller's model (present, even `{}`: the "
       "controller computes its dynamics on its own copy of the nominal model)",
       {K("tool", T::kMap, "", "the payload beyond the sensor"),
        K("link_mass_error_pct", T::kNumbers, "%",
          "per arm link (6, or one number): mass and inertia"),
        K("joint_friction", T::kMap, "", "friction added to the plant's joints"),
        K("motor", T::kMap, "", "errors of the plant's motors"),
        K("delay", T::kMap, "", "measurement and actuation delays")}},
      {"plant.tool",
       "",
       "the tool's (the FT body's subtree) errors in the plant",
       {K("mass_error_pct", T::kNumber, "%", "mass error"),
        K("inertia_error_pct", T::kNumber, "%", "inertia error"),
        K("com_offset", T::kNumbers, "m", "the centre of mass shifted in its body frame (3)")}},
      {"plant.joint_friction",
       "",
       "joint friction of the plant only",
       {K("coulomb", T::kNumbers, "N·m",
          "dry friction per joint (6, or one number), MuJoCo's frictionloss"),
        K("viscous", T::kNumbers, "N·m·s/rad", "viscous friction per joint (6, or one number)")}},
      {"plant.motor",
       "",
       "the plant's motors (needs `drives.model: dc_motor`)",
       {K("torque_constant_error_pct", T::kNumbers, "%",
          "per joint (6, or one number); k_e follows"),
        K("resistance_error_pct", T::kNumbers, "%", "per joint (6, or one number)")}},
      {"plant.delay",
       "",
       "delays in whole controller samples",
       {K("measurement", T::kInteger, "samples", "the controller sees sample k − n"),
        K("actuation", T::kInteger, "samples", "a command of sample k acts from k + n")}},
  };
}

// The drives and the FT sensor.
std::vector<SectionSpec> Hardware() {
  std::vector<SectionSpec> s;
  s.push_back(
      {"drives",
       "",
       "the joint drives",
       {K("model", T::kString, "", "`ideal` (τ = τ*) or `dc_motor` (PI current loops)"),
        K("motors", T::kString, "", "motor preset: size-3 on joints 1-3, size-1 on 4-6"),
        K("current_bandwidth", T::kNumber, "rad/s", "PI current loop bandwidth"),
        K("current_loop_period", T::kNumber, "s", "PI current loop sample time"),
        K("resistance", T::kNumbers, "Ω", "per joint (6)"),
        K("inductance", T::kNumbers, "H", "per joint (6)"),
        K("torque_constant", T::kNumbers, "N·m/A", "per joint (6)"),
        K("back_emf", T::kNumbers, "V·s/rad", "per joint (6)"),
        K("gear_ratio", T::kNumbers, "", "per joint (6)"),
        K("rotor_inertia", T::kNumbers, "kg·m²", "per joint (6); J_m·N² must match the armature"),
        K("voltage_max", T::kNumbers, "V", "per joint (6)"),
        K("current_max", T::kNumbers, "A", "per joint (6)")}});
  s.push_back(
      {"sensor",
       "",
       "the FT sensor's errors and limits (in the sensor frame)",
       {K("force_bias", T::kNumbers, "N", "constant bias (3)"),
        K("torque_bias", T::kNumbers, "N·m", "constant bias (3)"),
        K("force_noise", T::kNumber, "N", "white Gaussian noise, standard deviation"),
        K("torque_noise", T::kNumber, "N·m", "white Gaussian noise, standard deviation"),
        K("filter_time_constant", T::kNumber, "s", "first-order low-pass"),
        K("sample_time", T::kNumber, "s", "sample-and-hold (0 = every controller sample)"),
        K("seed", T::kInteger, "", "the noise's seed"),
        K("force_range", T::kNumber, "N",
          "per axis: beyond it the run stops (exit 3); 0 = no check"),
        K("torque_range", T::kNumber, "N·m", "per axis: beyond it the run stops; 0 = no check"),
        K("force_drift", T::kNumbers, "N/s", "a bias growing linearly with time (3)"),
        K("torque_drift", T::kNumbers, "N·m/s", "a bias growing linearly with time (3)"),
        K("scale_error_pct", T::kNumber, "%", "gain error of every axis"),
        K("misalignment_deg", T::kNumbers, "deg",
          "rotation vector of the sensing axes against the mounting frame (3, at most 30°)")}});
  return s;
}

std::vector<SectionSpec> Rest() {
  std::vector<SectionSpec> s;
  s.push_back(
      {"model",
       "",
       "the MJCF model and the names in it",
       {K("mjcf", T::kString, "", "the MJCF path, relative to the scenario's folder"),
        K("tcp_site", T::kString, "", "the TCP site"),
        K("ft_site", T::kString, "", "the FT site, on a welded body between flange and tool"),
        K("force_sensor", T::kString, "", "the MJCF `force` sensor on the FT site"),
        K("torque_sensor", T::kString, "", "the MJCF `torque` sensor on the FT site"),
        K("joints", T::kStrings, "", "the 6 hinges base→TCP; empty: found from the chain")}});
  s.push_back({"physics",
               "",
               "the simulation's steps",
               {K("timestep", T::kNumber, "s", "physics step (overrides the MJCF's)"),
                K("controller_period", T::kNumber, "s",
                  "controller sample time Ts, a whole multiple of the timestep; zero-order hold")
                    .Default("2 · timestep"),
                K("max_joint_speed", T::kNumber, "rad/s",
                  "a faster joint stops the run (exit 3); 0 = no check")}});
  s.push_back({"initial",
               "",
               "the initial state",
               {Angles("q", "initial joint positions (6)").Default("required, or `pose`"),
                K("pose", T::kMap, "", "an initial TCP pose instead of q"),
                K("qd", T::kNumbers, "rad/s", "initial joint velocities (6)")}});
  AddPose(&s, "initial.pose");
  s.push_back(
      {"loads[]",
       "",
       "an external wrench on a site's body (`xfrc_applied`), acting at the site",
       {K("name", T::kString, "", "its label").Default("`loadN`"),
        K("force", T::kNumbers, "N", "the force (3)"),
        K("torque", T::kNumbers, "N·m", "the torque (3)"),
        K("frame", T::kString, "", "`world`, `base`, or `tool` (rotating with the site)"),
        K("site", T::kString, "", "where it acts").Default("the TCP site"),
        K("start", T::kNumber, "s", "when it starts"),
        K("relative_to", T::kString, "", "`run` or `touch`: `start` counts from the first touch"),
        K("duration", T::kNumber, "s", "how long it acts (default to the end)"),
        K("rise_time", T::kNumber, "s", "linear ramp up and down; 0 = a step")}});
  for (SectionSpec& h : Hardware()) s.push_back(std::move(h));
  for (SectionSpec& p : Plant()) s.push_back(std::move(p));
  s.push_back(
      {"environment",
       "",
       "contact and friction given to every geom (default: the MJCF's)",
       {K("contact_time_constant", T::kNumber, "s", "solref time constant (≥ 2 physics steps)")
            .Default("the MJCF's"),
        K("friction", T::kNumber, "", "sliding friction coefficient").Default("the MJCF's"),
        K("impratio", T::kNumber, "", "MuJoCo's frictional-to-normal impedance ratio")
            .Default("the MJCF's")}});
  s.push_back({"outputs",
               "",
               "where runs go",
               {K("dir", T::kString, "",
                  "runs without --out go to a new `<timestamp>/` in it, with a `latest` link")
                    .Default("`runs/<name>`"),
                K("log_decimation", T::kInteger, "", "log every Nth controller sample")}});
  s.push_back(
      {"render",
       "",
       "the video",
       {K("camera", T::kMap, "", "an MJCF camera or a preset"),
        K("width", T::kInteger, "px", "frame width"),
        K("height", T::kInteger, "px", "frame height"),
        K("fps", T::kNumber, "1/s", "frames per second of video"),
        K("slow_motion", T::kNumber, "", "video seconds per simulated second"),
        K("multisample", T::kBool, "", "4× MSAA"),
        K("overlays", T::kString, "", "`contact` (arrows at the contact), `tcp`, or `none`"),
        K("force_scale", T::kNumber, "m/N", "force arrows' length; 0 = from the run"),
        K("torque_scale", T::kNumber, "m/(N·m)", "torque arrows' length; 0 = from the run"),
        K("shadows", T::kBool, "", "MuJoCo's shadows (5× slower on llvmpipe)"),
        K("reflections", T::kBool, "", "floor reflections"),
        K("smooth_textures", T::kBool, "", "trilinear mipmapped texture filtering")}});
  s.push_back({"render.camera",
               "",
               "the camera",
               {K("name", T::kString, "", "an MJCF camera"),
                K("preset", T::kString, "",
                  "`side` (auto-framed), `oblique`, `path`, `cell`, `free`, `track`")
                    .Default("`side`; `free` when a placement key is given"),
                K("lookat", T::kNumbers, "m", "a free camera's look-at point (3)"),
                K("distance", T::kNumber, "m", "its distance"),
                K("azimuth", T::kNumber, "deg", "its azimuth"),
                K("elevation", T::kNumber, "deg", "its elevation")}});
  s.push_back({"expect", "", "`METRIC: {min, max}`: checks of the run's metrics", {}, true});
  s.push_back({"expect.*",
               "",
               "a metric's bounds",
               {K("min", T::kNumber, "", "the metric is at least this")
                    .Default("none (give min, max or both)"),
                K("max", T::kNumber, "", "the metric is at most this")
                    .Default("none (give min, max or both)")}});
  return s;
}

}  // namespace

const DocumentSchema& ScenarioSchema() {
  static const DocumentSchema kSchema = [] {
    DocumentSchema d;
    d.name = "scenario";
    d.sections.push_back(
        {"",
         "",
         "a scenario file",
         {K("name", T::kString, "", "names the output folder").Default("the file's stem"),
          K("description", T::kString, "", "free text"), K("model", T::kMap, "", "the MJCF model"),
          K("physics", T::kMap, "", "time steps"), K("duration", T::kNumber, "s", "simulated time"),
          K("initial", T::kMap, "", "the initial state"),
          K("phases", T::kMaps, "", "ordered list; each phase starts where the arm is"),
          K("loads", T::kMaps, "", "external wrenches"),
          K("drives", T::kMap, "", "the joint drives"), K("sensor", T::kMap, "", "the FT sensor"),
          K("plant", T::kMap, "", "an imperfect plant"),
          K("fixture", T::kString, "",
            "a weld equality of the MJCF engaged from the start (the tool seated in a fixture)"),
          K("environment", T::kMap, "", "contact and friction"),
          K("outputs", T::kMap, "", "where runs go"), K("render", T::kMap, "", "the video"),
          K("expect", T::kMap, "", "checks of the metrics")}});
    for (SectionSpec& s : Rest()) d.sections.push_back(std::move(s));
    for (SectionSpec& s : Phases()) d.sections.push_back(std::move(s));
    return d;
  }();
  return kSchema;
}

}  // namespace ftlab
