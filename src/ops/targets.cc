// Pose targets, orientations, directions and setpoints of a scenario, and the setpoints' frames.
#include "ops/targets.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace ftlab::read {
namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

// Reads `key` (rad) or `key_deg` (deg), not both. Returns nullopt if neither is given and
// `def` is nullopt and !required.
std::optional<Vec6> ReadAngles6(MapReader& r, const std::string& key, std::optional<Vec6> def,
                                bool required) {
  const std::string deg_key = key + "_deg";
  if (r.Has(key) && r.Has(deg_key))
    r.Fail(deg_key, "give either '" + key + "' (rad) or '" + deg_key + "' (deg), not both");
  if (r.Has(deg_key)) return Vec6(r.Vector(deg_key, 6, std::nullopt, Range::Any()) * kDeg);
  if (!r.Has(key) && !def && !required) return std::nullopt;
  return Vec6(
      r.Vector(key, 6, def ? std::optional<Eigen::VectorXd>(*def) : std::nullopt, Range::Any()));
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
    p.ik.derivatives =
        ParseIkDerivatives(k.String("mode", "analytic", {"analytic", "jacobian-free"}));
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

void ReadTarget(MapReader& r, std::optional<Vec6>* q, std::optional<PoseSpec>* pose) {
  *q = ReadAngles6(r, "target_q", std::nullopt, false);
  if (r.Has("target_pose")) {
    if (*q) r.Fail("target_pose", "give either a joint target or a pose target, not both");
    MapReader m = r.Map("target_pose");
    *pose = ReadPose(m);
  }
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

}  // namespace ftlab::read

namespace ftlab {

namespace {

using T = KeyType;

KeySpec K(std::string name, T type, std::string unit, std::string meaning) {
  return DeclareKey(std::move(name), type, std::move(unit), std::move(meaning));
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

}  // namespace

KeySpec AnglesKey(std::string name, std::string meaning) {
  return KeySpec{std::move(name), T::kNumbers, "rad", std::move(meaning), true, ""};
}

std::vector<KeySpec> TargetKeys(const std::string& def) {
  return {
      AnglesKey("target_q", "joint target (6)").Default(def),
      K("target_pose", T::kMap, "", "a pose target, solved by the IK (instead of target_q)")
          .Default(def),
  };
}

// A pose target at `at` ("initial.pose", "phases[].target_pose").
void AddPoseSections(std::vector<SectionSpec>* s, const std::string& at) {
  s->push_back(
      {at,
       "",
       "a TCP pose, solved by the IK when the scenario is prepared",
       {K("position", T::kNumbers, "m",
          "the TCP in the base frame (3); an unreachable pose is bad input naming its key (exit "
          "2), and the IK's outcome goes to metrics.json under `ik`"),
        K("orientation", T::kMap, "", "the TCP's orientation in any form"),
        K("ik", T::kMap, "", "the IK's options"),
        AnglesKey("seed", "IK seed (6): picks the arm's branch (elbow, wrist flip)")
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
void AddSetpointSections(std::vector<SectionSpec>* s, const std::string& at,
                         const std::string& unit) {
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

Mat3 FrameRotation(const SetpointSpec& sp, const Mat3& R_BT, const Mat3& R_WB) {
  switch (sp.frame) {
    case SetpointSpec::Frame::kTool:
      return R_BT;
    case SetpointSpec::Frame::kWorld:
      return R_WB.transpose();
    case SetpointSpec::Frame::kBase:
      break;
  }
  return Mat3::Identity();
}

Vec3 SetpointDirection(const SetpointSpec& sp, const Mat3& R_BT, const Mat3& R_WB) {
  return FrameRotation(sp, R_BT, R_WB) * sp.direction;
}

}  // namespace ftlab
