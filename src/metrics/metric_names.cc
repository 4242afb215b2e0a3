#include "metrics/metric_names.h"

#include <iterator>
#include <stdexcept>

namespace ftlab {

const char* MetricScopeText(MetricScope scope) {
  switch (scope) {
    case MetricScope::kRun:
      return "every run";
    case MetricScope::kAtRest:
      return "a run that ends at rest out of contact";
    case MetricScope::kPosition:
      return "position phases (joint_pd, move, hold)";
    case MetricScope::kHold:
      return "hold phases";
    case MetricScope::kMove:
      return "move phases";
    case MetricScope::kPositionLoad:
      return "a load during a position phase";
    case MetricScope::kForce:
      return "force-torque phases with a force setpoint";
    case MetricScope::kTorque:
      return "force-torque phases with a torque setpoint";
    case MetricScope::kForceAndTorque:
      return "a run in which both the force and the torque step";
    case MetricScope::kContact:
      return "force-torque phases in contact (per feedback path)";
  }
  return "";
}

namespace {

using M = MetricId;
using S = MetricScope;

std::vector<MetricInfo> CheckedInOrder(std::vector<MetricInfo> table) {
  if (table.size() != static_cast<size_t>(MetricId::kCount)) {
    throw std::logic_error("ftlab: the metric table has " + std::to_string(table.size()) +
                           " entries for " + std::to_string(static_cast<int>(MetricId::kCount)) +
                           " ids");
  }
  for (size_t i = 0; i < table.size(); ++i) {
    if (static_cast<size_t>(table[i].id) != i) {
      throw std::logic_error(std::string("ftlab: metric '") + table[i].name + "' is entry " +
                             std::to_string(i) + " of the table, not its id's");
    }
  }
  return table;
}

// The table: one entry per MetricId, in its order.
const MetricInfo kMetricTable[] = {
      {M::kJointErrorMaxRad, "joint_error_max_rad", "rad", S::kPosition,
       "max over time and joints of |q_ref − q|, over the samples of phases with a joint "
       "reference (joint_pd, move, hold; `null` if none)"},
      {M::kJointErrorRmsRad, "joint_error_rms_rad", "rad", S::kPosition,
       "max over joints of the RMS of q_ref − q over those samples"},
      {M::kJointErrorFinalRad, "joint_error_final_rad", "rad", S::kPosition,
       "max over joints of |q_ref − q| at the last sample (`null` when the run ends in a force "
       "phase)"},
      {M::kTcpDriftMaxM, "tcp_drift_max_m", "m", S::kHold,
       "max TCP distance from its initial position; `null` when any motion is planned (a move, a "
       "joint target, an approach)"},
      {M::kTcpDriftFinalM, "tcp_drift_final_m", "m", S::kHold,
       "TCP distance from its initial position at the end; `null` when any motion is planned (a "
       "move, a joint target, an approach)"},
      {M::kTcpDisturbancePeakM, "tcp_disturbance_peak_m", "m", S::kPositionLoad,
       "max TCP displacement after the first load starts, before the next event (`null` without "
       "loads)"},
      {M::kPositionErrorFinalM, "position_error_final_m", "m", S::kMove,
       "final TCP position error against the final commanded pose (last move's end, or last "
       "`target_pose`; `null` without one)"},
      {M::kOrientationErrorFinalRad, "orientation_error_final_rad", "rad", S::kMove,
       "final rotation angle between the TCP and the final commanded pose"},
      {M::kPositionOvershootPct, "position_overshoot_pct", "%", S::kMove,
       "TCP overshoot per the metric definitions (axes stepping ≥ 5% of the step's modulus), max over moves"},
      {M::kSettlingSpreadXyzPct, "settling_spread_xyz_pct", "%", S::kMove,
       "(max − min)/max of the per-axis settling times, max over moves"},
      {M::kJointOvershootPct, "joint_overshoot_pct", "%", S::kMove,
       "how far a joint goes past the furthest point its planned program visits in the step "
       "direction (a Cartesian line may take a joint past its target by plan), per its step, max "
       "over joints and moves"},
      {M::kContourErrorMaxM, "contour_error_max_m", "m", S::kMove,
       "max distance of the TCP from the planned path during moves"},
      {M::kIkineFtErrorNm, "ikine_ft_error_Nm", "N*m", S::kPositionLoad,
       "RMS (max over joints) of ikine-FT minus the measured load torques, from 0.1 s after each "
       "load starts while it is at full value and the tool touches nothing (|F_true| < 0.1 N; "
       "the static estimate then holds); `null` otherwise"},
      {M::kJointTorqueMaxNm, "joint_torque_max_Nm", "N*m", S::kRun,
       "max over time and joints of |commanded joint torque|"},
      {M::kSensorForceFinalN, "sensor_force_final_N", "N", S::kAtRest,
       "mean |raw FT sensor force| over the last 10% of the run (tool weight at rest)"},
      {M::kToolWeightErrorN, "tool_weight_error_N", "N", S::kAtRest,
       "mean |F_S − R_WSᵀ(−m_tool·g)| over the last 10% (the sensor against physics); `null` if "
       "the tool touches anything then (|F_true| ≥ 0.1 N) or a load acts"},
      {M::kForceOvershootPct, "force_overshoot_pct", "%", S::kForce,
       "the metric definitions, stepping components, from contact (y0 = 0 at first touch) or the in-contact "
       "step, until t_L"},
      {M::kForceSteadyStateErrorPct, "force_steady_state_error_pct", "%", S::kForce,
       "mean |F_r − F_p| over the last 10% of the settled window before t_L (at least its last 3 "
       "samples), / |F_p| (`null` for a zero setpoint)"},
      {M::kForceSettlingTimeS, "force_settling_time_s", "s", S::kForce,
       "2%, max over stepping components, from contact (or the in-contact step)"},
      {M::kForceErrorRmsN, "force_error_rms_N", "N", S::kForce,
       "RMS of |F_r − F_p| against the logged program F_p (the ramp included) over the phase "
       "from contact (until the motion starts, with `motion:`)"},
      {M::kForceDisturbancePeakN, "force_disturbance_peak_N", "N", S::kForce,
       "max |F_r − F_p| from t_L until the load's release or the next load (the regulated "
       "feedback)"},
      {M::kForceRecoveryTimeS, "force_recovery_time_s", "s", S::kForce,
       "from t_L until within 2% of |Force_L| (|Torque_L|); for a load without force (torque): "
       "2% of |F_p|, at least 1 N (of |T_p|, at least 0.1 N·m)"},
      {M::kForceAxisSettlingSpreadPct, "force_axis_settling_spread_pct", "%", S::kForce,
       "(max - min)/max of the per-axis force settling"},
      {M::kTorqueOvershootPct, "torque_overshoot_pct", "%", S::kTorque,
       "the metric definitions, stepping components, from contact (y0 = 0 at first touch) or the in-contact "
       "step, until t_L"},
      {M::kTorqueSteadyStateErrorPct, "torque_steady_state_error_pct", "%", S::kTorque,
       "mean |F_r − F_p| over the last 10% of the settled window before t_L (at least its last 3 "
       "samples), / |F_p| (`null` for a zero setpoint)"},
      {M::kTorqueSettlingTimeS, "torque_settling_time_s", "s", S::kTorque,
       "2%, max over stepping components, from contact (or the in-contact step)"},
      {M::kTorqueErrorRmsNm, "torque_error_rms_Nm", "N*m", S::kTorque,
       "RMS of |F_r − F_p| against the logged program F_p (the ramp included) over the phase "
       "from contact (until the motion starts, with `motion:`)"},
      {M::kTorqueDisturbancePeakNm, "torque_disturbance_peak_Nm", "N*m", S::kTorque,
       "max |F_r − F_p| from t_L until the load's release or the next load (the regulated "
       "feedback)"},
      {M::kTorqueRecoveryTimeS, "torque_recovery_time_s", "s", S::kTorque,
       "from t_L until within 2% of |Force_L| (|Torque_L|); for a load without force (torque): "
       "2% of |F_p|, at least 1 N (of |T_p|, at least 0.1 N·m)"},
      {M::kTorqueAxisSettlingSpreadPct, "torque_axis_settling_spread_pct", "%", S::kTorque,
       "(max - min)/max of the per-axis torque settling"},
      {M::kForceTorqueSettlingRatio, "force_torque_settling_ratio", "", S::kForceAndTorque,
       "force / torque settling time (both must step)"},
      {M::kFeedbackErrorSensorN, "feedback_error_sensor_N", "N", S::kContact,
       "RMS over the contact phase of each feedback path minus the ground truth; the sensor's is "
       "`null` with a weld fixture (its reading is synthesised from the ground truth)"},
      {M::kFeedbackErrorComputedN, "feedback_error_computed_N", "N", S::kContact,
       "RMS over the contact phase of each feedback path minus the ground truth; the sensor's is "
       "`null` with a weld fixture (its reading is synthesised from the ground truth)"},
      {M::kFeedbackErrorSensorNm, "feedback_error_sensor_Nm", "N*m", S::kContact,
       "RMS over the contact phase of each feedback path minus the ground truth; the sensor's is "
       "`null` with a weld fixture (its reading is synthesised from the ground truth)"},
      {M::kFeedbackErrorComputedNm, "feedback_error_computed_Nm", "N*m", S::kContact,
       "RMS over the contact phase of each feedback path minus the ground truth; the sensor's is "
       "`null` with a weld fixture (its reading is synthesised from the ground truth)"},
      {M::kForceSteadyStateErrorAbsN, "force_steady_state_error_abs_N", "N", S::kForce,
       "mean|F_r - F_p| over the last 10% of the settled window (the _pct form's twin)"},
      {M::kTorqueSteadyStateErrorAbsNm, "torque_steady_state_error_abs_Nm", "N*m", S::kTorque,
       "mean|T_r - T_p| over the last 10% of the settled window (the _pct form's twin)"},
      {M::kForceSettleAfterSetpointS, "force_settle_after_setpoint_s", "s", S::kForce,
       "the same settling, counted from the first sample at which the program F_p (T_p) is at "
       "its final value (a ramp is not regulator lag)"},
      {M::kTorqueSettleAfterSetpointS, "torque_settle_after_setpoint_s", "s", S::kTorque,
       "the same settling, counted from the first sample at which the program F_p (T_p) is at "
       "its final value (a ramp is not regulator lag)"},
      {M::kContactForceDisturbancePeakN, "contact_force_disturbance_peak_N", "N", S::kForce,
       "the same for the ground-truth wrench on the environment (`F_true`, `T_true`): what the "
       "workpiece feels, also when the sensor cannot see the load"},
      {M::kContactForceRecoveryTimeS, "contact_force_recovery_time_s", "s", S::kForce,
       "from t_L until |F_true - F_p| stays within the force recovery band"},
      {M::kContactTorqueDisturbancePeakNm, "contact_torque_disturbance_peak_Nm", "N*m", S::kTorque,
       "the same for the ground-truth wrench on the environment (`F_true`, `T_true`): what the "
       "workpiece feels, also when the sensor cannot see the load"},
      {M::kContactTorqueRecoveryTimeS, "contact_torque_recovery_time_s", "s", S::kTorque,
       "from t_L until |T_true - T_p| stays within the torque recovery band"},
      {M::kContactForceOvershootPct, "contact_force_overshoot_pct", "%", S::kForce,
       "the step's overshoot, steady-state error and settling judged, with the same windows and "
       "bands, on the ground-truth wrench `F_true` (`T_true`) instead of the regulated feedback "
       "F_r (T_r): physics as the referee. With sensor feedback they differ from the `force_…` "
       "ones by the sensor's noise and filter; with computed feedback by what the joint torques "
       "cannot tell apart (a load on the arm, joint friction)"},
      {M::kContactForceSteadyStateErrorPct, "contact_force_steady_state_error_pct", "%", S::kForce,
       "the step's overshoot, steady-state error and settling judged, with the same windows and "
       "bands, on the ground-truth wrench `F_true` (`T_true`) instead of the regulated feedback "
       "F_r (T_r): physics as the referee. With sensor feedback they differ from the `force_…` "
       "ones by the sensor's noise and filter; with computed feedback by what the joint torques "
       "cannot tell apart (a load on the arm, joint friction)"},
      {M::kContactForceSettlingTimeS, "contact_force_settling_time_s", "s", S::kForce,
       "the step's overshoot, steady-state error and settling judged, with the same windows and "
       "bands, on the ground-truth wrench `F_true` (`T_true`) instead of the regulated feedback "
       "F_r (T_r): physics as the referee. With sensor feedback they differ from the `force_…` "
       "ones by the sensor's noise and filter; with computed feedback by what the joint torques "
       "cannot tell apart (a load on the arm, joint friction)"},
      {M::kContactTorqueOvershootPct, "contact_torque_overshoot_pct", "%", S::kTorque,
       "the step's overshoot, steady-state error and settling judged, with the same windows and "
       "bands, on the ground-truth wrench `F_true` (`T_true`) instead of the regulated feedback "
       "F_r (T_r): physics as the referee. With sensor feedback they differ from the `force_…` "
       "ones by the sensor's noise and filter; with computed feedback by what the joint torques "
       "cannot tell apart (a load on the arm, joint friction)"},
      {M::kContactTorqueSteadyStateErrorPct, "contact_torque_steady_state_error_pct", "%", S::kTorque,
       "the step's overshoot, steady-state error and settling judged, with the same windows and "
       "bands, on the ground-truth wrench `F_true` (`T_true`) instead of the regulated feedback "
       "F_r (T_r): physics as the referee. With sensor feedback they differ from the `force_…` "
       "ones by the sensor's noise and filter; with computed feedback by what the joint torques "
       "cannot tell apart (a load on the arm, joint friction)"},
      {M::kContactTorqueSettlingTimeS, "contact_torque_settling_time_s", "s", S::kTorque,
       "the step's overshoot, steady-state error and settling judged, with the same windows and "
       "bands, on the ground-truth wrench `F_true` (`T_true`) instead of the regulated feedback "
       "F_r (T_r): physics as the referee. With sensor feedback they differ from the `force_…` "
       "ones by the sensor's noise and filter; with computed feedback by what the joint torques "
       "cannot tell apart (a load on the arm, joint friction)"},
};

}  // namespace

const std::vector<MetricInfo>& KnownMetrics() {
  static const std::vector<MetricInfo> kMetrics =
      CheckedInOrder({std::begin(kMetricTable), std::end(kMetricTable)});
  return kMetrics;
}

const char* MetricName(MetricId id) { return KnownMetrics()[static_cast<size_t>(id)].name; }

const MetricInfo* FindMetric(const std::string& name) {
  for (const auto& m : KnownMetrics()) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

std::string ContactTwinName(const std::string& name) {
  const std::string twin = "contact_" + name;
  if (!FindMetric(name) || !FindMetric(twin)) {
    throw std::logic_error("ftlab: metric '" + name + "' has no ground-truth twin");
  }
  return twin;
}

}  // namespace ftlab
