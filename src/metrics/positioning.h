// Positioning metrics of a move: per-axis overshoot and settling of the TCP, joint overshoot, and
// distance to the planned path (pure math; definitions in docs/metrics.md).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "common/types.h"
#include "metrics/step_metrics.h"

namespace ftlab {

/// Logged samples of a positioning window (t ascending).
struct PositioningSeries {
  std::vector<double> t;
  std::vector<Vec3> p;  ///< TCP position, m
  std::vector<Vec6> q;  ///< joint positions, rad
};

struct PositioningMetrics {
  std::optional<double> position_overshoot_pct;          ///< max over stepping axes
  std::array<std::optional<double>, 3> settling_xyz_s;   ///< 2% band; nullopt: axis does not step
  std::array<std::optional<double>, 3> settling_xyz_interp_s;  ///< sub-sample twins (ranking only)
  std::optional<double> settling_spread_xyz_pct;         ///< over the stepping axes
  std::optional<double> joint_overshoot_pct;             ///< max over stepping joints
  bool never_settles = false;                            ///< a stepping axis left its band at the end
  std::array<std::optional<BandMiss>, 3> settling_miss_xyz;  ///< then: why, per axis
};

/// The TCP steps p0 -> p1 and the joints q0 -> q1 from t0; the window ends at t_end. An axis
/// (joint) "steps" when its step is >= 5% of the vector step's modulus. Joint overshoot is
/// measured past q_extreme: the furthest value the planned program visits in the step's
/// direction (a Cartesian line can take a joint past its target by plan; only going beyond the
/// plan is overshoot). For a joint-space move q_extreme = q1.
PositioningMetrics AnalyzePositioning(const PositioningSeries& s, const Vec3& p0, const Vec3& p1,
                                      const Vec6& q0, const Vec6& q1, const Vec6& q_extreme,
                                      double t0, double t_end);

/// Distance from x to the polyline path[lo..hi] (indices clamped), m. *nearest gets the index of
/// the nearest segment's start (to search near it next time).
double DistanceToPolyline(const std::vector<Vec3>& path, const Vec3& x, size_t lo, size_t hi,
                          size_t* nearest = nullptr);

}  // namespace ftlab
