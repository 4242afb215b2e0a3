#include "ops/lift_off/lift_off.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "plan/profile.h"

namespace ftlab::ops {
namespace {

// The metrics, in the order of Put's values.
const PartMetricInfo kMetrics[] = {
    {"lift_off_release_time_s", "s", "lift-off",
     "a force phase with `lift_off:`: from its first sample k₀ (`lift_off` ≥ 1) to the first "
     "sample after which `F_contact_n` stays below 0.1 N to the last force-phase sample, "
     "(k_last_contact + 1 − k₀)·Ts. `null`, and a run failure (exit 1, one line), if the "
     "contact has not ended by then"},
    {"lift_off_slip_max_m", "m", "lift-off",
     "over the force-phase samples from k₀ that are in contact (`F_contact_n` ≥ 0.1 N): max "
     "|(I − n nᵀ)(p − p₀)|, p the TCP, p₀ its position at k₀, n = −F_p/|F_p| at k₀ (the "
     "outward normal): how far the tool slid while the force went"},
    {"lift_off_clearance_m", "m", "lift-off",
     "lift-off: the TCP's distance out along the normal from its start, at the phase's end"},
};

class LiftOff : public ForcePart {
 public:
  KeySpec Key() const override {
    return DeclareKey(
        "lift_off", KeyType::kMap, "",
        "leaving the surface at the phase's end: the wrench ramps to 0 while the tool holds "
        "its place, then it retracts along the outward normal; needs a force setpoint, not "
        "with `screw:` (the weld holds the tool); its start ends the step metrics' window");
  }

  std::vector<SectionSpec> Sections() const override {
    return {
        {"lift_off",
         "",
         "leaving the surface at the phase's end",
         {DeclareKey("after", KeyType::kNumber, "s",
                     "after the motion's end (the touch without `motion:`)"),
          DeclareKey("ramp_time", KeyType::kNumber, "s",
                     "F_p and T_p ramp (quintic) to 0 over this while the tool holds its place"),
          DeclareKey(
              "speed", KeyType::kNumber, "m/s",
              "then it retracts along the outward normal (the force axis's opposite; the estimate "
              "with `surface: sensed`) at this speed, under the law's free-space velocity control"),
          DeclareKey("distance", KeyType::kNumber, "m", "and stops this far out")}}};
  }

  // lift_off: {after, ramp_time, speed, distance}.
  std::shared_ptr<const PartSpec> Read(MapReader& r, const ForceCore& core) const override {
    MapReader m = r.Map("lift_off");
    auto lo = std::make_shared<LiftOffSpec>();
    if (!(core.force_magnitude > 0))
      r.Fail("lift_off", "needs a force setpoint (it retracts against it)");
    if (r.Has("screw"))
      r.Fail("lift_off", "cannot follow screw: (the fixture's weld holds the tool)");
    lo->after = m.Number("after", lo->after, Range::Closed(0, 1e4));
    lo->ramp_time = m.Number("ramp_time", lo->ramp_time, Range::Closed(0, 100));
    lo->speed = m.Number("speed", lo->speed, Range{0.0, 1.0, true});
    lo->distance = m.Number("distance", lo->distance, Range{0.0, 1.0, true});
    m.Done();
    return lo;
  }

  std::unique_ptr<PartProgram> MakeProgram(const PartSpec& spec, double dt) const override {
    return std::make_unique<LiftOffProgram>(SpecAs<LiftOffSpec>(spec), dt);
  }

  std::vector<PartColumn> Columns() const override {
    // 0 before the lift-off, 1 while the wrench ramps to 0, 2 while and after it retracts.
    return {{"lift_off", "", 0.0}};
  }

  std::vector<PartMetricInfo> Metrics() const override {
    return {std::begin(kMetrics), std::end(kMetrics)};
  }

  std::unique_ptr<PartAccumulator> MakeAccumulator(const PartRunSetup&) const override {
    return std::make_unique<LiftOffAccumulator>();
  }
};

}  // namespace

const ForcePart& LiftOffPart() {
  static const LiftOff kPart;
  return kPart;
}

LiftOffProgram::LiftOffProgram(const LiftOffSpec& spec, double dt)
    : spec_(spec), lift_samples_(std::lround(spec.ramp_time / dt)) {}

void LiftOffProgram::Start(const ForceStart&) { k_lift_ = -1; }

// The wrench's ramp to 0 from the magnitudes programmed when the lift-off began.
void LiftOffProgram::Magnitudes(ForceStep* step) {
  const long k = step->in->k;
  if (!Lifting(k)) return;
  if (k == k_lift_) {
    F_from_ = step->F_last;
    T_from_ = step->T_last;
  }
  step->F_now = QuinticRamp(F_from_, 0.0, k - k_lift_, lift_samples_);
  step->T_now = QuinticRamp(T_from_, 0.0, k - k_lift_, lift_samples_);
}

// When it starts: known at the touch's sample, once the motion's path is planned (a sample after
// the touch at the earliest); while the wrench ramps to 0 the tool holds its place (the path's
// end with motion); then it leaves the surface along the outward normal under the law's
// free-space velocity control, and stops `distance` out.
void LiftOffProgram::Finish(ForceStep* step) {
  LawInput* in = step->in;
  if (k_lift_ < 0) {
    const double t = spec_.after + step->program_end;
    k_lift_ = step->k_contact + std::max(1L, std::lround(t / in->dt));
    return;
  }
  if (!Lifting(in->k)) return;
  step->record[0] = 1;
  if (in->k == k_lift_) outward_ = -(in->follow_path ? in->force_axis : step->dir_F);
  if (in->k - k_lift_ < lift_samples_) {
    // The tool holds its place by the force alone: the path's position loop would push it on
    // towards the path's end (a lag the friction holds), and as the normal force goes the
    // friction lets it slip there.
    in->follow_path = false;
    return;
  }
  step->record[0] = 2;
  if (in->k - k_lift_ == lift_samples_) p_retract_ = in->p_BT;  // the retraction's start
  in->in_contact = false;
  in->follow_path = false;
  in->F_p.setZero();
  in->T_p.setZero();
  in->regulate = false;
  const double out = (in->p_BT - p_retract_).dot(outward_);
  in->v_p = out < spec_.distance ? Vec3(spec_.speed * outward_) : Vec3::Zero();
}

void LiftOffAccumulator::Add(const Sample& s, const double* record, double ts) {
  if (record[0] == 0 && !started_) return;
  if (!started_) {
    const double F = s.F_p.norm();
    if (!(F > 0)) return;  // the ramp starts from the programmed force, never 0 (checked at load)
    started_ = true;
    k0_ = s.k;
    t0_ = s.t;
    ts_ = ts;
    p0_ = s.p_BT;
    n_ = -s.F_p / F;
  }
  const Vec3 d = s.p_BT - p0_;
  in_contact_ = s.contact.normal_force >= kContactForceThreshold;
  if (in_contact_) {
    k_last_contact_ = s.k;
    slip_max_ = std::max(slip_max_, (d - d.dot(n_) * n_).norm());
  }
  clearance_ = d.dot(n_);
}

LiftOffMetrics LiftOffAccumulator::Result() const {
  LiftOffMetrics m;
  if (!started_) return m;
  m.t_start = t0_;
  m.clearance_m = clearance_;
  m.slip_max_m = slip_max_;
  if (in_contact_) {
    m.never_released = true;
  } else {
    m.release_time_s = (k_last_contact_ < 0 ? 0 : k_last_contact_ + 1 - k0_) * ts_;
  }
  return m;
}

void LiftOffAccumulator::Put(nlohmann::json* out) const {
  const LiftOffMetrics m = Result();
  PutMetrics(out, kMetrics, {m.release_time_s, m.slip_max_m, m.clearance_m});
}

namespace {

std::string NeverLeft(const LiftOffMetrics& m) {
  char buf[240];
  std::snprintf(buf, sizeof(buf),
                "the lift-off from t = %.4f s never left the surface: the contact's normal force "
                "was still >= %.3g N at the force phase's end",
                m.t_start, kContactForceThreshold);
  return buf;
}

}  // namespace

std::vector<std::string> LiftOffAccumulator::Failures() const {
  const LiftOffMetrics m = Result();
  if (!m.never_released) return {};
  return {NeverLeft(m)};
}

std::map<std::string, std::string> LiftOffAccumulator::NullReasons() const {
  const LiftOffMetrics m = Result();
  if (!m.never_released) return {};
  return {{"lift_off_release_time_s", NeverLeft(m)}};
}

}  // namespace ftlab::ops
