// Screwing: a torque phase turns the tool about the torque axis until it has turned `angle`
// (measured by the controller from its own orientation); from that sample the torque ramps to 0
// over `torque.ramp_time`. The turns are counted on a hinge of the model outside the arm (the
// nut's, `joint`), the physics' ground truth, which a video replays. Record: screw_angle,
// screw_released, screw_q, screw_qd; the release ends the force step's window. Metrics:
// screw_turns, screw_torque_error_rms_pct / _max_pct, screw_force_error_rms_pct.
#pragma once

#include <optional>
#include <string>

#include "ops/force_part.h"

namespace ftlab::ops {

/// `screw:` as read.
struct ScrewSpec : PartSpec {
  double angle = 2 * M_PI;  ///< rad (the scenario's degrees)
  std::string joint;        ///< the counted hinge
  double release_time = 0;  ///< s: the torque's ramp to 0 (the phase's torque.ramp_time)
};

/// The part (ops/registry.cc lists it).
const ForcePart& ScrewPart();

/// The screwing's program over one phase.
class ScrewProgram : public PartProgram {
 public:
  ScrewProgram(const ScrewSpec& spec, double dt);
  void Start(const ForceStart& start) override;
  void Magnitudes(ForceStep* step) override;

 private:
  ScrewSpec spec_;
  long release_samples_;
  // The tool's turn about dir_T, summed sample by sample, and the release's sample and torque.
  Mat3 R_prev_ = Mat3::Identity();
  double turned_ = 0.0, T_release_ = 0.0;
  long k_release_ = -1;
};

/// Metrics of screwing, from the counted hinge's ground truth: the turns, and the torque and
/// axial force errors while it turns at the programmed torque.
struct ScrewMetrics {
  std::optional<double> turns;  ///< |q_end - q_start| / 2 pi
  std::optional<double> torque_error_rms_pct, torque_error_max_pct, force_error_rms_pct;
};

class ScrewAccumulator : public PartAccumulator {
 public:
  /// `torque_magnitude`: each phase's torque program's final magnitude (N*m).
  explicit ScrewAccumulator(std::vector<double> torque_magnitude)
      : torque_magnitude_(std::move(torque_magnitude)) {}
  void Add(const Sample& s, const double* record, double ts) override;
  bool EndsStep(const double* record) const override { return record[1] != 0; }
  void Put(nlohmann::json* out) const override;
  ScrewMetrics Result() const;

 private:
  std::vector<double> torque_magnitude_;
  bool started_ = false;
  double q0_ = 0, q_last_ = 0;
  long turning_ = 0;
  double t_sq_ = 0, t_max_ = 0, f_sq_ = 0;
};

}  // namespace ftlab::ops
