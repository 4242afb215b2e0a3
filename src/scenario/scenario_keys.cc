// The declared keys of a scenario file: every section the scenario readers read, with type, unit
// and meaning. Defaults and ranges are the readers' own (captured by the reference generator).
#include "scenario/scenario_keys.h"

#include "control/builtin_laws.h"
#include "ops/phase_kind.h"
#include "ops/registry.h"
#include "ops/targets.h"

namespace ftlab {
namespace {

using T = KeyType;

KeySpec K(std::string name, T type, std::string unit, std::string meaning) {
  return DeclareKey(std::move(name), type, std::move(unit), std::move(meaning));
}
KeySpec Angles(std::string name, std::string meaning) {
  return AnglesKey(std::move(name), std::move(meaning));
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

// A users' law's keys inside a phase.
std::vector<SectionSpec> LawSections() {
  return {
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
          "one call of the law may take this long before the watchdog stops the run")}},
      {"phases[].law.params", "", "the law's parameters, as the law declares them", {}, true},
  };
}

// A phase and its keys per kind, then the maps inside a phase: each kind's and each part's
// (ops/registry.h) own sections, and the users' law's. A section two kinds share (a pose
// target, the joint regulators' gains) is declared once, by the first.
std::vector<SectionSpec> Phases() {
  std::vector<SectionSpec> s;
  s.push_back({"phases[]", "", "one phase: a task with its control law", PhaseCommonKeys()});
  for (const ops::PhaseKind* kind : ops::PhaseKinds()) {
    std::vector<KeySpec> keys = PhaseCommonKeys();
    for (KeySpec& k : kind->Keys()) keys.push_back(std::move(k));
    s.push_back({"phases[]", kind->Name(), kind->Meaning(), std::move(keys)});
  }
  auto add = [&](SectionSpec x) {
    x.path = "phases[]." + x.path;
    for (const SectionSpec& y : s) {
      if (y.path == x.path && y.variant == x.variant) return;
    }
    s.push_back(std::move(x));
  };
  for (const ops::PhaseKind* kind : ops::PhaseKinds()) {
    for (SectionSpec& x : kind->Sections()) add(std::move(x));
  }
  for (SectionSpec& x : LawSections()) s.push_back(std::move(x));
  for (const ops::RegisteredPart& part : ops::ForceParts()) {
    for (SectionSpec& x : part.part->Sections()) add(std::move(x));
  }
  return s;
}

std::vector<SectionSpec> Plant() {
  return {
      {"plant",
       "",
       "the simulated robot differs from the controller's model (present, even `{}`: the "
       "controller computes its dynamics on its own copy of the nominal model)",
       {K("preset", T::kString, "",
          "`none`, or `ur5e_ft300s`: the published levels (UR5e-class joint friction, Coulomb "
          "[12, 12, 10, 7, 7, 7] N·m and viscous [15, 15, 12, 9, 9, 9] N·m·s/rad; the FT 300-S's "
          "noise, 0.1 N and 0.005 N·m; one sample of measurement delay; the payload 5% heavier "
          "than the model), each taken where the scenario does not set the key"),
        K("tool", T::kMap, "", "the payload beyond the sensor"),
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
          "rotation vector of the sensing axes against the mounting frame (3, at most 30°)"),
        K("inertia_compensation", T::kBool, "",
          "the feedback subtracts the tool's inertial wrench (the model's mass, centre of mass "
          "and inertia below the sensor, from the change of the TCP's twist) beside its weight; "
          "`F_tool_inertia*` logs it either way")}});
  return s;
}

// The model, the simulation's steps, the initial state and the loads.
std::vector<SectionSpec> Setup() {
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
  AddPoseSections(&s, "initial.pose");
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
  return s;
}

// Contact and friction given to every geom.
std::vector<SectionSpec> Environment() {
  std::vector<SectionSpec> s;
  s.push_back(
      {"environment",
       "",
       "contact and friction given to every geom (default: the MJCF's)",
       {K("friction_model", T::kString, "",
          "`coulomb`: the contact sticks below μF_n and slides at μF_n (it sets `impratio` 0.01, "
          "`noslip_iterations` 10, `condim` 3 and `contact_solimp` [0.5, 0.99, 0.002] where the "
          "scenario does not set them; docs/notes/coulomb-friction.md); `mjcf`: the model's own "
          "contact")
            .Default("mjcf"),
        K("contact_time_constant", T::kNumber, "s", "solref time constant (≥ 2 physics steps)")
            .Default("the MJCF's"),
        K("contact_solimp", T::kNumbers, "",
          "MuJoCo's solimp [d0, d_width, width (m)] of every geom: the contact's impedance at "
          "zero penetration and from `width` on; [0.5, 0.99, 0.002] with noslip and condim 3 "
          "keeps a sliding contact closed through stick and slip (docs/notes/coulomb-friction.md)")
            .Default("the MJCF's"),
        K("friction", T::kNumber, "", "sliding friction coefficient").Default("the MJCF's"),
        K("impratio", T::kNumber, "", "MuJoCo's frictional-to-normal impedance ratio")
            .Default("the MJCF's"),
        K("condim", T::kInteger, "",
          "contact dimensions of every geom: 3 (sliding friction), 4 (and torsional), 6 (and "
          "rolling); MuJoCo 2.2.2's noslip makes only condim 3 contacts Coulomb")
            .Default("the MJCF's"),
        K("noslip_iterations", T::kInteger, "",
          "MuJoCo's noslip post-solve: with a small impratio (0.01) it makes the friction of a "
          "contact without normal-tangential inertia coupling Coulomb (no creep below μF_n, "
          "sliding at μF_n); an arm's contact has such coupling (docs/notes/coulomb-friction.md)")
            .Default("the MJCF's")}});
  return s;
}

// Where runs go, the video and the checks of the metrics.
std::vector<SectionSpec> Outputs() {
  std::vector<SectionSpec> s;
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

// Every section outside the phases, in the reference's order.
std::vector<SectionSpec> Rest() {
  std::vector<SectionSpec> s;
  for (auto part : {Setup, Hardware, Plant, Environment, Outputs}) {
    for (SectionSpec& x : part()) s.push_back(std::move(x));
  }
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
