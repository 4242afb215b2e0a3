// The registry of metric names (see shared/METRICS.md): every metric has one id, and its name,
// unit and meaning are written once, here; metrics.json and `expect:` use the names.
#pragma once

#include <string>
#include <vector>

namespace ftlab {

/// Every scalar metric of metrics.json (the order of KnownMetrics()).
enum class MetricId {
  kJointErrorMaxRad,
  kJointErrorRmsRad,
  kJointErrorFinalRad,
  kTcpDriftMaxM,
  kTcpDriftFinalM,
  kTcpDisturbancePeakM,
  kPositionErrorFinalM,
  kOrientationErrorFinalRad,
  kPositionOvershootPct,
  kSettlingSpreadXyzPct,
  kJointOvershootPct,
  kContourErrorMaxM,
  kIkineFtErrorNm,
  kJointTorqueMaxNm,
  kSensorForceFinalN,
  kToolWeightErrorN,
  kForceOvershootPct,
  kForceSteadyStateErrorPct,
  kForceSettlingTimeS,
  kForceErrorRmsN,
  kForceDisturbancePeakN,
  kForceRecoveryTimeS,
  kForceAxisSettlingSpreadPct,
  kTorqueOvershootPct,
  kTorqueSteadyStateErrorPct,
  kTorqueSettlingTimeS,
  kTorqueErrorRmsNm,
  kTorqueDisturbancePeakNm,
  kTorqueRecoveryTimeS,
  kTorqueAxisSettlingSpreadPct,
  kForceTorqueSettlingRatio,
  kFeedbackErrorSensorN,
  kFeedbackErrorComputedN,
  kFeedbackErrorSensorNm,
  kFeedbackErrorComputedNm,
  kForceSteadyStateErrorAbsN,
  kTorqueSteadyStateErrorAbsNm,
  kForceSettleAfterSetpointS,
  kTorqueSettleAfterSetpointS,
  kContactForceDisturbancePeakN,
  kContactForceRecoveryTimeS,
  kContactTorqueDisturbancePeakNm,
  kContactTorqueRecoveryTimeS,
  kMotionForceErrorRmsPct,
  kMotionForceErrorMaxPct,
  kMotionPathErrorMaxM,
  kMotionPathErrorRmsM,
  kMotionOrientationErrorMaxRad,
  kMotionContactLostS,
  kMotionFrictionForceMeanN,
  kMotionFrictionRatio,
  kMotionNormalAngleMaxRad,
  kScrewTurns,
  kScrewTorqueErrorRmsPct,
  kScrewTorqueErrorMaxPct,
  kScrewForceErrorRmsPct,
  kLiftOffReleaseTimeS,
  kLiftOffSlipMaxM,
  kLiftOffClearanceM,
  kContactForceOvershootPct,
  kContactForceSteadyStateErrorPct,
  kContactForceSettlingTimeS,
  kContactTorqueOvershootPct,
  kContactTorqueSteadyStateErrorPct,
  kContactTorqueSettlingTimeS,
  kCount
};

struct MetricInfo {
  const char* name;
  const char* unit;
  const char* meaning;
};

/// Every metric ftlab can write to metrics.json, with unit and one-line meaning, in MetricId order.
const std::vector<MetricInfo>& KnownMetrics();

/// The name of metric `id`.
const char* MetricName(MetricId id);

/// True if `name` is in KnownMetrics().
bool IsKnownMetric(const std::string& name);

}  // namespace ftlab
