#include "scenario/scenario.h"

#include "io/input_file.h"
#include "scenario/scenario_keys.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "metrics/metric_names.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

// Reads `key` (rad) or `key_deg` (deg), not both. Returns nullopt if neither is given and
// `def` is nullopt and !required.
std::optional<Vec6> ReadAngles6(MapReader& r, const std::string& key, std::optional<Vec6> def,
                                bool required) {
  const std::string deg_key = key + "_deg";
  if (r.Has(key) && r.Has(deg_key)) r.Fail(deg_key, "give either '" + key + "' (rad) or '" +
                                                        deg_key + "' (deg), not both");
  if (r.Has(deg_key)) return Vec6(r.Vector(deg_key, 6, std::nullopt, Range::Any()) * kDeg);
  if (!r.Has(key) && !def && !required) return std::nullopt;
  return Vec6(r.Vector(key, 6, def ? std::optional<Eigen::VectorXd>(*def) : std::nullopt,
                       Range::Any()));
}

Vec3 ReadVec3(MapReader& r, const std::string& key, const Vec3& def) {
  return Vec3(r.Vector(key, 3, Eigen::VectorXd(def), Range::Any()));
}

// {form, values, degrees, extrinsic} -> rotation; *form_out gets the parsed form. The caller
// calls o.Done() (it may read more keys from the same map first).
Mat3 ReadOrientation(MapReader& o, OrientationForm* form_out) {
  const std::string form_name = o.String("form", std::nullopt);
  const bool extrinsic = o.Bool("extrinsic", false);
  const bool degrees = o.Bool("degrees", false);
  OrientationForm form;
  try {
    form = OrientationForm::Parse(form_name, extrinsic);
  } catch (const OrientationError& e) {
    o.Fail("form", e.what());
  }
  const Eigen::VectorXd v = o.Vector("values", form.value_count(), std::nullopt, Range::Any());
  // An angle beyond a whole turn in radians is almost surely degrees given without `degrees: true`.
  if (form.has_angles() && !degrees) {
    const int n = form.kind == OrientationForm::Kind::kAxisAngle ? 1 : static_cast<int>(v.size());
    for (int i = 0; i < n; ++i) {
      if (std::abs(v[i]) > 2 * M_PI) {
        std::ostringstream msg;
        msg << "angle " << v[i] << " rad is more than a whole turn (2 pi = 6.283 rad); angles "
            << "are radians unless the orientation says degrees: true";
        o.Fail("values", msg.str());
      }
    }
  }
  Mat3 R;
  try {
    R = FormToMatrix(form, std::vector<double>(v.data(), v.data() + v.size()), degrees);
  } catch (const OrientationError& e) {
    o.Fail("values", e.what());
  }
  if (form_out) *form_out = form;
  return R;
}

// pose: {position: [x, y, z], orientation: {form, values, degrees, extrinsic}, ik: {...},
//        seed / seed_deg}
PoseSpec ReadPose(MapReader& r) {
  PoseSpec p;
  p.where = r.Here();
  p.position = ReadVec3(r, "position", Vec3::Zero());
  if (!r.Has("position")) r.Fail("position", "missing; expected a list of 3 numbers (m)");
  {
    MapReader o = r.Map("orientation");
    OrientationForm form;
    p.R = ReadOrientation(o, &form);
    p.form = form.name();
    p.ik.form = DefaultIkResidualForm(form);
    o.Done();
  }
  {
    MapReader k = r.Map("ik", true);
    const std::string residual =
        k.String("residual", IkResidualFormName(p.ik.form), {"oa", "axis-angle", "rpy", "rotvec"});
    p.ik.form = ParseIkResidualForm(residual);
    p.ik.derivatives = ParseIkDerivatives(
        k.String("mode", "analytic", {"analytic", "jacobian-free"}));
    p.ik.position_tolerance_m = k.Number("position_tolerance", 1e-6, Range::Positive());
    p.ik.orientation_tolerance_rad = k.Number("orientation_tolerance", 1e-6, Range::Positive());
    p.ik.max_restarts = k.Integer("max_restarts", 200, Range::Count(0, 1e6));
    p.ik.time_budget_s = k.Number("time_budget_s", 2.0, Range{0.0, 3600.0, true});
    k.Done();
  }
  p.seed = ReadAngles6(r, "seed", std::nullopt, false);
  r.Done({"seed", "seed_deg"});
  return p;
}

PositionGains ReadPositionGains(MapReader& r) {
  PositionGains g;
  MapReader m = r.Map("gains", true);
  g.bandwidth = m.Number("bandwidth", g.bandwidth, Range::Positive());
  g.derivative_filter = m.Number("derivative_filter", g.derivative_filter, Range::NonNegative());
  g.inertia_compensation = m.Bool("inertia_compensation", g.inertia_compensation);
  m.Done();
  return g;
}

MovePhase ReadMove(MapReader& r) {
  MovePhase p;
  p.path = r.String("path", "cartesian", {"cartesian", "joint"}) == "joint" ? MovePhase::Path::kJoint
                                                                             : MovePhase::Path::kCartesian;
  p.profile = Profile::ParseKind(r.String("profile", "quintic", {"quintic", "trapezoidal"}));
  p.target_q = ReadAngles6(r, "target_q", std::nullopt, false);
  if (r.Has("target_pose")) {
    if (p.target_q) r.Fail("target_pose", "give either a joint target or a pose target, not both");
    MapReader pose = r.Map("target_pose");
    p.target_pose = ReadPose(pose);
  } else if (!p.target_q) {
    r.Fail("target_pose", "missing; a move needs target_pose or target_q / target_q_deg");
  }
  p.approach_distance = r.Number("approach_distance", 0.0, Range::Closed(0.0, 1.0));
  if (p.approach_distance > 0 && !p.target_pose) {
    r.Fail("approach_distance", "needs a target_pose (the approach axis is the pose's a axis)");
  }
  {
    MapReader l = r.Map("limits", true);
    MoveLimits& m = p.limits;
    m.linear_velocity = l.Number("linear_velocity", m.linear_velocity, Range::Positive());
    m.linear_acceleration = l.Number("linear_acceleration", m.linear_acceleration, Range::Positive());
    m.angular_velocity = l.Number("angular_velocity", m.angular_velocity, Range::Positive());
    m.angular_acceleration = l.Number("angular_acceleration", m.angular_acceleration, Range::Positive());
    m.joint_velocity = l.Vector("joint_velocity", 6, Eigen::VectorXd(m.joint_velocity), Range::Positive());
    m.joint_acceleration =
        l.Vector("joint_acceleration", 6, Eigen::VectorXd(m.joint_acceleration), Range::Positive());
    l.Done();
  }
  p.gains = ReadPositionGains(r);
  return p;
}

// direction: [x, y, z] (normalised), an axis of an orientation: {form, values, degrees,
// extrinsic, axis: n | o | a}, or a direction on a cone: {form: cone, normal, reference,
// inclination, azimuth} (degrees).
Vec3 ReadDirection(MapReader& r, const std::string& key, const Vec3& def) {
  if (r.IsMap(key)) {
    MapReader m = r.Map(key);
    const std::string form = m.String("form", std::nullopt);
    if (form == "cone") {
      m.SetVariant("cone");
      const Vec3 n(m.Vector("normal", 3, std::nullopt, Range::Any()));
      const Vec3 ref(m.Vector("reference", 3, std::nullopt, Range::Any()));
      const double incl = m.Number("inclination", std::nullopt, Range::Closed(0, 180));
      const double azim = m.Number("azimuth", 0.0, Range::Closed(-3600, 3600));
      Vec3 d;
      try {
        d = ConeDirection(n, ref, incl * M_PI / 180.0, azim * M_PI / 180.0);
      } catch (const OrientationError& e) {
        m.Fail(n.norm() > 1e-12 ? "reference" : "normal", e.what());
      }
      m.Done();
      return d;
    }
    try {
      OrientationForm::Parse(form, false);
    } catch (const OrientationError& e) {
      m.Fail("form", std::string(e.what()) + "; a direction also takes form: cone");
    }
    const Mat3 R = ReadOrientation(m, nullptr);
    const std::string axis = m.String("axis", "a", {"n", "o", "a"});
    m.Done();
    return R.col(axis == "n" ? 0 : axis == "o" ? 1 : 2);
  }
  const Vec3 d(r.Vector(key, 3, Eigen::VectorXd(def), Range::Any()));
  if (d.norm() < 1e-9) r.Fail(key, "expected a non-zero direction vector");
  return d.normalized();
}

SetpointSpec ReadSetpoint(MapReader& r, const std::string& key) {
  SetpointSpec sp;
  MapReader m = r.Map(key, true);
  sp.magnitude = m.Number("magnitude", 0.0, Range::NonNegative());
  sp.initial = m.Number("initial", 0.0, Range::NonNegative());
  sp.direction = ReadDirection(m, "direction", Vec3::UnitX());
  const std::string frame = m.String("frame", "base", {"base", "tool", "world"});
  sp.frame = frame == "tool"    ? SetpointSpec::Frame::kTool
             : frame == "world" ? SetpointSpec::Frame::kWorld
                                : SetpointSpec::Frame::kBase;
  sp.ramp_time = m.Number("ramp_time", 0.0, Range::NonNegative());
  m.Done();
  return sp;
}

PidGains ReadPid(MapReader& r, const std::string& key, const PidGains& def, double ts) {
  MapReader m = r.Map(key, true);
  PidGains g = def;
  g.kp = m.Number("kp", def.kp, Range::NonNegative());
  g.ki = m.Number("ki", def.ki, Range::NonNegative());
  g.kd = m.Number("kd", def.kd, Range::NonNegative());
  g.tf = m.Number("tf", def.tf, Range::NonNegative());
  g.ts = ts;
  m.Done();
  return g;
}

// motion: {path: [{line: [dx, dy, dz]} | {arc: {center: [..], angle: deg}}, ...], speed,
// acceleration, start_after, orientation: hold | turn}. The path lies in the plane normal to the
// force direction (both in the force's frame).
MotionSpec ReadMotion(MapReader& r, const SetpointSpec& force) {
  MapReader m = r.Map("motion");
  MotionSpec mo;
  if (!(force.magnitude > 0)) r.Fail("motion", "needs a force setpoint (the motion is normal to it)");
  const Vec3 n = force.direction;
  std::vector<MapReader> segs = m.MapList("path", true);
  if (segs.empty()) m.Fail("path", "expected at least one segment ({line: [dx, dy, dz]} or {arc: ...})");
  for (size_t i = 0; i < segs.size(); ++i) {
    MapReader& s = segs[i];
    PathSegment seg;
    if (s.Has("line") == s.Has("arc")) {
      s.Fail(s.Has("line") ? "arc" : "line", "expected exactly one of line: [dx, dy, dz] or arc: {center, angle}");
    }
    if (s.Has("line")) {
      seg.kind = PathSegment::Kind::kLine;
      seg.offset = Vec3(s.Vector("line", 3, std::nullopt, Range::Closed(-5, 5)));
      if (seg.offset.norm() < 1e-9) s.Fail("line", "expected a non-zero offset (m)");
      if (std::abs(seg.offset.dot(n)) > 1e-6) {
        s.Fail("line", "has a component of " + std::to_string(seg.offset.dot(n)) +
                           " m along the force direction; a path lies in the plane normal to it");
      }
    } else {
      MapReader a = s.Map("arc");
      seg.kind = PathSegment::Kind::kArc;
      seg.center = Vec3(a.Vector("center", 3, std::nullopt, Range::Closed(-5, 5)));
      if (seg.center.norm() < 1e-9) a.Fail("center", "expected a non-zero offset of the centre (m)");
      if (std::abs(seg.center.dot(n)) > 1e-6) {
        a.Fail("center", "is off the plane normal to the force direction by " +
                             std::to_string(seg.center.dot(n)) + " m");
      }
      // Right-handed about the surface's outward normal (-force direction): counter-clockwise
      // seen from outside the surface.
      seg.angle = a.Number("angle", std::nullopt, Range::Closed(-3600, 3600)) * M_PI / 180.0;
      if (seg.angle == 0) a.Fail("angle", "expected a non-zero angle (deg)");
      a.Done();
    }
    s.Done();
    mo.path.push_back(seg);
  }
  mo.speed = m.Number("speed", mo.speed, Range{0.0, 1.0, true});
  mo.acceleration = m.Number("acceleration", mo.acceleration, Range{0.0, 100.0, true});
  mo.start_after = m.Number("start_after", mo.start_after, Range::Closed(0, 1e4));
  mo.turn_with_path = m.String("orientation", "hold", {"hold", "turn"}) == "turn";
  mo.sensed_surface = m.String("surface", "plane", {"plane", "sensed"}) == "sensed";
  mo.normal.time_constant =
      m.Number("normal_time_constant", mo.normal.time_constant, Range{0.0, 10.0, true});
  if (mo.sensed_surface && (mo.path.size() != 1 || mo.path[0].kind != PathSegment::Kind::kLine)) {
    m.Fail("path", "with surface: sensed expected one line segment (it is followed in the plane of "
                   "its direction and the touch's normal)");
  }
  const double length = PathProgram(Vec3::Zero(), -n, mo.path, mo.speed, mo.acceleration).length();
  std::vector<MapReader> steps = m.MapList("force_program", false);
  for (MapReader& st : steps) {
    MotionSpec::ForceStep fs;
    fs.at = st.Number("at", std::nullopt, Range::Closed(0, 1e3));
    if (fs.at > length + 1e-9) {
      st.Fail("at", "is beyond the path's length " + FormatNumber(length) + " m (expected 0 .. length)");
    }
    if (!mo.force_program.empty() && !(fs.at > mo.force_program.back().at)) {
      st.Fail("at", "expected an arclength beyond the previous step's " +
                        FormatNumber(mo.force_program.back().at) + " m (steps in increasing order)");
    }
    fs.magnitude = st.Number("magnitude", std::nullopt, Range{0.0, 1e4, true});
    fs.ramp_time = st.Number("ramp_time", force.ramp_time, Range::NonNegative());
    st.Done();
    mo.force_program.push_back(fs);
  }
  m.Done();
  return mo;
}

// lift_off: {after, ramp_time, speed, distance}: a force phase leaves the surface at its end.
LiftOffSpec ReadLiftOff(MapReader& r, const ForceTorquePhase& p) {
  MapReader m = r.Map("lift_off");
  LiftOffSpec lo;
  if (!(p.force.magnitude > 0)) r.Fail("lift_off", "needs a force setpoint (it retracts against it)");
  if (p.screw) r.Fail("lift_off", "cannot follow screw: (the fixture's weld holds the tool)");
  lo.after = m.Number("after", lo.after, Range::Closed(0, 1e4));
  lo.ramp_time = m.Number("ramp_time", lo.ramp_time, Range::Closed(0, 100));
  lo.speed = m.Number("speed", lo.speed, Range{0.0, 1.0, true});
  lo.distance = m.Number("distance", lo.distance, Range{0.0, 1.0, true});
  m.Done();
  return lo;
}

// screw: {angle: deg, joint: the counted hinge}: a torque phase without motion.
ScrewSpec ReadScrew(MapReader& r, const ForceTorquePhase& p) {
  MapReader sc = r.Map("screw");
  ScrewSpec screw;
  if (!(p.torque.magnitude > 0)) r.Fail("screw", "needs a torque setpoint (it turns about it)");
  screw.angle = sc.Number("angle", 360.0, Range{0.0, 3600.0, true}) * M_PI / 180.0;
  screw.joint = sc.String("joint", std::nullopt);
  sc.Done();
  if (p.motion) r.Fail("screw", "cannot be combined with motion:");
  return screw;
}

ForceTorquePhase ReadForceTorque(MapReader& r, double ts) {
  ForceTorquePhase p;
  p.force = ReadSetpoint(r, "force");
  p.torque = ReadSetpoint(r, "torque");
  p.computed_feedback = r.String("feedback", "sensor", {"sensor", "computed"}) == "computed";
  {
    MapReader g = r.Map("gains", true);
    const FtLawParams def;  // the defaults live in the law's parameter struct, once
    FtLawParams& law = p.law;
    law.gains.force = ReadPid(g, "force", def.gains.force, ts);
    law.gains.torque = ReadPid(g, "torque", def.gains.torque, ts);
    law.gains.feedforward = g.Bool("feedforward", def.gains.feedforward);
    law.gains.reference_time_constant = g.Number(
        "reference_time_constant", def.gains.reference_time_constant, Range::NonNegative());
    law.gains.response_time_constant = g.Number(
        "response_time_constant", def.gains.response_time_constant, Range::NonNegative());
    law.translational_damping =
        g.Number("translational_damping", def.translational_damping, Range::NonNegative());
    law.rotational_damping =
        g.Number("rotational_damping", def.rotational_damping, Range::NonNegative());
    law.orientation_stiffness =
        g.Number("orientation_stiffness", def.orientation_stiffness, Range::NonNegative());
    law.approach_stiffness =
        g.Number("approach_stiffness", def.approach_stiffness, Range::NonNegative());
    law.approach_joint_stiffness = g.Number("approach_joint_stiffness", def.approach_joint_stiffness,
                                            Range::NonNegative());
    law.path_stiffness = g.Number("path_stiffness", def.path_stiffness, Range::NonNegative());
    law.path_integral = g.Number("path_integral", def.path_integral, Range::NonNegative());
    law.inertial_decoupling = g.Bool("inertial_decoupling", def.inertial_decoupling);
    g.Done();
  }
  if (r.Has("motion")) p.motion = ReadMotion(r, p.force);
  if (r.Has("screw")) p.screw = ReadScrew(r, p);
  if (r.Has("lift_off")) p.lift_off = ReadLiftOff(r, p);
  if (r.Has("approach")) {
    MapReader a = r.Map("approach");
    p.approach = true;
    p.approach_speed = a.Number("speed", p.approach_speed, Range::Positive());
    p.touch_threshold = a.Number("touch_threshold", p.touch_threshold, Range::Positive());
    p.tare = a.Bool("tare", false);
    p.regulate_after_touch = a.Has("regulate_after")
                                 ? a.Number("regulate_after", std::nullopt, Range::NonNegative())
                                 : -1.0;  // resolved with the reference time constant
    a.Done();
    if (p.force.magnitude <= 0) r.Fail("approach", "needs a force setpoint (it moves along it)");
  }
  return p;
}

// law: {name, library, params: {...}}: a users' law from a library, for the phase's task, with
// every declared parameter read as a number in its range.
thread_local bool t_for_replay = false;  // LoadScenarioForReplay: laws are not loaded

void ReadUserLaw(MapReader& l, const std::string& scenario_dir, Phase* ph) {
  ph->law = l.String("name", std::nullopt);
  if (t_for_replay) {
    // A replay needs no law: its library may be gone (the run's states are in the CSV).
    for (const char* k : {"library", "params", "update_timeout_s"}) {
      if (l.Has(k)) l.Raw(k);
    }
    l.Done();
    return;
  }
  std::string error;
  UserLaw law;
  if (!l.Has("library")) {
    // A law registered by the program embedding ftlab (a Python law).
    law = FindHostLaw(ph->law, &error);
    if (!law.factory) l.Fail("name", error);
  } else {
    const std::string library = l.String("library", std::nullopt);
    // A path in the file resolves against the file's folder; one from --set against the
    // working directory, as every command-line path.
    const bool from_command_line = l.context().overrides.count(l.KeyPath("library")) > 0 ||
                                   l.context().overrides.count(l.path()) > 0;
    const std::string path = FindLawLibrary(library, from_command_line ? "." : scenario_dir);
    if (path.empty()) {
      l.Fail("library", "law library '" + library + "' not found (a path, absolute or relative "
                        "to the scenario's folder, or a name looked up as lib<name>.so in "
                        "$FTLAB_LAW_PATH and in laws/ beside the ftlab executable)");
    }
    law = LoadUserLaw(path, ph->law, &error);
    if (!law.factory) {
      l.Fail(error.find("has no law") != std::string::npos ? "name" : "library", error);
    }
    // One call of the law (make, reset, update) may take this long before the watchdog stops
    // the run; generous: the controller period is a millisecond.
    ph->law_timeout_s = l.Number("update_timeout_s", 5.0, Range{0.0, 3600.0, true});
  }
  const auto& tasks = law.factory->tasks;
  if (std::find(tasks.begin(), tasks.end(), ph->controller) == tasks.end()) {
    std::string served;
    for (const std::string& t : tasks) served += (served.empty() ? "" : ", ") + t;
    l.Fail("name", "law '" + ph->law + "' serves " + served + ", not a '" + ph->controller +
                       "' phase");
  }
  MapReader p = l.Map("params", true);
  for (const LawParam& lp : law.factory->params) {
    ph->law_params[lp.name] = p.Number(lp.name, lp.def, Range::Closed(lp.min, lp.max));
  }
  p.Done();
  l.Done();
  ph->user_law = std::make_shared<const UserLaw>(std::move(law));
}

FtSensorSpec ReadSensor(MapReader& m) {
  FtSensorSpec s;
  s.force_bias = ReadVec3(m, "force_bias", s.force_bias);
  s.torque_bias = ReadVec3(m, "torque_bias", s.torque_bias);
  s.force_noise = m.Number("force_noise", 0.0, Range::NonNegative());
  s.torque_noise = m.Number("torque_noise", 0.0, Range::NonNegative());
  s.filter_time_constant = m.Number("filter_time_constant", 0.0, Range::NonNegative());
  s.sample_time = m.Number("sample_time", 0.0, Range::NonNegative());
  s.seed = static_cast<uint64_t>(m.Integer("seed", 1, Range::Count(0, 2e9)));
  s.force_range = m.Number("force_range", 500.0, Range::NonNegative());
  s.torque_range = m.Number("torque_range", 50.0, Range::NonNegative());
  s.force_drift = ReadVec3(m, "force_drift", s.force_drift);
  s.torque_drift = ReadVec3(m, "torque_drift", s.torque_drift);
  s.scale_error_pct = m.Number("scale_error_pct", 0.0, Range::Closed(-50, 50));
  const Vec3 mis_deg = ReadVec3(m, "misalignment_deg", Vec3::Zero());
  if (mis_deg.norm() > 30) m.Fail("misalignment_deg", "expected a rotation of at most 30 deg");
  s.misalignment = mis_deg * (M_PI / 180.0);
  m.Done();
  return s;
}

// plant: how the simulated robot differs from the controller's model (see PlantSpec).
PlantSpec ReadPlant(MapReader& top) {
  PlantSpec p;
  p.separate_model = top.Has("plant");
  MapReader r = top.Map("plant", true);
  // A per-joint list of 6, or one number for all six.
  auto six = [&](MapReader& m, const std::string& key, const Range& range) {
    if (m.Has(key) && !m.IsMap(key)) {
      const YAML::Node v = m.Raw(key);
      if (v.IsScalar()) {
        double x = 0;
        try {
          x = v.as<double>();
        } catch (const YAML::Exception&) {
          m.FailAt(key, v, "expected a number or a list of 6 numbers, got '" + v.Scalar() + "'");
        }
        if (!std::isfinite(x) || !range.Contains(x)) {
          m.FailAt(key, v, "expected " + range.Describe() + ", got " + v.Scalar());
        }
        return Vec6(Vec6::Constant(x));
      }
    }
    return Vec6(m.Vector(key, 6, Eigen::VectorXd(Vec6::Zero()), range));
  };
  {
    MapReader t = r.Map("tool", true);
    p.tool_mass_error_pct = t.Number("mass_error_pct", 0.0, Range{-90, 1000});
    p.tool_inertia_error_pct = t.Number("inertia_error_pct", 0.0, Range{-90, 1000});
    p.tool_com_offset = ReadVec3(t, "com_offset", Vec3::Zero());
    if (p.tool_com_offset.norm() > 0.5) t.Fail("com_offset", "expected an offset of at most 0.5 m");
    t.Done();
  }
  p.link_mass_error_pct = six(r, "link_mass_error_pct", Range{-90, 1000});
  {
    MapReader f = r.Map("joint_friction", true);
    p.coulomb_friction = six(f, "coulomb", Range{0, 1000});
    p.viscous_friction = six(f, "viscous", Range{0, 1000});
    f.Done();
  }
  {
    MapReader m = r.Map("motor", true);
    p.torque_constant_error_pct = six(m, "torque_constant_error_pct", Range{-90, 1000});
    p.resistance_error_pct = six(m, "resistance_error_pct", Range{-90, 1000});
    m.Done();
  }
  {
    MapReader d = r.Map("delay", true);
    p.measurement_delay = d.Integer("measurement", 0, Range::Count(0, 100));
    p.actuation_delay = d.Integer("actuation", 0, Range::Count(0, 100));
    d.Done();
  }
  r.Done();
  return p;
}

DriveSpec ReadDrives(MapReader& d) {
  DriveSpec spec;
  spec.dc_motor = d.String("model", "ideal", {"ideal", "dc_motor"}) == "dc_motor";
  spec.current_bandwidth = d.Number("current_bandwidth", spec.current_bandwidth, Range::Positive());
  spec.current_loop_period =
      d.Number("current_loop_period", spec.current_loop_period, Range{0.0, 0.01, true});
  d.String("motors", "ur5e", {"ur5e"});
  for (int i = 0; i < 6; ++i) spec.motors[i] = i < 3 ? Ur5eSize3Motor() : Ur5eSize1Motor();
  // Per-joint overrides of the preset, each a list of 6.
  struct Field {
    const char* key;
    double MotorParams::*member;
  };
  const Field fields[] = {{"resistance", &MotorParams::resistance},
                          {"inductance", &MotorParams::inductance},
                          {"torque_constant", &MotorParams::torque_constant},
                          {"back_emf", &MotorParams::back_emf},
                          {"gear_ratio", &MotorParams::gear_ratio},
                          {"rotor_inertia", &MotorParams::rotor_inertia},
                          {"voltage_max", &MotorParams::voltage_max},
                          {"current_max", &MotorParams::current_max}};
  for (const Field& f : fields) {
    Eigen::VectorXd preset(6);
    for (int i = 0; i < 6; ++i) preset[i] = spec.motors[i].*f.member;
    const Eigen::VectorXd v = d.Vector(f.key, 6, preset, Range::Positive());
    for (int i = 0; i < 6; ++i) spec.motors[i].*f.member = v[i];
  }
  d.Done();
  return spec;
}

JointPdPhase ReadJointPd(MapReader& r) {
  JointPdPhase p;
  p.target_q = ReadAngles6(r, "target_q", std::nullopt, false);
  if (r.Has("target_pose")) {
    if (p.target_q) r.Fail("target_pose", "give either a joint target or a pose target, not both");
    MapReader pose = r.Map("target_pose");
    p.target_pose = ReadPose(pose);
  }
  p.gains.kp = r.Vector("kp", 6, Eigen::VectorXd(p.gains.kp), Range::NonNegative());
  p.gains.kd = r.Vector("kd", 6, Eigen::VectorXd(p.gains.kd), Range::NonNegative());
  p.gains.bias_compensation = r.Bool("bias_compensation", p.gains.bias_compensation);
  return p;
}

// yaml-cpp parses recursively: refuse sizes and nesting no scenario needs before it sees them.
void CheckYamlShape(const std::string& path, const std::string& text) {
  constexpr size_t kMaxBytes = 1 << 20;
  constexpr int kMaxFlowDepth = 64;
  constexpr size_t kMaxIndent = 256;
  if (text.size() > kMaxBytes) {
    throw ScenarioError(path + ": " + std::to_string(text.size()) +
                        " bytes; expected a scenario of at most 1 MiB");
  }
  if (const size_t bad = FirstInvalidUtf8(text); bad != std::string::npos) {
    const size_t line_no = 1 + std::count(text.begin(), text.begin() + bad, '\n');
    const size_t line_start = text.rfind('\n', bad == 0 ? 0 : bad - 1);
    const size_t col = bad - (line_start == std::string::npos || bad == 0 ? 0 : line_start + 1) + 1;
    char byte[8];
    std::snprintf(byte, sizeof(byte), "0x%02X", static_cast<unsigned char>(text[bad]));
    throw ScenarioError(path + ":" + std::to_string(line_no) + ":" + std::to_string(col) +
                        ": not UTF-8 text (byte " + byte + "); a scenario is UTF-8");
  }
  int depth = 0, line = 1;
  size_t col = 0;
  bool in_quote = false, leading = true;
  char quote = 0;
  for (char c : text) {
    if (c == '\n') {
      ++line, col = 0, leading = true, in_quote = false;
      continue;
    }
    ++col;
    if (leading && c == ' ') {
      if (col > kMaxIndent) {
        throw ScenarioError(path + ":" + std::to_string(line) + ": indentation deeper than " +
                            std::to_string(kMaxIndent) + " columns");
      }
      continue;
    }
    leading = false;
    if (in_quote) {
      if (c == quote) in_quote = false;
      continue;
    }
    if (c == '"' || c == '\'') {
      in_quote = true, quote = c;
    } else if (c == '#') {
      in_quote = true, quote = '\n';  // a comment runs to the end of the line
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxFlowDepth) {
        throw ScenarioError(path + ":" + std::to_string(line) + ":" + std::to_string(col) +
                            ": nesting deeper than " + std::to_string(kMaxFlowDepth) + " levels");
      }
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
}

}  // namespace

bool PlantSpec::Perturbs() const {
  return tool_mass_error_pct != 0 || tool_inertia_error_pct != 0 || !tool_com_offset.isZero(0) ||
         !link_mass_error_pct.isZero(0) || !coulomb_friction.isZero(0) ||
         !viscous_friction.isZero(0) || !torque_constant_error_pct.isZero(0) ||
         !resistance_error_pct.isZero(0) || measurement_delay > 0 || actuation_delay > 0;
}

double LoadEvent::Shape(double t) const {
  if (t < start || t >= start + duration) return 0.0;
  if (rise_time <= 0.0) return 1.0;
  const double up = (t - start) / rise_time;
  const double down = (start + duration - t) / rise_time;
  return std::clamp(std::min(up, down), 0.0, 1.0);
}

YAML::Node LoadYamlFile(const std::string& path, const std::string& what) {
  std::string s;
  try {
    s = ReadInputFile(path, kMiB, what);
  } catch (const IoError& e) {
    throw ScenarioError(e.what());  // (a scenario's errors are ScenarioErrors, as before)
  }
  if (s.find('\0') != std::string::npos) {
    throw ScenarioError(path + ": not a text file (contains NUL bytes)");
  }
  CheckYamlShape(path, s);
  try {
    return YAML::Load(s);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ": cannot parse YAML: " + e.msg);
  }
}

namespace {

// Entry k of `phases:` (`last`: the final one), starting at *t_phase (advanced by its
// duration); `resolved` is the whole resolved scenario.
Phase ReadPhase(MapReader& r, size_t k, bool last, const std::string& path, const Scenario& s,
                double* t_phase, YAML::Node& resolved) {
  Phase ph;
  ph.name = r.String("name", "phase" + std::to_string(k));
  ph.controller =
      r.String("controller", std::nullopt, {"joint_pd", "move", "hold", "force_torque"});
  r.SetVariant(ph.controller);  // the task's keys
  // The control law of the task: its built-in law (control/laws.h), or a users' law from a
  // library with typed parameters (control/law_registry.h).
  const std::string& law = BuiltInLawFor(ph.controller);
  if (r.IsMap("law")) {
    MapReader l = r.Map("law");
    ReadUserLaw(l, fs::path(path).parent_path().string(), &ph);
    // The resolved copy names the library that was loaded, absolutely (as the model).
    if (ph.user_law && !ph.user_law->library.empty()) {  // (null in a replay)
      resolved["phases"][k]["law"]["library"] =
          fs::absolute(ph.user_law->library).lexically_normal().string();
    }
  } else {
    // A name: the task's built-in law, or one of ftlab's factory laws with its defaults.
    std::vector<std::string> names = {law};
    for (const std::string& n : BuiltInFactoryLaws(ph.controller)) names.push_back(n);
    ph.law = r.String("law", law, names);
    if (ph.law != law) {
      std::string error;
      auto u = std::make_shared<UserLaw>(FindHostLaw(ph.law, &error));
      YAML::Node params(YAML::NodeType::Map);
      for (const LawParam& lp : u->factory->params) {
        ph.law_params[lp.name] = lp.def;
        params[lp.name] = lp.def;
      }
      ph.user_law = std::move(u);
      // The resolved copy states the parameters, as for `law: {name, params}`.
      resolved["phases"][k]["law"] = YAML::Node(YAML::NodeType::Map);
      resolved["phases"][k]["law"]["name"] = ph.law;
      resolved["phases"][k]["law"]["params"] = params;
    }
  }
  ph.start = *t_phase;
  if (r.Has("duration") || !last) {
    ph.duration = r.Number("duration", std::nullopt, Range::Positive());
    *t_phase += *ph.duration;
    if (*t_phase > s.duration + 1e-12) {
      r.Fail("duration", "phases end at " + std::to_string(*t_phase) +
                             " s, after the scenario's duration " + std::to_string(s.duration) +
                             " s");
    }
  }
  if (ph.controller == "joint_pd") ph.spec = ReadJointPd(r);
  if (ph.controller == "move") ph.spec = ReadMove(r);
  if (ph.controller == "hold") ph.spec = HoldPhase{ReadPositionGains(r)};
  if (ph.controller == "force_torque") ph.spec = ReadForceTorque(r, s.controller_period);
  r.Done();
  return ph;
}

// One entry of `loads:`.
LoadEvent ReadLoad(MapReader& r, size_t k, const Scenario& s) {
  LoadEvent l;
  l.name = r.String("name", "load" + std::to_string(k));
  l.force = ReadVec3(r, "force", Vec3::Zero());
  l.torque = ReadVec3(r, "torque", Vec3::Zero());
  const std::string frame = r.String("frame", "world", {"world", "base", "tool"});
  l.frame = frame == "tool"   ? LoadEvent::Frame::kTool
            : frame == "base" ? LoadEvent::Frame::kBase
                              : LoadEvent::Frame::kWorld;
  l.site = r.String("site", s.model.tcp_site);
  l.start = r.Number("start", std::nullopt, Range::Closed(0.0, s.duration));
  l.after_touch = r.String("relative_to", "run", {"run", "touch"}) == "touch";
  if (l.after_touch && std::none_of(s.phases.begin(), s.phases.end(), [](const Phase& ph) {
        return ph.controller == "force_torque";
      })) {
    r.Fail("relative_to", "'touch' needs a force_torque phase (the touch it counts from); this "
                          "scenario has none, so the load would never act (use 'run')");
  }
  l.duration = r.Number("duration", kInf, Range{0.0, kInf, true});
  l.rise_time = r.Number("rise_time", 0.0, Range::NonNegative());
  if (2 * l.rise_time > l.duration) {
    r.Fail("rise_time", "expected at most half the load's duration (" +
                            std::to_string(l.duration) + " s)");
  }
  r.Done();
  return l;
}

// Bounded work: the physics steps must be countable (and a day's worth at most), never an
// overflowed count that runs zero steps and "passes".
void CheckStepCount(MapReader& top, const Scenario& s) {
  constexpr double kMaxSteps = 1e9;
  if (s.duration / s.timestep > kMaxSteps) {
    char what[160];
    std::snprintf(what, sizeof(what),
                  "%.6g s at physics.timestep %.6g s is %.3g physics steps; at most %.0e (a "
                  "longer timestep or a shorter run)",
                  s.duration, s.timestep, s.duration / s.timestep, kMaxSteps);
    top.Fail("duration", what);
  }
  if (std::lround(s.duration / s.timestep) < 1) {
    top.Fail("duration", "is shorter than one physics step (" + std::to_string(s.timestep) + " s)");
  }
}

}  // namespace

std::vector<std::string> ReadOverridesFile(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "overrides");
  std::vector<std::string> out;
  if (root.IsNull() || (root.IsMap() && root.size() == 0)) {
    throw ScenarioError(path + ": holds no overrides (expected key.path: value lines, as ftlab "
                        "tune writes them)");
  }
  if (!root.IsMap()) throw ScenarioError(path + ": expected a map of key.path: value overrides");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key.empty()) throw ScenarioError(path + ": empty key");
    YAML::Emitter e;
    e << YAML::Flow << kv.second;  // (a scalar too: as an override fragment states it)
    out.push_back(key + "=" + e.c_str());
  }
  return out;
}

namespace {

// model: the MJCF (a path in the file resolves against the file's folder, one from --set against
// the working directory) and the names of its sites and sensors.
void ReadModel(MapReader& top, const std::string& path, bool from_command_line, ArmNames* model,
               YAML::Node resolved) {
  MapReader m = top.Map("model");
  const std::string mjcf = m.String("mjcf", std::nullopt);
  fs::path p(mjcf);
  // A path in the file resolves against the file's folder; one given on the command line
  // (--set model.mjcf=...) against the working directory, as every command-line path.
  if (p.is_relative() && !from_command_line) p = fs::path(path).parent_path() / p;
  model->mjcf = p.lexically_normal().string();
  if (!fs::is_regular_file(model->mjcf)) {
    m.Fail("mjcf", "model file '" + model->mjcf + "' does not exist (relative paths resolve "
                   "against the scenario's folder, or with --set against the working "
                   "directory)");
  }
  model->tcp_site = m.String("tcp_site", std::nullopt);
  model->ft_site = m.String("ft_site", std::nullopt);
  model->force_sensor = m.String("force_sensor", std::nullopt);
  model->torque_sensor = m.String("torque_sensor", std::nullopt);
  model->joints = m.StringList("joints", std::vector<std::string>{});
  if (!model->joints.empty() && model->joints.size() != kArmDof) {
    m.Fail("joints", "expected 6 joint names (base to TCP), or none to find them automatically");
  }
  m.Done();
  // The resolved copy is written into the run folder, so it names the model absolutely.
  resolved["model"]["mjcf"] = fs::absolute(model->mjcf).lexically_normal().string();
}

// physics: timestep, controller period (a whole multiple of it), joint speed limit.
void ReadPhysics(MapReader& top, Scenario* s) {
  MapReader p = top.Map("physics", true);
  s->timestep = p.Number("timestep", 0.001, Range{0.0, 0.01, true, false});
  s->controller_period = p.Number("controller_period", 2 * s->timestep, Range{0.0, 1.0, true});
  const double ratio = s->controller_period / s->timestep;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1) {
    p.Fail("controller_period", "expected a whole multiple of physics.timestep (" +
                                    std::to_string(s->timestep) + " s)");
  }
  s->substeps = static_cast<int>(std::round(ratio));
  s->max_joint_speed = p.Number("max_joint_speed", 2 * M_PI, Range::NonNegative());
  p.Done();
}

// environment: contact stiffness, friction and MuJoCo's friction impedance per run.
void ReadEnvironment(MapReader& top, Scenario* s) {
  MapReader e = top.Map("environment", true);
  if (e.Has("contact_time_constant")) {
    s->contact_time_constant =
        e.Number("contact_time_constant", std::nullopt, Range{0.0, 1.0, true});
    if (*s->contact_time_constant < 2 * s->timestep) {
      e.Fail("contact_time_constant", "expected at least 2 physics steps (" +
                                          std::to_string(2 * s->timestep) +
                                          " s): MuJoCo's soft contacts need it for stability");
    }
  }
  if (e.Has("friction")) s->friction = e.Number("friction", std::nullopt, Range::Closed(0, 10));
  if (e.Has("impratio")) s->impratio = e.Number("impratio", std::nullopt, Range{0.0, 1e3, true});
  e.Done();
}

// render: camera (an MJCF camera or a preset), size, rate, overlays, GL options.
RenderSpec ReadRender(MapReader& top) {
  MapReader r = top.Map("render", true);
  RenderSpec rs;
  {
    MapReader c = r.Map("camera", true);
    rs.camera.name = c.String("name", std::string());
    // A free camera placed by its keys unless a preset is named.
    const bool placed = c.Has("lookat") || c.Has("distance") || c.Has("azimuth") ||
                        c.Has("elevation");
    const std::string preset = c.String("preset", std::string(placed ? "free" : "side"),
                                        {std::begin(kPresetNames), std::end(kPresetNames)});
    PresetFromName(preset, &rs.camera.preset);
    rs.camera.lookat = ReadVec3(c, "lookat", rs.camera.lookat);
    rs.camera.distance = c.Number("distance", rs.camera.distance, Range::Positive());
    rs.camera.azimuth = c.Number("azimuth", rs.camera.azimuth, Range::Any());
    rs.camera.elevation = c.Number("elevation", rs.camera.elevation, Range::Closed(-90, 90));
    c.Done();
  }
  rs.width = r.Integer("width", rs.width, Range::Count(16, 8192));
  rs.height = r.Integer("height", rs.height, Range::Count(16, 8192));
  rs.fps = r.Number("fps", rs.fps, Range{0.0, 1000.0, true});
  rs.slow_motion = r.Number("slow_motion", rs.slow_motion, Range{0.0, 1e4, true});
  rs.multisample = r.Bool("multisample", rs.multisample);
  const std::string ov = r.String("overlays", std::string("contact"), {"contact", "tcp", "none"});
  rs.overlays = ov == "contact" ? OverlayStyle::kContact
                : ov == "tcp"   ? OverlayStyle::kTcp
                                : OverlayStyle::kNone;
  rs.force_scale = r.Number("force_scale", 0.0, Range::NonNegative());
  rs.torque_scale = r.Number("torque_scale", 0.0, Range::NonNegative());
  rs.shadows = r.Bool("shadows", rs.shadows);
  rs.reflections = r.Bool("reflections", rs.reflections);
  rs.smooth_textures = r.Bool("smooth_textures", rs.smooth_textures);
  r.Done();
  return rs;
}

}  // namespace

std::vector<Bound> ReadBounds(MapReader& parent, const std::string& key) {
  std::vector<Bound> expect;
  MapReader e = parent.Map(key, true);
  for (const std::string& metric : e.Keys()) {
    if (!IsKnownMetric(metric)) {
      std::string hint;
      size_t best = 4;
      for (const auto& m : KnownMetrics()) {
        if (EditDistance(metric, m.name) < best) best = EditDistance(metric, m.name), hint = m.name;
      }
      e.Fail(metric, "unknown metric" + (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                         " (docs/reference/metrics.md lists them)");
    }
    MapReader b = e.Map(metric);
    Bound bound;
    bound.metric = metric;
    bound.where = e.Where(metric);
    if (b.Has("min")) bound.min = b.Number("min", std::nullopt, Range::Any());
    if (b.Has("max")) bound.max = b.Number("max", std::nullopt, Range::Any());
    if (!bound.min && !bound.max) e.Fail(metric, "expected a map with 'min' and/or 'max'");
    if (bound.min && bound.max && *bound.min > *bound.max) b.Fail("min", "is above 'max'");
    b.Done({"min", "max"});
    expect.push_back(bound);
  }
  return expect;
}


Scenario LoadScenarioForReplay(const std::string& path) {
  t_for_replay = true;
  try {
    Scenario s = LoadScenario(path);
    t_for_replay = false;
    return s;
  } catch (...) {
    t_for_replay = false;
    throw;
  }
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  // Its path goes into every JSON output (manifest, metrics, parts): UTF-8, or one line now.
  if (const size_t bad = FirstInvalidUtf8(path); bad != std::string::npos) {
    throw ScenarioError("scenario path '" + path.substr(0, bad) + "...': not UTF-8 (byte " +
                        std::to_string(bad + 1) + "); rename the file or its folder");
  }
  auto ctx = std::make_shared<ReadContext>();
  ctx->file = path;
  ctx->schema = &ScenarioSchema();
  YAML::Node root = LoadYamlFile(path, "scenario");
  if (!root.IsMap()) throw ScenarioError(path + ": expected a YAML map of scenario keys");
  for (const auto& o : overrides) {
    std::string key;
    ApplyOverride(root, o, &key);
    ctx->overrides[key] = o;
  }

  Scenario s;
  s.file = path;
  YAML::Node resolved(YAML::NodeType::Map);
  MapReader top(ctx, root, "", resolved);

  s.name = top.String("name", fs::path(path).stem().string());
  if (s.name.empty() || s.name.find_first_of("/\\") != std::string::npos || s.name == "." ||
      s.name == "..") {
    top.Fail("name", "expected a non-empty name without '/' (it names the output folder)");
  }
  s.description = top.String("description", std::string());

  ReadModel(top, path, ctx->overrides.count("model.mjcf") > 0, &s.model, resolved);

  ReadPhysics(top, &s);

  s.duration = top.Number("duration", std::nullopt, Range{0.0, 1e6, true});
  CheckStepCount(top, s);

  {
    MapReader i = top.Map("initial");
    if (i.Has("pose")) {
      if (i.Has("q") || i.Has("q_deg")) i.Fail("pose", "give either q / q_deg or pose, not both");
      MapReader pose = i.Map("pose");
      s.initial_pose = ReadPose(pose);
    } else {
      s.q0 = *ReadAngles6(i, "q", std::nullopt, true);
    }
    s.qd0 = i.Vector("qd", 6, Eigen::VectorXd(Vec6::Zero()), Range::Any());
    i.Done({"q", "q_deg", "pose"});
  }

  double t_phase = 0.0;
  auto phases = top.MapList("phases", true);
  for (size_t k = 0; k < phases.size(); ++k) {
    s.phases.push_back(ReadPhase(phases[k], k, k + 1 == phases.size(), path, s, &t_phase,
                                 resolved));
  }

  auto loads = top.MapList("loads", false);
  for (size_t k = 0; k < loads.size(); ++k) s.loads.push_back(ReadLoad(loads[k], k, s));

  {
    MapReader d = top.Map("drives", true);
    s.drives = ReadDrives(d);
  }
  {
    MapReader m = top.Map("sensor", true);
    s.sensor = ReadSensor(m);
  }
  s.plant = ReadPlant(top);
  if (s.plant.torque_constant_error_pct != Vec6::Zero() || s.plant.resistance_error_pct != Vec6::Zero()) {
    if (!s.drives.dc_motor) {
      top.Fail("plant", "motor errors need DC-motor drives (drives.model: dc_motor)");
    }
  }
  s.fixture = top.String("fixture", std::string());
  ReadEnvironment(top, &s);

  {
    MapReader o = top.Map("outputs", true);
    s.out_dir = o.String("dir", "runs/" + s.name);
    s.log_decimation = o.Integer("log_decimation", 1, Range::Count(1, 1e6));
    o.Done();
  }

  s.render = ReadRender(top);

  s.expect = ReadBounds(top, "expect");
  top.Done();
  s.resolved = resolved;
  return s;
}

std::string ResolvedYaml(const Scenario& s) {
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << YAML::Comment("ftlab resolved scenario: every value explicit, after --set overrides");
  out << s.resolved;
  return std::string(out.c_str()) + "\n";
}

}  // namespace ftlab
