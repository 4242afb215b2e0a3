// Lift-off: a force phase leaves the surface at its end. `after` seconds after the motion's end
// (the touch without motion) F_p and T_p ramp (quintic) to 0 over `ramp_time` while the tool
// holds its place; then the tool retracts along the outward normal (the force axis's opposite)
// at `speed` until it has travelled `distance`, and stays there. Its record is one slot,
// `lift_off`: 0 before, 1 while the wrench ramps to 0, 2 while (and after) it retracts; its start
// ends the force step's window. Metrics: lift_off_release_time_s, _slip_max_m, _clearance_m.
#pragma once

#include <optional>

#include "ops/force_part.h"

namespace ftlab::ops {

/// `lift_off:` as read.
struct LiftOffSpec : PartSpec {
  double after = 0.1;      ///< s
  double ramp_time = 0.1;  ///< s
  double speed = 0.01;     ///< m/s
  double distance = 0.01;  ///< m
};

/// The part (ops/registry.cc lists it).
const ForcePart& LiftOffPart();

/// The lift-off's program over one phase.
class LiftOffProgram : public PartProgram {
 public:
  LiftOffProgram(const LiftOffSpec& spec, double dt);
  void Start(const ForceStart& start) override;
  void Magnitudes(ForceStep* step) override;
  bool RulesMagnitudes(long k) const override { return Lifting(k); }
  void Finish(ForceStep* step) override;

 private:
  bool Lifting(long k) const { return k_lift_ >= 0 && k >= k_lift_; }

  LiftOffSpec spec_;
  long lift_samples_ = 0;  // the ramp's length
  // Its first sample (-1: not yet known), the magnitudes it ramps from, the retraction's start
  // and direction.
  long k_lift_ = -1;
  double F_from_ = 0.0, T_from_ = 0.0;
  Vec3 p_retract_ = Vec3::Zero(), outward_ = Vec3::UnitX();
};

/// Metrics of leaving the surface, from the contact's ground truth and the TCP, measured from the
/// lift-off's first sample (position p0, outward normal n = the force axis's opposite there).
struct LiftOffMetrics {
  /// s from the lift-off's start to the first sample after which the ground-truth normal
  /// contact force stays below 0.1 N to the end (null: the contact never ended)
  std::optional<double> release_time_s;
  std::optional<double> slip_max_m;   ///< max |(I - n n^T)(p - p0)| while still in contact
  std::optional<double> clearance_m;  ///< (p_end - p0) . n at the run's last lift-off sample
  bool never_released = false;        ///< lifted, but still in contact at the end
  double t_start = 0.0;               ///< s, the lift-off's start
};

class LiftOffAccumulator : public PartAccumulator {
 public:
  void Add(const Sample& s, const double* record, double ts) override;
  bool EndsStep(const double* record) const override { return record[0] != 0; }
  void Put(nlohmann::json* out) const override;
  std::vector<std::string> Failures() const override;
  /// lift_off_release_time_s when the contact never ended: the same line as the failure's.
  std::map<std::string, std::string> NullReasons() const override;
  LiftOffMetrics Result() const;

 private:
  bool started_ = false;
  long k0_ = 0, k_last_contact_ = -1;
  double ts_ = 0, t0_ = 0, slip_max_ = 0, clearance_ = 0;
  bool in_contact_ = false;
  Vec3 p0_ = Vec3::Zero(), n_ = Vec3::UnitX();
};

}  // namespace ftlab::ops
