// The registry of metric names (see docs/metrics.md): every metric has one id, and its name,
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
  kContactForceOvershootPct,
  kContactForceSteadyStateErrorPct,
  kContactForceSettlingTimeS,
  kContactTorqueOvershootPct,
  kContactTorqueSteadyStateErrorPct,
  kContactTorqueSettlingTimeS,
  kCount
};

/// Where a metric applies; elsewhere it is null (never 0).
enum class MetricScope {
  kRun,             ///< every run
  kAtRest,          ///< a run that ends at rest out of contact
  kPosition,        ///< position phases (joint_pd, move, hold)
  kHold,            ///< hold phases
  kMove,            ///< move phases with a planned program
  kPositionLoad,    ///< a load acting during a position phase
  kForce,           ///< force-torque phases with a force setpoint
  kTorque,          ///< force-torque phases with a torque setpoint
  kForceAndTorque,  ///< a run in which both a force and a torque step
  kContact,         ///< force-torque phases in contact, per feedback path
};

/// The scope in words, for the reference ("force-torque phases with a force setpoint").
const char* MetricScopeText(MetricScope scope);

/// One metric, declared once: the table, tune's criteria, the baselines and the docs derive
/// from it.
struct MetricInfo {
  MetricId id;
  const char* name;
  const char* unit;
  MetricScope scope;
  const char* meaning;
};

/// Every metric ftlab can write to metrics.json, in MetricId order (entry i has id i: checked
/// when the table is first built).
const std::vector<MetricInfo>& KnownMetrics();

/// The name of metric `id`.
const char* MetricName(MetricId id);

/// The core metric named `name`, or null (ops/registry.h's IsKnownMetric knows the operations'
/// parts' metrics too).
const MetricInfo* FindMetric(const std::string& name);

/// The name of the ground-truth twin of metric `name` (`contact_` + name: the same measure of
/// the contact wrench the physics computes). Throws std::logic_error if it has none.
std::string ContactTwinName(const std::string& name);

}  // namespace ftlab
