#include "ops/motion/motion.h"

#include <algorithm>
#include <cmath>

#include "orientation/rotation.h"
#include "plan/profile.h"

namespace ftlab::ops {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The record's slots.
enum Slot { kSigma, kSpeed, kCruise, kRefRoll };

// The metrics, in the order of Put's values.
const PartMetricInfo kMetrics[] = {
    {"motion_force_error_rms_pct", "%", "force control with motion",
     "force control with motion: over the samples at the path's cruise speed (`path_cruise`), "
     "100 · RMS and max of (F_r · n − |F_p|) / |F_p|, n = F_p / |F_p| (the force along its "
     "axis; friction, normal to it, is not an error). The motion's start (`start_after` after "
     "the touch) is an event that ends the step metrics' window, so they judge the touch and "
     "the hold before it; judge the motion by these"},
    {"motion_force_error_max_pct", "%", "force control with motion",
     "force control with motion: over the samples at the path's cruise speed (`path_cruise`), "
     "100 · RMS and max of (F_r · n − |F_p|) / |F_p|, n = F_p / |F_p| (the force along its "
     "axis; friction, normal to it, is not an error). The motion's start (`start_after` after "
     "the touch) is an event that ends the step metrics' window, so they judge the touch and "
     "the hold before it; judge the motion by these"},
    {"contact_motion_force_error_rms_pct", "%", "force control with motion",
     "the same as `motion_force_error_*_pct`, on the ground truth `F_true` instead of the "
     "regulated feedback F_r: 100 · RMS and max of (F_true · n − |F_p|) / |F_p| at the cruise "
     "speed (what the workpiece feels along the force axis)"},
    {"contact_motion_force_error_max_pct", "%", "force control with motion",
     "the same as `motion_force_error_*_pct`, on the ground truth `F_true` instead of the "
     "regulated feedback F_r: 100 · RMS and max of (F_true · n − |F_p|) / |F_p| at the cruise "
     "speed (what the workpiece feels along the force axis)"},
    {"contact_motion_normal_force_error_rms_pct", "%", "force control with motion",
     "at the cruise speed, along the surface's normal at the contact: 100 · RMS and max of "
     "(`F_contact_n` − F_p · (−`contact_n*`)) / |F_p|, the contact's normal force against the "
     "setpoint's part along the same normal (a sample out of contact counts −|F_p|: all of it "
     "lost)"},
    {"contact_motion_normal_force_error_max_pct", "%", "force control with motion",
     "at the cruise speed, along the surface's normal at the contact: 100 · RMS and max of "
     "(`F_contact_n` − F_p · (−`contact_n*`)) / |F_p|, the contact's normal force against the "
     "setpoint's part along the same normal (a sample out of contact counts −|F_p|: all of it "
     "lost)"},
    {"motion_path_error_max_m", "m", "force control with motion",
     "over the moving samples (`path_v` > 0): the distance, in the plane normal to the force "
     "axis, from the TCP to the polyline of the planned positions (`tcp_ref_*`) of the moving "
     "samples, both projected on the plane normal to that sample's force axis: across the path "
     "and past its ends, not the lag along it"},
    {"motion_path_error_rms_m", "m", "force control with motion",
     "over the moving samples (`path_v` > 0): the distance, in the plane normal to the force "
     "axis, from the TCP to the polyline of the planned positions (`tcp_ref_*`) of the moving "
     "samples, both projected on the plane normal to that sample's force axis: across the path "
     "and past its ends, not the lag along it"},
    {"motion_orientation_error_max_rad", "rad", "force control with motion",
     "over the moving samples: max rotation angle between the TCP and the planned orientation "
     "(`tcp_ref_roll,pitch,yaw`)"},
    {"motion_contact_lost_s", "s", "force control with motion",
     "Ts · the number of moving samples whose ground-truth normal contact force `F_contact_n` "
     "is below 0.1 N (time out of contact; `in_contact` latches, this does not)"},
    {"motion_friction_force_mean_N", "N", "force control with motion",
     "at the cruise speed: mean `F_contact_t`, and its sum over the sum of `F_contact_n` (the "
     "friction coefficient the contact realises)"},
    {"motion_friction_ratio", "", "force control with motion",
     "at the cruise speed: mean `F_contact_t`, and its sum over the sum of `F_contact_n` (the "
     "friction coefficient the contact realises)"},
    {"motion_normal_angle_max_rad", "rad", "force control with motion",
     "over the moving samples in contact (`F_contact_n` ≥ 0.1 N): max angle between the force "
     "axis F_p / |F_p| and the ground-truth inward normal −`contact_n*`. On a plane it is the "
     "force's inclination (fig. 4's 5°: 0.0873); with `surface: sensed` it is the estimate's "
     "error"},
};

// Distance from x to the segment [a, b].
double SegmentDistance(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double L2 = ab.squaredNorm();
  const double u = L2 > 0 ? std::clamp((x - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (a + u * ab - x).norm();
}

// One segment of motion.path: {line: [dx, dy, dz]} or {arc: {center, angle}}, in the plane
// normal to the force direction n.
PathSegment ReadSegment(MapReader& s, const Vec3& n) {
  PathSegment seg;
  if (s.Has("line") == s.Has("arc")) {
    s.Fail(s.Has("line") ? "arc" : "line",
           "expected exactly one of line: [dx, dy, dz] or arc: {center, angle}");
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
  return seg;
}

// motion.force_program: steps in increasing `at` within the path's `length`.
void ReadForceProgram(MapReader& m, double length, double force_ramp_time, MotionSpec* mo) {
  std::vector<MapReader> steps = m.MapList("force_program", false);
  for (MapReader& st : steps) {
    MotionSpec::ProgramStep fs;
    fs.at = st.Number("at", std::nullopt, Range::Closed(0, 1e3));
    if (fs.at > length + 1e-9) {
      st.Fail("at",
              "is beyond the path's length " + FormatNumber(length) + " m (expected 0 .. length)");
    }
    if (!mo->force_program.empty() && !(fs.at > mo->force_program.back().at)) {
      st.Fail("at", "expected an arclength beyond the previous step's " +
                        FormatNumber(mo->force_program.back().at) +
                        " m (steps in increasing order)");
    }
    fs.magnitude = st.Number("magnitude", std::nullopt, Range{0.0, 1e4, true});
    fs.ramp_time = st.Number("ramp_time", force_ramp_time, Range::NonNegative());
    st.Done();
    mo->force_program.push_back(fs);
  }
}

class Motion : public ForcePart {
 public:
  KeySpec Key() const override {
    return DeclareKey("motion", KeyType::kMap, "",
                      "force control with motion along a path on the surface");
  }

  std::vector<SectionSpec> Sections() const override;

  // motion: {path: [{line: [dx, dy, dz]} | {arc: {center: [..], angle: deg}}, ...], speed,
  // acceleration, start_after, orientation: hold | turn}. The path lies in the plane normal to
  // the force direction (both in the force's frame).
  std::shared_ptr<const PartSpec> Read(MapReader& r, const ForceCore& core) const override {
    MapReader m = r.Map("motion");
    auto mo = std::make_shared<MotionSpec>();
    if (!(core.force_magnitude > 0))
      r.Fail("motion", "needs a force setpoint (the motion is normal to it)");
    const Vec3 n = core.force_direction;
    std::vector<MapReader> segs = m.MapList("path", true);
    if (segs.empty())
      m.Fail("path", "expected at least one segment ({line: [dx, dy, dz]} or {arc: ...})");
    for (MapReader& s : segs) mo->path.push_back(ReadSegment(s, n));
    mo->speed = m.Number("speed", mo->speed, Range{0.0, 1.0, true});
    mo->acceleration = m.Number("acceleration", mo->acceleration, Range{0.0, 100.0, true});
    mo->start_after = m.Number("start_after", mo->start_after, Range::Closed(0, 1e4));
    mo->turn_with_path = m.String("orientation", "hold", {"hold", "turn"}) == "turn";
    mo->sensed_surface = m.String("surface", "plane", {"plane", "sensed"}) == "sensed";
    mo->normal.time_constant =
        m.Number("normal_time_constant", mo->normal.time_constant, Range{0.0, 10.0, true});
    mo->normal_length = m.Number("normal_length", mo->normal_length, Range::Closed(0, 1));
    if (mo->sensed_surface &&
        (mo->path.size() != 1 || mo->path[0].kind != PathSegment::Kind::kLine)) {
      m.Fail("path",
             "with surface: sensed expected one line segment (it is followed in the plane of "
             "its direction and the touch's normal)");
    }
    const double length =
        PathProgram(Vec3::Zero(), -n, mo->path, mo->speed, mo->acceleration).length();
    ReadForceProgram(m, length, core.force_ramp_time, mo.get());
    m.Done();
    return mo;
  }

  std::unique_ptr<PartProgram> MakeProgram(const PartSpec& spec, double) const override {
    return std::make_unique<MotionProgram>(SpecAs<MotionSpec>(spec));
  }

  std::vector<PartColumn> Columns() const override {
    // The path's planned arclength, its planned speed (0 before the motion starts), 1 at its
    // cruise speed, and the planned TCP orientation (RPY).
    return {{"path_s", "m", kNaN},          {"path_v", "m/s", kNaN},
            {"path_cruise", "", 0.0},       {"tcp_ref_roll", "rad", kNaN},
            {"tcp_ref_pitch", "rad", kNaN}, {"tcp_ref_yaw", "rad", kNaN}};
  }

  std::vector<PartMetricInfo> Metrics() const override {
    return {std::begin(kMetrics), std::end(kMetrics)};
  }

  std::unique_ptr<PartAccumulator> MakeAccumulator(const PartRunSetup& setup) const override {
    return std::make_unique<MotionAccumulator>(setup.n_samples);
  }

  std::optional<double> StepWindowEnd(const PartSpec& spec) const override {
    return SpecAs<MotionSpec>(spec).start_after;
  }
};

std::vector<SectionSpec> Motion::Sections() const {
  using T = KeyType;
  const auto K = DeclareKey;
  return {
      {"motion",
       "",
       "force control with motion along a path in the plane normal to the force",
       {K("path", T::kMaps, "",
          "segments `{line: [dx, dy, dz]}` or `{arc: {center, angle}}` in the force direction's "
          "frame, all normal to the force direction (a line or centre more than 1 µm along it "
          "is an error)"),
        K("speed", T::kNumber, "m/s",
          "cruise speed of the path's rest-to-rest trapezoidal profile along its arclength"),
        K("acceleration", T::kNumber, "m/s²", "its acceleration"),
        K("start_after", T::kNumber, "s",
          "from the touch (or the phase's start in contact) the TCP holds its touch position in "
          "the motion directions this long, then follows the path"),
        K("orientation", T::kString, "",
          "`hold` the phase's start orientation, or `turn` it with the path's tangent about the "
          "normal"),
        K("surface", T::kString, "",
          "`plane`: the force axis is fixed; `sensed`: the surface may curve and is unknown to "
          "the controller: its normal is estimated from the sensed force with the friction "
          "removed, the force acts along it, and the path's tangent and the tool turn with it "
          "(the path is then one `line`)"),
        K("normal_time_constant", T::kNumber, "s",
          "`surface: sensed`: τ of the normal's estimator (its tracker's 1/natural frequency; "
          "the force and velocity pre-filter is τ/5); 0.02 s diverges on the dome, 0.05–0.2 s "
          "hold"),
        K("normal_length", T::kNumber, "m",
          "`surface: sensed`: the arclength the estimator's τ spans at least, τ = max("
          "`normal_time_constant`, `normal_length` / `speed`): the measured normal's noise "
          "grows as the speed falls (the velocity's direction is less certain), so a slow pass "
          "filters over the same length of surface (0.5 cm/s on the dome: τ 0.1 s diverges, "
          "0.2 s holds)"),
        K("force_program", T::kMaps, "",
          "F_p's magnitude as a program along the path: when the planned arclength reaches a "
          "step's `at`, the magnitude ramps (quintic) from its value then to the step's")}},
      {"motion.path[]",
       "",
       "one segment of the path (in the force's frame)",
       {K("line", T::kNumbers, "m", "a straight segment's offset (3)"),
        K("arc", T::kMap, "", "an arc about a centre")}},
      {"motion.path[].arc",
       "",
       "an arc, counter-clockwise about the outward normal",
       {K("center", T::kNumbers, "m", "the centre relative to the segment's start (3)"),
        K("angle", T::kNumber, "deg", "the arc's angle")}},
      {"motion.force_program[]",
       "",
       "one step of the force program",
       {K("at", T::kNumber, "m", "the planned arclength at which the step starts (increasing)"),
        K("magnitude", T::kNumber, "N", "the force's new modulus"),
        K("ramp_time", T::kNumber, "s", "quintic ramp to it (default `force.ramp_time`)")}},
  };
}

}  // namespace

const ForcePart& MotionPart() {
  static const Motion kPart;
  return kPart;
}

void MotionProgram::Start(const ForceStart& start) {
  start_ = start;
  path_.reset();
  next_step_ = 0;
}

// At the touch (or the phase's first sample in contact): the path from the TCP there, in B.
void MotionProgram::Plan(const LawInput& in) {
  const Vec3 outward = -start_.dir_F;
  std::vector<PathSegment> segs = spec_.path;
  for (PathSegment& s : segs) {
    s.offset = start_.R_frame * s.offset;
    s.center = start_.R_frame * s.center;
  }
  path_ = std::make_unique<PathProgram>(in.p_BT, outward, segs, spec_.speed, spec_.acceleration);
  next_step_ = 0;
  if (spec_.sensed_surface) {  // one line (checked at load), followed in its section plane
    line_dir_ = segs.front().offset.normalized();
    SurfaceNormalOptions opt = spec_.normal;
    opt.min_force = start_.touch_threshold;
    opt.time_constant = std::max(opt.time_constant, spec_.normal_length / spec_.speed);
    opt.plane = outward.cross(line_dir_).normalized();
    normal_ = SurfaceNormalEstimator(outward, opt);
    p_sensed_ = in.p_BT;
    sigma_sensed_ = 0.0;
  }
}

// From the touch the tool holds the wrench in every direction (the law's contact mode: a face
// that sticks holds it where it is), then `start_after` later it follows the path, planned from
// where the tool is then; the orientation held or turned with the path's tangent. A path
// planned at the touch would hold the touch position in the motion directions while the tool
// sinks into the contact: with a force inclined to the surface (follow_line's 5 deg) the sinking
// moves it across the force axis, the path's position loop pushes back, and the sticking face
// holds that push as a tangential force beyond the program's share.
void MotionProgram::Finish(ForceStep* step) {
  LawInput* in = step->in;
  const Vec3 outward = -start_.dir_F;
  const long n = in->k - step->k_contact - std::lround(spec_.start_after / in->dt);
  if (step->touched_now || !path_ || n == 1) Plan(*in);
  const PathSample ps = path_->At(n > 0 ? n * in->dt : 0.0);
  ForceProgram(ps, n > 0, step);
  in->follow_path = n > 0;
  in->force_axis = start_.dir_F;
  in->p_p = ps.p;
  in->v_p = n > 0 ? ps.v : Vec3::Zero();
  if (spec_.turn_with_path) in->R_hold = Eigen::AngleAxisd(ps.turn, outward) * start_.R_BT;
  if (spec_.sensed_surface) FollowSensedSurface(ps, n > 0, step);
  step->p_ref = in->p_p;
  step->R_ref = in->R_hold;
  step->program_end = spec_.start_after + path_->duration();
  double* rec = step->record;
  rec[kSigma] = ps.sigma;
  rec[kSpeed] = n > 0 ? ps.speed : 0.0;
  rec[kCruise] = n > 0 && n * in->dt >= path_->cruise_start() - 1e-12 &&
                 n * in->dt <= path_->cruise_end() + 1e-12 &&
                 path_->cruise_end() > path_->cruise_start();
  const Vec3 rpy = MatrixToRpy(in->R_hold);
  for (int i = 0; i < 3; ++i) rec[kRefRoll + i] = rpy[i];
}

// F_p's magnitude along the path: from the sample at which the planned arclength reaches a
// step's `at`, a quintic ramp from the magnitude then to the step's.
void MotionProgram::ForceProgram(const PathSample& ps, bool moving, ForceStep* step) {
  const auto& steps = spec_.force_program;
  if (step->magnitudes_ruled) return;  // a part's program rules (the lift-off's ramp)
  const long k = step->in->k;
  auto programmed = [&] {  // the running step's ramp, else the phase's own program
    return next_step_ == 0 ? step->F_now
                           : QuinticRamp(F_step_from_, steps[next_step_ - 1].magnitude, k - k_step_,
                                         step_samples_);
  };
  double F = programmed();
  while (moving && next_step_ < steps.size() && ps.sigma >= steps[next_step_].at - 1e-12) {
    F_step_from_ = F;
    k_step_ = k;
    step_samples_ = std::lround(steps[next_step_].ramp_time / step->in->dt);
    ++next_step_;
    F = programmed();
  }
  if (next_step_ == 0) return;
  step->F_now = F;
  step->in->F_p = F * start_.dir_F;
}

// The planar program wrapped onto the sensed surface: R_n, the rotation taking the touch's
// normal to the estimate, turns the force axis, the path's tangent and the orientation; the
// planned position advances along the turned tangent by the planned arclength.
void MotionProgram::FollowSensedSurface(const PathSample& ps, bool moving, ForceStep* step) {
  LawInput* in = step->in;
  const Vec3 outward = -start_.dir_F;
  // Holds until it slides, and once the program stands still.
  normal_.Update(in->feedback.f, in->twist.head<3>(), in->dt, moving && ps.speed > 0);
  const Mat3 R_n = Eigen::Quaterniond::FromTwoVectors(outward, normal_.normal()).toRotationMatrix();
  // The path's tangent: in the section plane, normal to the estimate, forwards.
  const Vec3 tangent = R_n * line_dir_;
  p_sensed_ += (ps.sigma - sigma_sensed_) * tangent;
  sigma_sensed_ = ps.sigma;
  const Vec3 axis = -normal_.normal();
  in->F_p = step->F_now * axis;
  in->T_p = step->T_now * (R_n * start_.dir_T);
  in->force_axis = axis;
  in->p_p = p_sensed_;
  in->v_p = moving ? Vec3(ps.speed * tangent) : Vec3::Zero();
  in->R_hold = R_n * in->R_hold;
  step->status_dir_F = axis;
  step->status_dir_T = R_n * start_.dir_T;
}

void MotionAccumulator::Add(const Sample& s, const double* record, double ts) {
  if (!std::isfinite(record[kSigma])) return;  // not a phase with motion
  ts_ = ts;
  const double F = s.F_p.norm();
  if (!(F > 0)) return;
  const Vec3 axis = s.F_p / F;
  const bool moving = record[kSpeed] > 0;
  const bool out_of_contact = s.contact.normal_force < kContactForceThreshold;
  if (moving) {
    moved_ = true;
    if (out_of_contact) {
      ++lost_;
    } else {
      normal_seen_ = true;
      normal_max_ =
          std::max(normal_max_, std::acos(std::clamp(-axis.dot(s.contact.normal_B), -1.0, 1.0)));
    }
    if (tcp_.empty()) {  // once: no allocation while the run goes on
      tcp_.reserve(std::max(1L, n_samples_ - s.k));
      ref_.reserve(tcp_.capacity());
      axis_.reserve(tcp_.capacity());
    }
    tcp_.push_back(s.p_BT);
    ref_.push_back(s.p_ref);
    axis_.push_back(axis);
    if (s.R_ref.allFinite()) orient_max_ = std::max(orient_max_, RotationDistance(s.R_BT, s.R_ref));
  }
  if (record[kCruise] != 0) {
    ++cruise_;
    const double e = ErrorAlong(s.feedback.f, s.F_p, F);
    f_err_.Add(e, F);
    ft_sum_ += s.contact.tangential_force;
    fn_sum_ += s.contact.normal_force;
    // The truth's twins: along the force axis, and along the contact's normal.
    truth_err_.Add(ErrorAlong(s.truth.f, s.F_p, F), F);
    const bool touching = s.contact.normal_force > 0;
    const double en = touching ? s.contact.normal_force + s.F_p.dot(s.contact.normal_B) : -F;
    normal_err_.Add(en, F);
  }
}

MotionMetrics MotionAccumulator::Result() const {
  MotionMetrics m;
  if (cruise_ > 0) {
    m.force_error_rms_pct = f_err_.RmsPct(cruise_);
    m.force_error_max_pct = f_err_.MaxPct();
    m.contact_force_error_rms_pct = truth_err_.RmsPct(cruise_);
    m.contact_force_error_max_pct = truth_err_.MaxPct();
    m.contact_normal_force_error_rms_pct = normal_err_.RmsPct(cruise_);
    m.contact_normal_force_error_max_pct = normal_err_.MaxPct();
    m.friction_force_mean_N = ft_sum_ / cruise_;
    if (fn_sum_ > 0) m.friction_ratio = ft_sum_ / fn_sum_;
  }
  if (!moved_) return m;
  // The path: the polyline of the planned positions; each TCP sample's distance to it in the
  // surface (the plane normal to that sample's force axis), searched within +-1000 samples (1 s at
  // 1 kHz) of its own planned point (the lag is far smaller).
  const long n = static_cast<long>(tcp_.size()), W = 1000;
  double max = 0, sq = 0;
  for (long i = 0; i < n; ++i) {
    const Mat3 P = Mat3::Identity() - axis_[i] * axis_[i].transpose();
    const Vec3 x = P * tcp_[i];
    const long j0 = std::max(0L, i - W), j1 = std::min(n, i + W + 1);
    Vec3 a = P * ref_[j0];
    double d = (x - P * ref_[i]).norm();
    for (long j = j0; j + 1 < j1; ++j) {
      const Vec3 b = P * ref_[j + 1];
      d = std::min(d, SegmentDistance(x, a, b));
      a = b;
    }
    max = std::max(max, d);
    sq += d * d;
  }
  m.path_error_max_m = max;
  m.path_error_rms_m = std::sqrt(sq / n);
  m.orientation_error_max_rad = orient_max_;
  m.contact_lost_s = lost_ * ts_;
  if (normal_seen_) m.normal_angle_max_rad = normal_max_;
  return m;
}

void MotionAccumulator::Put(nlohmann::json* out) const {
  const MotionMetrics m = Result();
  PutMetrics(out, kMetrics,
             {m.force_error_rms_pct, m.force_error_max_pct, m.contact_force_error_rms_pct,
              m.contact_force_error_max_pct, m.contact_normal_force_error_rms_pct,
              m.contact_normal_force_error_max_pct, m.path_error_max_m, m.path_error_rms_m,
              m.orientation_error_max_rad, m.contact_lost_s, m.friction_force_mean_N,
              m.friction_ratio, m.normal_angle_max_rad});
}

}  // namespace ftlab::ops
