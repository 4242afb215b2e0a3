#include "metrics/metric_names.h"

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
    case MetricScope::kMotion:
      return "force control with motion";
    case MetricScope::kScrew:
      return "screwing";
    case MetricScope::kLiftOff:
      return "lift-off";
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

}  // namespace

const std::vector<MetricInfo>& KnownMetrics() {
  static const std::vector<MetricInfo> kMetrics = CheckedInOrder({
      {M::kJointErrorMaxRad, "joint_error_max_rad", "rad", S::kPosition,
       "max over time and joints of |q_ref - q|"},
      {M::kJointErrorRmsRad, "joint_error_rms_rad", "rad", S::kPosition,
       "max over joints of the RMS of q_ref - q over the run"},
      {M::kJointErrorFinalRad, "joint_error_final_rad", "rad", S::kPosition,
       "max over joints of |q_ref - q| at the last sample"},
      {M::kTcpDriftMaxM, "tcp_drift_max_m", "m", S::kHold,
       "max distance of the TCP from its initial position"},
      {M::kTcpDriftFinalM, "tcp_drift_final_m", "m", S::kHold,
       "distance of the TCP from its initial position at the end"},
      {M::kTcpDisturbancePeakM, "tcp_disturbance_peak_m", "m", S::kPositionLoad,
       "max TCP displacement from its position at the first load's start, until the next event"},
      {M::kPositionErrorFinalM, "position_error_final_m", "m", S::kMove,
       "final |P_p - P| of the TCP against the final commanded pose (null without one)"},
      {M::kOrientationErrorFinalRad, "orientation_error_final_rad", "rad", S::kMove,
       "final rotation angle between the TCP and the final commanded pose"},
      {M::kPositionOvershootPct, "position_overshoot_pct", "%", S::kMove,
       "TCP overshoot, max over the stepping axes X, Y, Z"},
      {M::kSettlingSpreadXyzPct, "settling_spread_xyz_pct", "%", S::kMove,
       "(max - min) / max of the per-axis 2% settling times"},
      {M::kJointOvershootPct, "joint_overshoot_pct", "%", S::kMove,
       "joint overshoot, max over the stepping joints"},
      {M::kContourErrorMaxM, "contour_error_max_m", "m", S::kMove,
       "max distance of the TCP from the planned path"},
      {M::kIkineFtErrorNm, "ikine_ft_error_Nm", "N*m", S::kPositionLoad,
       "RMS (max over joints) of J^T W_L (ikine-FT) minus the measured load torques, loads settled"},
      {M::kJointTorqueMaxNm, "joint_torque_max_Nm", "N*m", S::kRun,
       "max over time and joints of |commanded joint torque|"},
      {M::kSensorForceFinalN, "sensor_force_final_N", "N", S::kAtRest,
       "mean |raw FT sensor force| over the last 10% of the run (tool weight at rest)"},
      {M::kToolWeightErrorN, "tool_weight_error_N", "N", S::kAtRest,
       "mean |F_sensor - tool weight| over the last 10% of the run (static check of the sensor)"},
      {M::kForceOvershootPct, "force_overshoot_pct", "%", S::kForce,
       "force overshoot, max over stepping components"},
      {M::kForceSteadyStateErrorPct, "force_steady_state_error_pct", "%", S::kForce,
       "100 mean|F_r - F_p| (last 10% settled) / |F_p|"},
      {M::kForceSettlingTimeS, "force_settling_time_s", "s", S::kForce,
       "2% settling of the force from contact (or its step)"},
      {M::kForceErrorRmsN, "force_error_rms_N", "N", S::kForce,
       "RMS of |F_r - F_p| over the force phase"},
      {M::kForceDisturbancePeakN, "force_disturbance_peak_N", "N", S::kForce,
       "max |F_r - F_p| after the load at t_L"},
      {M::kForceRecoveryTimeS, "force_recovery_time_s", "s", S::kForce,
       "from t_L until |F_r - F_p| stays within 2% of |Force_L|"},
      {M::kForceAxisSettlingSpreadPct, "force_axis_settling_spread_pct", "%", S::kForce,
       "(max - min)/max of the per-axis force settling"},
      {M::kTorqueOvershootPct, "torque_overshoot_pct", "%", S::kTorque,
       "torque overshoot, max over stepping components"},
      {M::kTorqueSteadyStateErrorPct, "torque_steady_state_error_pct", "%", S::kTorque,
       "100 mean|T_r - T_p| (last 10% settled) / |T_p|"},
      {M::kTorqueSettlingTimeS, "torque_settling_time_s", "s", S::kTorque,
       "2% settling of the torque"},
      {M::kTorqueErrorRmsNm, "torque_error_rms_Nm", "N*m", S::kTorque,
       "RMS of |T_r - T_p| over the phase"},
      {M::kTorqueDisturbancePeakNm, "torque_disturbance_peak_Nm", "N*m", S::kTorque,
       "max |T_r - T_p| after the load at t_L"},
      {M::kTorqueRecoveryTimeS, "torque_recovery_time_s", "s", S::kTorque,
       "from t_L until |T_r - T_p| stays within 2% of the band"},
      {M::kTorqueAxisSettlingSpreadPct, "torque_axis_settling_spread_pct", "%", S::kTorque,
       "(max - min)/max of the per-axis torque settling"},
      {M::kForceTorqueSettlingRatio, "force_torque_settling_ratio", "", S::kForceAndTorque,
       "force settling time / torque settling time"},
      {M::kFeedbackErrorSensorN, "feedback_error_sensor_N", "N", S::kContact,
       "RMS |F_sensor - F_true| over the contact phase"},
      {M::kFeedbackErrorComputedN, "feedback_error_computed_N", "N", S::kContact,
       "RMS |F_computed - F_true| over the contact phase"},
      {M::kFeedbackErrorSensorNm, "feedback_error_sensor_Nm", "N*m", S::kContact,
       "RMS |T_sensor - T_true| over the contact phase"},
      {M::kFeedbackErrorComputedNm, "feedback_error_computed_Nm", "N*m", S::kContact,
       "RMS |T_computed - T_true| over the contact phase"},
      {M::kForceSteadyStateErrorAbsN, "force_steady_state_error_abs_N", "N", S::kForce,
       "mean|F_r - F_p| over the last 10% of the settled window (the _pct form's twin)"},
      {M::kTorqueSteadyStateErrorAbsNm, "torque_steady_state_error_abs_Nm", "N*m", S::kTorque,
       "mean|T_r - T_p| over the last 10% of the settled window (the _pct form's twin)"},
      {M::kForceSettleAfterSetpointS, "force_settle_after_setpoint_s", "s", S::kForce,
       "force settling measured from the sample at which the program F_p reaches its final value"},
      {M::kTorqueSettleAfterSetpointS, "torque_settle_after_setpoint_s", "s", S::kTorque,
       "torque settling measured from the sample at which the program T_p reaches its final value"},
      {M::kContactForceDisturbancePeakN, "contact_force_disturbance_peak_N", "N", S::kForce,
       "max |F_true - F_p| after the load at t_L: what the workpiece feels (physics)"},
      {M::kContactForceRecoveryTimeS, "contact_force_recovery_time_s", "s", S::kForce,
       "from t_L until |F_true - F_p| stays within the force recovery band"},
      {M::kContactTorqueDisturbancePeakNm, "contact_torque_disturbance_peak_Nm", "N*m", S::kTorque,
       "max |T_true - T_p| after the load at t_L (physics)"},
      {M::kContactTorqueRecoveryTimeS, "contact_torque_recovery_time_s", "s", S::kTorque,
       "from t_L until |T_true - T_p| stays within the torque recovery band"},
      {M::kMotionForceErrorRmsPct, "motion_force_error_rms_pct", "%", S::kMotion,
       "force control with motion: 100 RMS (F_r . n - |F_p|) / |F_p| at the path's cruise speed"},
      {M::kMotionForceErrorMaxPct, "motion_force_error_max_pct", "%", S::kMotion,
       "force control with motion: 100 max |F_r . n - |F_p|| / |F_p| at the path's cruise speed"},
      {M::kMotionPathErrorMaxM, "motion_path_error_max_m", "m", S::kMotion,
       "while moving: max distance in the surface from the TCP to the planned path"},
      {M::kMotionPathErrorRmsM, "motion_path_error_rms_m", "m", S::kMotion,
       "while moving: RMS distance in the surface from the TCP to the planned path"},
      {M::kMotionOrientationErrorMaxRad, "motion_orientation_error_max_rad", "rad", S::kMotion,
       "while moving: max rotation angle between the TCP and the planned orientation"},
      {M::kMotionContactLostS, "motion_contact_lost_s", "s", S::kMotion,
       "while moving: time with the ground-truth normal contact force below 0.1 N"},
      {M::kMotionFrictionForceMeanN, "motion_friction_force_mean_N", "N", S::kMotion,
       "mean ground-truth tangential (friction) contact force at the path's cruise speed"},
      {M::kMotionFrictionRatio, "motion_friction_ratio", "", S::kMotion,
       "mean friction / mean normal contact force at the path's cruise speed (the realised mu)"},
      {M::kMotionNormalAngleMaxRad, "motion_normal_angle_max_rad", "rad", S::kMotion,
       "while moving in contact: max angle between the force axis and the ground-truth inward "
       "surface normal"},
      {M::kScrewTurns, "screw_turns", "", S::kScrew,
       "screwing: |q_end - q_start| / 2 pi of the counted hinge (ground truth)"},
      {M::kScrewTorqueErrorRmsPct, "screw_torque_error_rms_pct", "%", S::kScrew,
       "screwing: 100 RMS (T_r . t - |T_p|) / |T_p| while the hinge turns at the programmed torque"},
      {M::kScrewTorqueErrorMaxPct, "screw_torque_error_max_pct", "%", S::kScrew,
       "screwing: 100 max |T_r . t - |T_p|| / |T_p| while the hinge turns at the programmed torque"},
      {M::kScrewForceErrorRmsPct, "screw_force_error_rms_pct", "%", S::kScrew,
       "screwing: 100 RMS (F_r . f - |F_p|) / |F_p| (the axial force) over the same samples"},
      {M::kLiftOffReleaseTimeS, "lift_off_release_time_s", "s", S::kLiftOff,
       "lift-off: from its start until the contact's normal force stays below 0.1 N"},
      {M::kLiftOffSlipMaxM, "lift_off_slip_max_m", "m", S::kLiftOff,
       "lift-off: the TCP's largest displacement along the surface while still in contact"},
      {M::kLiftOffClearanceM, "lift_off_clearance_m", "m", S::kLiftOff,
       "lift-off: the TCP's distance out along the normal from its start, at the phase's end"},
      {M::kContactForceOvershootPct, "contact_force_overshoot_pct", "%", S::kForce,
       "force_overshoot_pct judged on the ground-truth contact force F_true (physics)"},
      {M::kContactForceSteadyStateErrorPct, "contact_force_steady_state_error_pct", "%", S::kForce,
       "force_steady_state_error_pct judged on F_true: 100 mean|F_true - F_p| / |F_p|"},
      {M::kContactForceSettlingTimeS, "contact_force_settling_time_s", "s", S::kForce,
       "force_settling_time_s judged on F_true (2% band of the step, each stepping component)"},
      {M::kContactTorqueOvershootPct, "contact_torque_overshoot_pct", "%", S::kTorque,
       "torque_overshoot_pct judged on the ground-truth contact torque T_true (physics)"},
      {M::kContactTorqueSteadyStateErrorPct, "contact_torque_steady_state_error_pct", "%", S::kTorque,
       "torque_steady_state_error_pct judged on T_true: 100 mean|T_true - T_p| / |T_p|"},
      {M::kContactTorqueSettlingTimeS, "contact_torque_settling_time_s", "s", S::kTorque,
       "torque_settling_time_s judged on T_true (2% band of the step, each stepping component)"},
  });
  return kMetrics;
}

const char* MetricName(MetricId id) { return KnownMetrics()[static_cast<size_t>(id)].name; }

const MetricInfo* FindMetric(const std::string& name) {
  for (const auto& m : KnownMetrics()) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

bool IsKnownMetric(const std::string& name) { return FindMetric(name) != nullptr; }

}  // namespace ftlab
