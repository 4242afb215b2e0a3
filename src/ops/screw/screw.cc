#include "ops/screw/screw.h"

#include <cmath>

#include "orientation/rotation.h"
#include "plan/profile.h"

namespace ftlab::ops {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The hinge turns below this speed do not count as turning (rad/s).
constexpr double kTurningSpeed = 0.1;

// The record's slots.
enum Slot { kAngle, kReleased, kHingeQ, kHingeQd };

// The metrics, in the order of Put's values.
const PartMetricInfo kMetrics[] = {
    {"screw_turns", "", "screwing",
     "a force phase with `screw:`: |q_last − q_first| / 2π of `screw_q` over the phase (ground "
     "truth; the release's ramp included)"},
    {"screw_torque_error_rms_pct", "%", "screwing",
     "over the samples that turn at the programmed torque (|T_p| at `torque.magnitude`, not "
     "released, |`screw_qd`| ≥ 0.1 rad/s): 100 · RMS and max of (T_r · t − |T_p|) / |T_p|, t = "
     "T_p / |T_p| (loads included). The release is an event that ends the step metrics' window"},
    {"screw_torque_error_max_pct", "%", "screwing",
     "over the samples that turn at the programmed torque (|T_p| at `torque.magnitude`, not "
     "released, |`screw_qd`| ≥ 0.1 rad/s): 100 · RMS and max of (T_r · t − |T_p|) / |T_p|, t = "
     "T_p / |T_p| (loads included). The release is an event that ends the step metrics' window"},
    {"screw_force_error_rms_pct", "%", "screwing",
     "over the same samples: 100 · RMS of (F_r · f − |F_p|) / |F_p|, f = F_p / |F_p| (the "
     "axial force)"},
};

class Screw : public ForcePart {
 public:
  KeySpec Key() const override {
    return DeclareKey("screw", KeyType::kMap, "",
                      "screwing: the torque turns the tool about the torque axis until it has "
                      "turned `angle`; needs a torque setpoint, not with `motion:`");
  }

  std::vector<SectionSpec> Sections() const override {
    return {{"screw",
             "",
             "screwing: the torque turns the tool until it has turned this far",
             {DeclareKey("angle", KeyType::kNumber, "deg",
                         "the tool turns with the torque about the torque axis until it has "
                         "turned this far (measured by the controller from its own orientation); "
                         "from that sample the torque ramps to 0 over `torque.ramp_time`"),
              DeclareKey("joint", KeyType::kString, "",
                         "the MJCF hinge outside the arm whose ground-truth turns the `screw_*` "
                         "metrics count, and which a video replays (`nut_hinge`)")}}};
  }

  // screw: {angle: deg, joint: the counted hinge}: a torque phase without motion.
  std::shared_ptr<const PartSpec> Read(MapReader& r, const ForceCore& core) const override {
    MapReader sc = r.Map("screw");
    auto screw = std::make_shared<ScrewSpec>();
    if (!(core.torque_magnitude > 0))
      r.Fail("screw", "needs a torque setpoint (it turns about it)");
    screw->angle = sc.Number("angle", 360.0, Range{0.0, 3600.0, true}) * M_PI / 180.0;
    screw->joint = sc.String("joint", std::nullopt);
    screw->release_time = core.torque_ramp_time;
    sc.Done();
    if (r.Has("motion")) r.Fail("screw", "cannot be combined with motion:");
    return screw;
  }

  std::unique_ptr<PartProgram> MakeProgram(const PartSpec& spec, double dt) const override {
    return std::make_unique<ScrewProgram>(SpecAs<ScrewSpec>(spec), dt);
  }

  std::vector<PartColumn> Columns() const override {
    // The tool's turn about the torque axis since the phase's start as the controller measures
    // it; 1 from the sample the turn reached `angle` on; the counted hinge's position and speed
    // (ground truth).
    return {{"screw_angle", "rad", kNaN},
            {"screw_released", "", 0.0},
            {"screw_q", "rad", kNaN},
            {"screw_qd", "rad/s", kNaN}};
  }

  std::vector<PartMetricInfo> Metrics() const override {
    return {std::begin(kMetrics), std::end(kMetrics)};
  }

  std::unique_ptr<PartAccumulator> MakeAccumulator(const PartRunSetup& setup) const override {
    std::vector<double> T;
    for (const ForceCore& c : setup.phases) T.push_back(c.torque_magnitude);
    return std::make_unique<ScrewAccumulator>(std::move(T));
  }

  std::vector<JointProbe> Probes(const PartSpec& spec) const override {
    return {
        {"joint", SpecAs<ScrewSpec>(spec).joint, "the nut's, e.g. nut_hinge", kHingeQ, kHingeQd}};
  }
};

}  // namespace

const ForcePart& ScrewPart() {
  static const Screw kPart;
  return kPart;
}

ScrewProgram::ScrewProgram(const ScrewSpec& spec, double dt)
    : spec_(spec), release_samples_(std::lround(spec.release_time / dt)) {}

void ScrewProgram::Start(const ForceStart& start) {
  R_prev_ = start.R_BT;
  turned_ = 0.0;
  k_release_ = -1;
}

// The tool turns with the torque until it has turned `angle` about dir_T; from that sample the
// torque ramps to 0 over the torque's ramp time.
void ScrewProgram::Magnitudes(ForceStep* step) {
  const LawInput& in = *step->in;
  turned_ += MatrixToRotationVector(in.R_BT * R_prev_.transpose()).dot(step->dir_T);
  R_prev_ = in.R_BT;
  if (k_release_ < 0 && turned_ >= spec_.angle) {
    k_release_ = in.k;
    T_release_ = step->T_now;
  }
  if (k_release_ >= 0)
    step->T_now = QuinticRamp(T_release_, 0.0, in.k - k_release_, release_samples_);
  step->record[kAngle] = turned_;
  step->record[kReleased] = k_release_ >= 0 ? 1.0 : 0.0;
}

void ScrewAccumulator::Add(const Sample& s, const double* record, double) {
  const double q = record[kHingeQ], qd = record[kHingeQd];
  if (!std::isfinite(q)) return;  // not a screw phase
  if (!started_) q0_ = q, started_ = true;
  q_last_ = q;
  const double T = s.T_p.norm(), F = s.F_p.norm();
  // Turning at the programmed torque: the program at its magnitude, not released, the nut moving.
  if (record[kReleased] != 0 || T != torque_magnitude_[s.phase] || !(T > 0) ||
      std::abs(qd) < kTurningSpeed) {
    return;
  }
  ++turning_;
  const double e_t = ErrorAlong(s.feedback.t, s.T_p, T) / T;
  t_sq_ += e_t * e_t;
  t_max_ = std::max(t_max_, std::abs(e_t));
  if (F > 0) {
    const double e_f = ErrorAlong(s.feedback.f, s.F_p, F) / F;
    f_sq_ += e_f * e_f;
  }
}

ScrewMetrics ScrewAccumulator::Result() const {
  ScrewMetrics m;
  if (!started_) return m;
  m.turns = std::abs(q_last_ - q0_) / (2 * M_PI);
  if (turning_ > 0) {
    m.torque_error_rms_pct = 100 * std::sqrt(t_sq_ / turning_);
    m.torque_error_max_pct = 100 * t_max_;
    m.force_error_rms_pct = 100 * std::sqrt(f_sq_ / turning_);
  }
  return m;
}

void ScrewAccumulator::Put(nlohmann::json* out) const {
  const ScrewMetrics m = Result();
  PutMetrics(out, kMetrics,
             {m.turns, m.torque_error_rms_pct, m.torque_error_max_pct, m.force_error_rms_pct});
}

}  // namespace ftlab::ops
