// The metric observer of a run: it reads each sample's record (common/sample.h) and assembles
// metrics.json's "metrics" per docs/metrics.md. Pure math: windows are ranges of controller
// sample indices (an event at time t is snapped once to k = round(t / Ts)); every accumulator is
// fed the sample index as its time, and durations are converted to seconds (samples * Ts) at the
// end, so no window depends on accumulated floating-point time.
#pragma once

#include <nlohmann/json.hpp>

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/sample.h"
#include "metrics/part_metrics.h"
#include "metrics/streaming.h"

namespace ftlab {

/// What the metrics need to know of the run before it starts.
struct RunMetricsSetup {
  double ts = 1e-3;       ///< s, controller period
  long n_samples = 0;     ///< scheduled number of controller samples
  double duration = 0.0;  ///< s
  struct PhaseInfo {
    std::string name;
    TaskKind kind = TaskKind::kHold;
    long k_start = 0;      ///< first sample
    bool moves = false;    ///< a commanded motion (move, joint target, approach)
    // Force-torque phases.
    bool from_free_space = false;  ///< approach: y0 = 0 at first touch
    double F_initial = 0, F_magnitude = 0, T_initial = 0, T_magnitude = 0;  ///< N, N*m
    double touch_threshold = 0;    ///< N
    /// s from the touch to an event of the phase's parts that ends the step's window (the
    /// motion's start; NaN: none).
    double step_ends_after = std::numeric_limits<double>::quiet_NaN();
    // Move phases: the planned program (owned by the run plan).
    const std::vector<Vec6>* q_program = nullptr;
    const std::vector<Vec3>* p_program = nullptr;
    double program_duration = 0;   ///< s
  };
  std::vector<PhaseInfo> phases;
  struct LoadInfo {
    double start = 0, duration = 0;  ///< s (start from first touch if after_touch)
    bool after_touch = false;
    double F_mod = 0, T_mod = 0;     ///< N, N*m
  };
  std::vector<LoadInfo> loads;
  bool synthesised_sensor = false;  ///< the sensor path is made from the ground truth (weld)
  /// The arm's joint ranges (rad) and names: a sample beyond one is a joint at its limit, whose
  /// constraint force acts on the arm beside the controller's.
  Vec6 q_min = Vec6::Constant(-std::numeric_limits<double>::infinity());
  Vec6 q_max = Vec6::Constant(std::numeric_limits<double>::infinity());
  std::vector<std::string> joint_names;
};

class RunMetrics : public SampleObserver {
 public:
  explicit RunMetrics(RunMetricsSetup setup);
  void OnSample(const Sample& s) override;
  /// The metrics object of metrics.json; drive peaks come from every physics step (or null).
  nlohmann::json Result(const std::optional<Vec6>& current_peak,
                        const std::optional<Vec6>& voltage_peak) const;
  /// Sub-sample twins of the timed metrics (force/torque settling and recovery, settling_time_xyz_s),
  /// worst over phases like Result()'s, each at its band crossing interpolated between the samples
  /// around it: `ftlab tune` ranks candidates by them so that gains tying at the controller
  /// period stop tying. Never written to metrics.json (reported metrics keep sample resolution).
  nlohmann::json Ranking() const;
  /// Move phase `phase` runs `program` instead of the plan's (re-planned at its start from where
  /// a force phase left the arm): its positioning and contour metrics judge that one. Call
  /// before the phase's first sample; the vectors must outlive this object.
  void ReplanMove(int phase, const std::vector<Vec6>* q_program, const std::vector<Vec3>* p_program,
                  double duration);
  /// Why a metric that applies is null (metric name -> one line): its signal never settled
  /// or never recovered in its window. A metric absent here is null because it does not apply.
  std::map<std::string, std::string> NullReasons() const;
  /// Reasons the run failed that are no bound (a force phase that never touched), one line each.
  std::vector<std::string> Failures() const;
  /// Feeds `acc` every force-phase sample with the record slots from `offset` of s.parts on: its
  /// metrics go into Result() and its failures into Failures(), after the core's (in the order
  /// added).
  void AddPart(std::unique_ptr<PartAccumulator> acc, int offset);

 private:
  // One move phase's positioning window [k0, k_end).
  struct MoveLog {
    int phase = -1;
    long k0 = 0, k_end = 0;
    PositioningAccumulator acc;
  };
  // One force-torque phase from its first touched sample k0 (per docs/metrics.md).
  struct ForceLog {
    int phase = -1;
    long k0 = -1, k_end = 0;  // first touched sample; the phase's end (exclusive)
    Vec3 F1 = Vec3::Zero(), T1 = Vec3::Zero();
    long k_L = -1, k_L_end = 0;  // the load judged (-1: none) and its window's end (exclusive)
    VectorStepAccumulator F, T;
    VectorStepAccumulator true_F, true_T;  // the same step judged on the ground truth
    DisturbanceAccumulator contact_F, contact_T;
    long samples = 0;
    double sensor_err_f = 0, sensor_err_t = 0, computed_err_f = 0, computed_err_t = 0;
    long k_reach_F = -1, k_reach_T = -1;  // first sample the program is at its final value
    double approach_peak_f = 0, approach_peak_t = 0;  // closest approach: max |F_r| and when
  };
  long Snap(double t) const;
  void JoinPlannedPath();  // planned_path_ from every move's p_program
  void ResolveLoadWindow();
  long PhaseEnd(int phase) const;
  void StartForceLog(const Sample& s);
  void AddMove(const Sample& s);
  void AddForce(const Sample& s);
  void PutRunLevel(const std::optional<Vec6>& current_peak, const std::optional<Vec6>& voltage_peak,
                   nlohmann::json* out) const;
  void PutMoves(nlohmann::json* out) const;
  void PutForcePhases(nlohmann::json* out) const;

  RunMetricsSetup setup_;
  std::vector<long> load_start_;  ///< per load: first sample (LONG_MAX until resolved)
  long touch_k_ = -1;
  long limit_samples_ = 0;  // samples with an arm joint beyond its range
  int limit_joint_ = -1;    // the first one, and when
  double limit_t_ = 0, limit_q_ = 0;
  // Run-level accumulators.
  long joint_samples_ = 0;
  double joint_err_max_ = 0;
  Vec6 joint_err_sq_ = Vec6::Zero();
  std::optional<double> joint_err_final_;
  bool have_p0_ = false;
  Vec3 p0_ = Vec3::Zero();
  double drift_max_ = 0, drift_final_ = 0;
  double torque_max_ = 0;
  long k_load_ = std::numeric_limits<long>::max(), k_next_ = std::numeric_limits<long>::max();
  bool have_p_load_ = false;
  Vec3 p_load_ = Vec3::Zero();
  double disturbance_peak_ = 0;
  long k_tail_ = 0, tail_samples_ = 0;
  bool tail_contact_ = false;  // contact or a load in the last 10%: the weight check is off
  double sensor_force_sum_ = 0, weight_err_sum_ = 0;
  Vec6 ikine_err_sq_ = Vec6::Zero();
  long ikine_samples_ = 0;
  Sample last_;
  bool any_sample_ = false;
  // The operations' parts (ops/registry.h), each with the offset of its record slots.
  struct Part {
    std::unique_ptr<PartAccumulator> acc;
    int offset = 0;
  };
  std::vector<Part> parts_;
  // Moves.
  std::vector<MoveLog> moves_;
  std::vector<Vec3> planned_path_;
  double contour_max_ = 0;
  size_t contour_index_ = 0;
  // Force phases.
  std::vector<ForceLog> force_;
};

}  // namespace ftlab
