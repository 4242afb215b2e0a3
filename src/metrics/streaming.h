// Streaming twins of AnalyzeStep / AnalyzeDisturbance / AnalyzeVectorStep / AnalyzePositioning:
// samples are added one at a time and the results equal the batch functions' on the same samples
// (tested), without keeping the series. Memory: O(1), except the steady-state error, which needs
// the samples of the last 10% of the settled window: those of the last 10% of the elapsed window
// are kept (16 bytes each), and older ones are dropped as soon as no later end can reach them.
#pragma once

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "common/types.h"
#include "metrics/positioning.h"
#include "metrics/step_metrics.h"
#include "metrics/vector_step.h"

namespace ftlab {

/// Time after which a signal stays within a band, streamed: the batch rule "t of the sample after
/// the last one outside the band, nullopt if the last sample is outside".
class StayWithin {
 public:
  StayWithin() = default;
  StayWithin(double y1, double band) : y1_(y1), band_(band) {}
  void Add(double t, double y);
  /// Time from t_start; nullopt if no sample or the last one is outside.
  std::optional<double> Since(double t_start) const;
  /// The same, at the band's crossing interpolated linearly between the last sample outside and
  /// the next one (sub-sample; for ranking only: reported metrics use Since).
  std::optional<double> SinceInterpolated(double t_start) const;
  /// Why Since is nullopt after samples: the last stretch outside the band (the batch rule's).
  std::optional<BandMiss> Missed() const;

 private:
  // t_in - t_start once the signal stays in its band (0 if it never left), nullopt while outside.
  std::optional<double> Entered(double t_in, double t_start) const;

  double y1_ = 0, band_ = 0;
  bool any_ = false, last_outside_ = false, ever_outside_ = false;
  double t_back_in_ = 0;  // time of the first sample after the last one outside
  double t_left_ = 0;     // time of the first sample of the current stretch outside
  double t_cross_ = 0;    // the interpolated crossing into the band before it
  double t_prev_ = 0, e_prev_ = 0;  // the previous sample: time and y - y1
};

/// Mean of v over the last 10% of [start, t_last], start >= t0 chosen at the end, and over at
/// least the last kSteadyStateMinSamples samples (Window semantics of AnalyzeStep:
/// t_last - 0.1 (t_last - start) <= t <= t_last).
class TailMean {
 public:
  explicit TailMean(double t0 = 0) : t0_(t0) {}
  void Add(double t, double v);
  std::optional<double> Mean(double start) const;
  size_t kept() const { return kept_.size() - head_; }

 private:
  double t0_;
  // kept_[head_..] are live; the dropped front is compacted away once it is half the vector, so
  // the step loop allocates only while the window grows (amortised O(1), no per-block allocation).
  std::vector<std::pair<double, double>> kept_;
  size_t head_ = 0;
};

/// Streaming AnalyzeStep(t, y, y0, y1, t0, t_end).
class StepAccumulator {
 public:
  StepAccumulator() = default;
  /// steady_state = false skips the steady-state error (and its memory).
  StepAccumulator(double y0, double y1, double t0, double t_end, bool steady_state = true);
  void Add(double t, double y);
  StepMetrics Result() const;

 private:
  double y0_ = 0, y1_ = 0, t0_ = 0, t_end_ = 0;
  bool steady_state_ = true;
  long n_ = 0;
  double sum_sq_ = 0, worst_ = 0;
  StayWithin settle_;
  TailMean tail_;
};

/// Streaming AnalyzeDisturbance(t, y, y1, t_load, t_next, band_abs).
class DisturbanceAccumulator {
 public:
  DisturbanceAccumulator() = default;
  DisturbanceAccumulator(double y1, double t_load, double t_next, double band_abs);
  void Add(double t, double y);
  DisturbanceMetrics Result() const;

 private:
  double y1_ = 0, t_load_ = 0, t_next_ = 0;
  bool any_ = false;
  double peak_ = 0;
  StayWithin recover_;
};

/// Streaming AnalyzeVectorStep with the same arguments (all known when the step starts).
class VectorStepAccumulator {
 public:
  VectorStepAccumulator() = default;
  VectorStepAccumulator(const Vec3& y0, const Vec3& y1, double t0, double t_settle_end,
                        double t_phase_end, double t_load, double load_modulus, double t_load_end);
  /// The RMS error is taken against y1.
  void Add(double t, const Vec3& y) { Add(t, y, y1_); }
  /// The RMS error is taken against the program y_p (the setpoint as logged this sample).
  void Add(double t, const Vec3& y, const Vec3& y_p);
  VectorStepMetrics Result() const;
  size_t kept() const { return err_tail_.kept(); }

 private:
  Vec3 y0_ = Vec3::Zero(), y1_ = Vec3::Zero();
  double t0_ = 0, t_settle_end_ = 0, t_phase_end_ = 0, t_load_ = 0;
  std::vector<int> stepping_;
  std::array<StepAccumulator, 3> comp_;
  TailMean err_tail_;
  double last_settle_t_ = 0;  // last sample time within the settle window
  bool any_settle_ = false;
  long n_rms_ = 0;
  double sum_sq_ = 0;
  DisturbanceAccumulator dist_;
};

/// Streaming AnalyzePositioning with the same arguments.
class PositioningAccumulator {
 public:
  PositioningAccumulator() = default;
  PositioningAccumulator(const Vec3& p0, const Vec3& p1, const Vec6& q0, const Vec6& q1,
                         const Vec6& q_extreme, double t0, double t_end);
  void Add(double t, const Vec3& p, const Vec6& q);
  PositioningMetrics Result() const;
  bool empty() const { return n_ == 0; }

 private:
  Vec3 p0_ = Vec3::Zero(), p1_ = Vec3::Zero();
  Vec6 q0_ = Vec6::Zero(), q1_ = Vec6::Zero(), q_extreme_ = Vec6::Zero();
  double t0_ = 0, t_end_ = 0;
  long n_ = 0;
  std::array<bool, 3> axis_steps_{};
  std::array<StepAccumulator, 3> axis_;
  std::array<bool, 6> joint_steps_{};
  Vec6 joint_worst_ = Vec6::Zero();
};

}  // namespace ftlab
